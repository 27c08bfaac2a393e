// The walk procedure: the 194-parameter table, defaults, validation and synthesis of a walk on a
// clip's skeleton. Thin: conversion of arrays and dicts, the GIL released around synthesis.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "bindings.h"
#include "walktune/bvh/raw_clip.h"
#include "walktune/error.h"
#include "walktune/procedure/params.h"
#include "walktune/procedure/walk_procedure.h"
#include "walktune/skeleton/clip_import.h"
#include "walktune/skeleton/roles.h"
#include "walktune/skeleton/standing_pose.h"

namespace py = pybind11;

namespace walktune::python {
namespace {

// The Clip binding keeps the RawClip a clip was imported from under this attribute (bind_skeleton.cpp).
constexpr const char* kRawAttr = "_raw";

std::vector<double> ParamVector(const py::object& values, const char* what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  } catch (const py::error_already_set&) {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>();
  }
  if (!a || a.ndim() != 1)
    throw walktune::Error(std::string(what) + ": values must be a one-dimensional sequence of " +
                          std::to_string(kParamCount) + " numbers");
  if (a.shape(0) != kParamCount)
    throw walktune::Error(std::string(what) + ": expected " + std::to_string(kParamCount) +
                          " parameter values, got " + std::to_string(a.shape(0)));
  return std::vector<double>(a.data(), a.data() + kParamCount);
}


py::dict ParamDict(int i) {
  const ParamSpec& p = Param(i);
  py::dict d;
  d["index"] = i;
  d["name"] = p.name;
  d["kind"] = ParamKindName(p.kind);
  d["unit"] = ParamUnitName(p.unit);
  d["lower"] = p.lower;
  d["upper"] = p.upper;
  d["default"] = p.default_value;
  d["description"] = p.description;
  if (p.kind == ParamKind::kTiming) {
    d["channel"] = ChannelName(p.channel);
    d["interval"] = p.interval;
    d["ease"] = p.ease_in ? "in" : "out";
  } else {
    d["channel"] = py::none();
    d["interval"] = py::none();
    d["ease"] = py::none();
  }
  return d;
}

}  // namespace

void BindProcedure(py::module_& m) {
  m.attr("PARAM_COUNT") = kParamCount;
  m.attr("KEYFRAME_PARAM_COUNT") = kKeyParamCount;
  m.attr("TIMING_PARAM_COUNT") = kTimingParamCount;
  m.attr("CHANNEL_COUNT") = kChannelCount;

  m.def(
      "param_table",
      [] {
        py::list rows;
        for (int i = 0; i < kParamCount; ++i) rows.append(ParamDict(i));
        return rows;
      },
      "The 194 walk parameters in vector order: dicts with index, name, kind ('keyframe'/'timing'), unit "
      "('leg_length', 'deg', 'fraction', 'ease'), lower, upper, default, description, and for timing rows "
      "channel, interval (0..3) and ease ('in'/'out').");

  m.def(
      "default_params",
      [] {
        const std::vector<double> d = DefaultParams();
        py::array_t<double> out(py::ssize_t(d.size()));
        std::copy(d.begin(), d.end(), out.mutable_data());
        return out;
      },
      "Default values of the 194 parameters (a plausible relaxed walk), in vector order.");

  m.def("channel_names", [] {
    std::vector<std::string> names;
    for (int c = 0; c < kChannelCount; ++c) names.push_back(ChannelName(c));
    return names;
  }, "Names of the 21 animated channels.");

  m.def("joint_pass_kernel", [] { return std::string(JointPassKernelName()); },
        "The pose job's joint-pass kernel on this CPU: 'avx512', 'avx2' or 'sse2' (same results whichever).");

  m.def("key_names", [] {
    std::vector<std::string> names;
    for (int k = 0; k < kKeyCount; ++k) names.push_back(KeyName(k));
    return names;
  }, "Names of the four keys of a cycle, in phase order.");

  m.def(
      "check_params",
      [](const py::object& values) {
        const std::vector<double> v = ParamVector(values, "check_params");
        return CheckParams(v.data(), int(v.size()));
      },
      py::arg("values"), "'' when the 194 values are finite and within bounds, else what is wrong.");

  m.def(
      "leg_length",
      [](const py::object& clip, const std::string& preset) {
        const ImportedClip& c = ClipOf(clip, "leg_length");
        const RoleMap roles = MapRoles(c.skeleton.names, c.skeleton.parents, preset);
        const Skeleton standing = StandingSkeleton(c.skeleton, StandingRotationsOf(c, roles));
        return BuildWalkRig(standing, roles).leg_length_m;
      },
      py::arg("clip"), py::arg("preset") = "auto",
      "Rest leg length (hip-knee + knee-ankle, mean of the sides) of the clip's skeleton, metres: the unit "
      "of the 'leg_length' parameters.");

  m.def(
      "synthesize",
      [](const py::object& clip, const py::object& values, int cycles, int frames_per_cycle, double fps,
         const std::string& preset) {
        const ImportedClip& source = ClipOf(clip, "synthesize");
        const std::vector<double> v = ParamVector(values, "synthesize");
        py::object raw = py::none();
        if (py::hasattr(clip, kRawAttr)) raw = clip.attr(kRawAttr);
        const bvh::RawClip* layout = raw.is_none() ? nullptr : &raw.cast<const bvh::RawClip&>();
        auto out = std::make_shared<ImportedClip>();
        std::shared_ptr<bvh::RawClip> exported;
        {
          py::gil_scoped_release release;
          const RoleMap roles = MapRoles(source.skeleton.names, source.skeleton.parents, preset);
          // Generated on the standing skeleton, then put back into the clip's own joint frames.
          out->standing = StandingRotationsOf(source, roles);
          const Skeleton standing = StandingSkeleton(source.skeleton, out->standing);
          const WalkRig rig = BuildWalkRig(standing, roles);
          out->skeleton = source.skeleton;
          out->unit_scale = source.unit_scale;
          out->unit_detected = source.unit_detected;
          out->units = source.units;
          out->axis_up = source.axis_up;
          out->axis_forward = source.axis_forward;
          out->up = source.up;
          out->axis_conversion = source.axis_conversion;
          out->source = source.source;
          out->motion =
              FromStandingMotion(source.skeleton, SynthesizeWalk(rig, v, cycles, frames_per_cycle, fps), out->standing);
          if (layout)
            exported = std::make_shared<bvh::RawClip>(
                ExportClip(out->skeleton, out->motion, *layout, out->unit_scale, out->axis_conversion));
        }
        py::object result = py::cast(out);
        if (exported) result.attr(kRawAttr) = py::cast(exported);
        return result;
      },
      py::arg("clip"), py::arg("values"), py::arg("cycles"), py::arg("frames_per_cycle"), py::arg("fps"),
      py::arg("preset") = "auto",
      "A walk of `cycles` gait cycles of `frames_per_cycle` frames at `fps` on the clip's skeleton, as a new "
      "Clip whose .raw is the walk in the source file's units, axes and channel layout (write it with "
      "write_bvh). Raises Error naming the parameter on invalid values.");
}

}  // namespace walktune::python
