// The walk along a path: plan_footsteps and walk_path. Inputs arrive validated by the Python layer
// (walktune.path_walk) and are checked again here where the core needs it; results are plain dicts.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "bindings.h"
#include "walktune/bvh/raw_clip.h"
#include "walktune/error.h"
#include "walktune/library/gait_library_index.h"
#include "walktune/path/footstep_planner.h"
#include "walktune/path/ground_surface.h"
#include "walktune/path/path_polyline.h"
#include "walktune/path/path_walk.h"
#include "walktune/procedure/walk_procedure.h"
#include "walktune/skeleton/roles.h"
#include "walktune/skeleton/standing_pose.h"

namespace py = pybind11;

namespace walktune::python {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IndexArray = py::array_t<long long, py::array::c_style | py::array::forcecast>;

std::vector<Eigen::Vector3d> Points(const DoubleArray& a, const std::string& source) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw Error(source + ": points must be an (N, 3) array of [x, y, z] in metres");
  std::vector<Eigen::Vector3d> out;
  const double* d = a.data();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) out.emplace_back(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
  return out;
}

std::vector<StepSegment> Segments(const DoubleArray& a, const std::string& source) {
  if (a.ndim() != 2 || a.shape(1) != 4)
    throw Error(source + ": segments must be a (K, 4) array of start_m, step_length_m, step_height_m, rise_m");
  std::vector<StepSegment> out;
  const double* d = a.data();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    StepSegment s;
    s.start_m = d[4 * i];
    s.step_length_m = d[4 * i + 1];
    s.step_height_m = d[4 * i + 2];
    s.rise_m = d[4 * i + 3];
    out.push_back(s);
  }
  return out;
}

const GroundSurface* GroundOf(const py::object& ground) {
  if (ground.is_none()) return nullptr;
  if (!py::isinstance<GroundSurface>(ground))
    throw py::type_error("ground must be a walktune._native.GroundSurface or None, got " +
                         std::string(py::str(py::type::of(ground).attr("__name__"))));
  return &ground.cast<const GroundSurface&>();
}

const GaitLibraryIndex* LibraryOf(const py::object& library) {
  if (library.is_none()) return nullptr;
  if (!py::isinstance<GaitLibraryIndex>(library))
    throw py::type_error("library must be a walktune._native.GaitLibraryIndex or None, got " +
                         std::string(py::str(py::type::of(library).attr("__name__"))));
  return &library.cast<const GaitLibraryIndex&>();
}

py::list Vec(const Eigen::Vector3d& v) {
  py::list l;
  for (int k = 0; k < 3; ++k) l.append(v[k]);
  return l;
}

py::list Range(const FrameRange& r) {
  py::list l;
  if (!r.empty()) {
    l.append(r.first);
    l.append(r.last);
  }
  return l;
}

py::dict FootprintDict(const Footprint& f) {
  py::dict d;
  d["foot"] = f.foot == 0 ? "L" : "R";
  d["position"] = Vec(f.position);
  d["heading_rad"] = f.heading_rad;
  d["segment"] = f.segment;
  d["arc_m"] = f.arc_m;
  d["ground_z"] = f.ground_z;
  d["trajectory_m"] = f.trajectory_m;
  d["turning"] = f.turning;
  d["widened_m"] = f.widened_m;
  d["pitch_rad"] = f.pitch_rad;
  d["slid_m"] = f.slid_m;
  return d;
}

// "standing" / "mid-stride", the names walktune.path_walk and the CLI use.
WalkEnd WalkEndOf(const std::string& name, const std::string& source, const char* field) {
  if (name == "standing") return WalkEnd::kStanding;
  if (name == "mid-stride") return WalkEnd::kMidStride;
  throw Error(source + ": " + field + " must be \"standing\" or \"mid-stride\" (got \"" + name + "\")");
}

const char* WalkEndName(WalkEnd end) { return end == WalkEnd::kStanding ? "standing" : "mid-stride"; }

py::dict PlanDict(const FootstepPlan& plan) {
  py::dict d;
  d["start"] = WalkEndName(plan.start);
  d["end"] = WalkEndName(plan.end);
  py::list footsteps, segments, ground;
  for (const Footprint& f : plan.footprints) footsteps.append(FootprintDict(f));
  for (const SegmentPlan& s : plan.segments) {
    py::dict e;
    e["index"] = s.index;
    e["start_m"] = s.start_m;
    e["end_m"] = s.end_m;
    e["requested_step_length_m"] = s.requested_step_length_m;
    e["step_length_m"] = s.step_length_m;
    e["step_count"] = s.step_count;
    e["stretch"] = s.stretch;
    e["step_height_m"] = s.step_height_m;
    e["rise_m"] = s.rise_m;
    e["step_width_m"] = s.step_width_m;
    e["turning_steps"] = s.turning_steps;
    e["clamped"] = s.clamped;
    segments.append(e);
    py::dict g;
    g["start_m"] = s.start_m;
    g["end_m"] = s.end_m;
    g["height_m"] = s.rise_m;
    ground.append(g);
  }
  d["footsteps"] = footsteps;
  d["segments"] = segments;
  d["ground"] = ground;
  d["warnings"] = plan.warnings;
  d["max_turn_deg"] = plan.max_turn_per_step_deg;
  d["turning_steps"] = plan.turning_steps;
  d["widened_steps"] = plan.widened_steps;
  py::dict sole;
  for (int s = 0; s < 2; ++s) {
    py::dict e;
    e["heel_m"] = plan.sole[s].heel_m;
    e["front_m"] = plan.sole[s].front_m;
    e["half_width_m"] = plan.sole[s].half_width_m;
    sole[s == 0 ? "L" : "R"] = e;
  }
  d["sole_m"] = sole;
  return d;
}

struct Prepared {
  // The rig is built on the standing skeleton (it points at it); walks go back through `standing`.
  std::vector<Eigen::Quaterniond> standing;
  std::shared_ptr<Skeleton> standing_skeleton;
  std::shared_ptr<WalkRig> rig;
  PathPolyline path;
  std::vector<StepSegment> segments;
  PathWalkOptions options;
};

Prepared Prepare(const ImportedClip& clip, const DoubleArray& points, const DoubleArray& segments,
                 const std::string& preset, bool clamp, double max_turn_deg, const std::string& source,
                 const std::string& start, const std::string& end) {
  Prepared p;
  p.options.source = source;
  p.options.clamp = clamp;
  p.options.start = WalkEndOf(start, source, "start");
  p.options.end = WalkEndOf(end, source, "end");
  p.options.limits.max_turn_per_step_deg = max_turn_deg;
  p.path = PathPolyline::Build(Points(points, source), source);
  p.segments = Segments(segments, source);
  const RoleMap roles = MapRoles(clip.skeleton.names, clip.skeleton.parents, preset);
  p.standing = StandingRotationsOf(clip, roles);
  p.standing_skeleton = std::make_shared<Skeleton>(StandingSkeleton(clip.skeleton, p.standing));
  p.rig = std::make_shared<WalkRig>(BuildWalkRig(*p.standing_skeleton, roles));
  return p;
}

}  // namespace

void BindPath(py::module_& m) {
  py::class_<GroundSurface, std::shared_ptr<GroundSurface>>(
      m, "GroundSurface",
      "The ground from the scene: a triangle mesh (or a height field made into one) cast into from above, "
      "with a uniform grid over the ground plane. Build it with ground_from_mesh or ground_from_height_field.")
      .def_property_readonly("triangle_count", &GroundSurface::triangle_count)
      .def_property_readonly("skipped_triangles", &GroundSurface::skipped_triangles,
                             "Triangles of the input with no area, left out.")
      .def_property_readonly("bounds",
                             [](const GroundSurface& g) {
                               const Eigen::Vector4d& b = g.bounds();
                               return py::make_tuple(b[0], b[1], b[2], b[3]);
                             },
                             "(min x, min y, max x, max y) in metres.")
      .def(
          "cast",
          [](const GroundSurface& g, double x, double y, double top) -> py::object {
            const GroundHit hit = g.Cast(Eigen::Vector2d(x, y), top);
            if (!hit.hit) return py::none();
            return py::make_tuple(hit.z, Vec(hit.normal), hit.triangle);
          },
          py::arg("x"), py::arg("y"), py::arg("top") = std::numeric_limits<double>::infinity(),
          "(z, normal, triangle index) of the highest surface point under (x, y) at or below top; None if none.")
      .def(
          "heights",
          [](const GroundSurface& g, const DoubleArray& xy, const py::object& tops) {
            if (xy.ndim() != 2 || xy.shape(1) != 2) throw Error("ground heights: xy must be an (N, 2) array");
            DoubleArray top;
            if (!tops.is_none()) {
              top = tops.cast<DoubleArray>();
              if (top.ndim() != 1 || top.shape(0) != xy.shape(0))
                throw Error("ground heights: tops must be one height per row of xy");
            }
            py::array_t<double> out(xy.shape(0));
            double* o = out.mutable_data();
            const double* d = xy.data();
            for (py::ssize_t i = 0; i < xy.shape(0); ++i) {
              const double t = tops.is_none() ? std::numeric_limits<double>::infinity() : top.data()[i];
              const GroundHit hit = g.Cast(Eigen::Vector2d(d[2 * i], d[2 * i + 1]), t);
              o[i] = hit.hit ? hit.z : std::numeric_limits<double>::quiet_NaN();
            }
            return out;
          },
          py::arg("xy"), py::arg("tops") = py::none(),
          "Highest surface height under each (x, y) row of an (N, 2) array, at or below tops (one per row; "
          "None: no limit); NaN where there is none.");

  m.def(
      "ground_from_mesh",
      [](const DoubleArray& vertices, const IndexArray& triangles, const std::string& source) {
        if (vertices.ndim() != 2 || vertices.shape(1) != 3)
          throw Error(source + ": vertices must be an (N, 3) array of [x, y, z] in metres");
        if (triangles.ndim() != 2 || triangles.shape(1) != 3)
          throw Error(source + ": triangles must be a (T, 3) array of vertex indices");
        std::vector<Eigen::Vector3d> v;
        for (py::ssize_t i = 0; i < vertices.shape(0); ++i)
          v.emplace_back(vertices.at(i, 0), vertices.at(i, 1), vertices.at(i, 2));
        std::vector<std::array<int, 3>> t;
        for (py::ssize_t i = 0; i < triangles.shape(0); ++i) {
          std::array<int, 3> tri{};
          for (int k = 0; k < 3; ++k) {
            const long long idx = triangles.at(i, k);
            if (idx < 0 || idx >= (long long)v.size())
              throw Error(source + ": triangles[" + std::to_string(i) + "][" + std::to_string(k) + "] = " +
                          std::to_string(idx) + " is not a vertex index (there are " + std::to_string(v.size()) +
                          " vertices)");
            tri[size_t(k)] = int(idx);
          }
          t.push_back(tri);
        }
        py::gil_scoped_release release;
        return std::make_shared<GroundSurface>(GroundSurface::FromMesh(v, t, source));
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("source") = "ground",
      "A GroundSurface from an (N, 3) vertex array (metres, Z up) and a (T, 3) array of vertex indices. Raises "
      "Error naming the vertex or triangle when one is not finite or out of range; triangles with no area are "
      "skipped (skipped_triangles).");
  m.def(
      "ground_from_height_field",
      [](double x0, double y0, double cell_m, const DoubleArray& heights, const std::string& source) {
        if (heights.ndim() != 2) throw Error(source + ": heights must be a list of rows of heights");
        std::vector<std::vector<double>> h(size_t(heights.shape(0)));
        for (py::ssize_t i = 0; i < heights.shape(0); ++i)
          for (py::ssize_t j = 0; j < heights.shape(1); ++j) h[size_t(i)].push_back(heights.at(i, j));
        py::gil_scoped_release release;
        return std::make_shared<GroundSurface>(
            GroundSurface::FromHeightField(Eigen::Vector2d(x0, y0), cell_m, h, source));
      },
      py::arg("x0"), py::arg("y0"), py::arg("cell_m"), py::arg("heights"), py::arg("source") = "ground",
      "A GroundSurface from a regular height field: heights[i][j] at (x0 + j * cell_m, y0 + i * cell_m).");
  m.attr("GROUND_MAX_PITCH_DEG") = kMaxGroundPitchDeg;
  m.attr("DEFAULT_SMOOTHING_S") = kDefaultBodySmoothingSeconds;
  m.attr("MAX_SMOOTHING_S") = kMaxBodySmoothingSeconds;
  m.attr("GROUND_CLEARANCE_LEGS") = kGroundClearanceLegs;
  m.attr("GROUND_REACH_LEGS") = kGroundReachLegs;
  m.attr("MAX_HOLD_FRAMES") = kMaxHoldFrames;

  m.def(
      "plan_footsteps",
      [](const py::object& clip, const DoubleArray& points, const DoubleArray& segments, const py::object& library,
         bool clamp, const std::string& preset, double max_turn_deg, const std::string& source,
         const std::string& start, const std::string& end, const py::object& ground) {
        const ImportedClip& c = ClipOf(clip, "plan_footsteps");
        const GaitLibraryIndex* lib = LibraryOf(library);
        const GroundSurface* surface = GroundOf(ground);
        FootstepPlan plan;
        std::vector<Eigen::Vector3d> toes;
        double leg = 0.0;
        {
          py::gil_scoped_release release;
          Prepared p = Prepare(c, points, segments, preset, clamp, max_turn_deg, source, start, end);
          p.options.ground = surface;
          plan = PlanPathFootsteps(*p.rig, p.path, p.segments, lib, p.options);
          toes = PlannedToePositions(*p.rig, plan);
          leg = p.rig->leg_length_m;
        }
        py::dict d = PlanDict(plan);
        py::list footsteps = d["footsteps"];
        for (size_t k = 0; k < toes.size(); ++k) footsteps[k]["toe_position"] = Vec(toes[k]);
        d["leg_length_m"] = leg;
        return d;
      },
      py::arg("clip"), py::arg("points"), py::arg("segments"), py::arg("library") = py::none(),
      py::arg("clamp") = false, py::arg("preset") = "auto", py::arg("max_turn_deg") = 40.0,
      py::arg("source") = "path", py::arg("start") = "standing", py::arg("end") = "standing",
      py::arg("ground") = py::none(),
      "Footprints along a path for the clip's skeleton. points: (N, 3) metres, Z up; segments: (K, 4) rows "
      "start_m, step_length_m, step_height_m, rise_m; max_turn_deg: largest heading change from one footprint "
      "to the next (10-90); start, end: \"standing\" (feet side by side) or \"mid-stride\"; ground: a "
      "GroundSurface the footprints are cast onto (None: the path's height plus the segments' rise). Returns a "
      "dict: start, end, footsteps (with toe_position, turning, widened_m, pitch_rad), segments, ground, "
      "warnings, max_turn_deg, turning_steps, widened_steps, sole_m (per foot L/R: heel_m, front_m, "
      "half_width_m), leg_length_m. Raises Error naming the segment when the request is infeasible (unless "
      "clamp).");

  m.def(
      "walk_path",
      [](const py::object& clip, const DoubleArray& points, const DoubleArray& segments, const py::object& library,
         double fps, double step_seconds, bool clamp, const std::string& preset, double max_turn_deg,
         const std::string& source, const std::string& start, const std::string& end, int hold_start,
         int hold_end, const py::object& ground, double smoothing_s) {
        const ImportedClip& c = ClipOf(clip, "walk_path");
        const GaitLibraryIndex* lib = LibraryOf(library);
        const GroundSurface* surface = GroundOf(ground);
        auto out = std::make_shared<ImportedClip>();
        std::shared_ptr<bvh::RawClip> exported;
        py::object raw = py::none();
        if (py::hasattr(clip, "_raw")) raw = clip.attr("_raw");
        const bvh::RawClip* layout = raw.is_none() ? nullptr : &raw.cast<const bvh::RawClip&>();
        PathWalk walk;
        double leg = 0.0;
        {
          py::gil_scoped_release release;
          Prepared p = Prepare(c, points, segments, preset, clamp, max_turn_deg, source, start, end);
          p.options.fps = fps;
          p.options.step_seconds = step_seconds;
          p.options.hold_start_frames = hold_start;
          p.options.hold_end_frames = hold_end;
          p.options.ground = surface;
          p.options.body_smoothing_s = smoothing_s;
          walk = SynthesizePathWalk(*p.rig, p.path, p.segments, lib, p.options);
          leg = p.rig->leg_length_m;
          out->skeleton = c.skeleton;
          out->unit_scale = c.unit_scale;
          out->unit_detected = c.unit_detected;
          out->units = c.units;
          out->axis_up = c.axis_up;
          out->axis_forward = c.axis_forward;
          out->up = c.up;
          out->axis_conversion = c.axis_conversion;
          out->source = c.source;
          out->standing = p.standing;
          out->motion = FromStandingMotion(c.skeleton, walk.motion, p.standing);
          // Written back in the skeleton file's own units, axes and channel layout.
          if (layout)
            exported = std::make_shared<bvh::RawClip>(
                ExportClip(out->skeleton, out->motion, *layout, out->unit_scale, out->axis_conversion));
        }
        py::object result_clip = py::cast(out);
        if (exported) result_clip.attr("_raw") = py::cast(exported);
        py::dict d = PlanDict(walk.plan);
        py::list footsteps;
        for (const PathWalkFootprint& f : walk.footprints) {
          py::dict e = FootprintDict(f.footprint);
          e["toe_position"] = Vec(f.toe_position);
          e["contact_frame"] = f.contact_frame;
          e["contact_seconds"] = f.contact_seconds;
          e["ankle_planted"] = Range(f.ankle_planted);
          e["toe_planted"] = Range(f.toe_planted);
          footsteps.append(e);
        }
        py::list swings;
        for (const PathWalkSwing& s : walk.swings) {
          py::dict e;
          e["foot"] = s.foot == 0 ? "L" : "R";
          e["from_step"] = s.from_footprint;
          e["to_step"] = s.to_footprint;
          e["start_frame"] = s.start_frame;
          e["end_frame"] = s.end_frame;
          e["clearance_m"] = s.clearance_m;
          e["segment"] = s.segment;
          swings.append(e);
        }
        py::list steps;
        for (const PathWalkStep& s : walk.steps) {
          py::dict e;
          e["from_step"] = s.from_footprint;
          e["step_length_m"] = s.step_length_m;
          e["step_height_m"] = s.step_height_m;
          e["rise_m"] = s.rise_m;
          e["seconds"] = s.seconds;
          e["outside_library"] = s.outside_library();
          e["library_side"] = LibrarySideName(s.library_side);
          e["shortened"] = s.shortened;
          steps.append(e);
        }
        d["footsteps"] = footsteps;
        d["swings"] = swings;
        d["steps"] = steps;
        d["warnings"] = walk.warnings;
        d["clip"] = result_clip;
        d["frame_count"] = out->motion.frame_count;
        d["fps"] = fps;
        d["smoothing_s"] = smoothing_s;
        d["leg_length_m"] = leg;
        d["ankle_height_m"] = py::make_tuple(walk.ankle_height_m[0], walk.ankle_height_m[1]);
        d["toe_height_m"] = py::make_tuple(walk.toe_height_m[0], walk.toe_height_m[1]);
        return d;
      },
      py::arg("clip"), py::arg("points"), py::arg("segments"), py::arg("library") = py::none(), py::arg("fps") = 30.0,
      py::arg("step_seconds") = 0.0, py::arg("clamp") = false, py::arg("preset") = "auto",
      py::arg("max_turn_deg") = 40.0, py::arg("source") = "path", py::arg("start") = "standing",
      py::arg("end") = "standing", py::arg("hold_start") = 0, py::arg("hold_end") = 0,
      py::arg("ground") = py::none(), py::arg("smoothing_s") = kDefaultBodySmoothingSeconds,
      "The walk along a path on the clip's skeleton (see plan_footsteps for points, segments, max_turn_deg, "
      "start, end and ground; hold_start, hold_end: frames of the standing pose before and after; smoothing_s: "
      "the standard deviation in seconds of the Gaussian the body and the swings are smoothed with over time, "
      "0 for none). Returns the plan's dict plus smoothing_s, clip (the walk as a Clip; its .raw is the walk in the source file's layout when the "
      "clip came from a BVH), footsteps with toe_position, contact_frame and the planted "
      "frame ranges, swings, steps, frame_count, fps, ankle_height_m and toe_height_m per side (L, R).");
}

}  // namespace walktune::python
