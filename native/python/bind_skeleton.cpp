// Imported clips and joint roles: walktune::ImportedClip as walktune._native.Clip, import_clip,
// role_presets and map_roles.
//
// Clip is walktune::ImportedClip itself (not a binding-side wrapper), so the bindings of other areas
// can take `const walktune::ImportedClip&` arguments and receive a Clip. The RawClip a clip came from
// is kept in the Python object's __dict__ (py::dynamic_attr), which costs nothing on the C++ side.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "bindings.h"
#include "walktune/anim/local_to_model_job.h"
#include "walktune/bvh/raw_clip.h"
#include "walktune/error.h"
#include "walktune/skeleton/clip_import.h"
#include "walktune/skeleton/roles.h"
#include "walktune/skeleton/standing_pose.h"

namespace py = pybind11;

namespace walktune::python {
namespace {

constexpr const char* kRawAttr = "_raw";
constexpr const char* kRotationsCacheAttr = "_rotations_cache";

py::array_t<double> Vectors(const std::vector<Eigen::Vector3d>& v) {
  py::array_t<double> out({py::ssize_t(v.size()), py::ssize_t(3)});
  double* d = out.mutable_data();
  for (size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) d[3 * i + k] = v[i][k];
  return out;
}

// Quaternions in the API's w, x, y, z order (Eigen stores x, y, z, w).
void CopyQuaternions(const Eigen::Quaterniond* q, size_t n, double* out) {
  for (size_t i = 0; i < n; ++i) {
    out[4 * i + 0] = q[i].w();
    out[4 * i + 1] = q[i].x();
    out[4 * i + 2] = q[i].y();
    out[4 * i + 3] = q[i].z();
  }
}

void CheckMotion(const ImportedClip& c) {
  const size_t n = size_t(c.motion.frame_count) * size_t(c.motion.joint_count);
  if (c.motion.joint_count != c.skeleton.joint_count() || c.motion.translations.size() != n ||
      c.motion.rotations.size() != n) {
    throw walktune::Error(c.source, 0,
                          "clip motion is inconsistent: " + std::to_string(c.motion.frame_count) +
                              " frames x " + std::to_string(c.motion.joint_count) +
                              " joints for a skeleton of " + std::to_string(c.skeleton.joint_count()) +
                              " joints");
  }
}

// Translations as a read-only (F,J,3) view of the motion (Vector3d is three packed doubles).
py::array_t<double> TranslationsView(const py::object& self) {
  const ImportedClip& c = self.cast<const ImportedClip&>();
  CheckMotion(c);
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "Vector3d must be three packed doubles");
  const py::ssize_t f = c.motion.frame_count, j = c.motion.joint_count, d = sizeof(double);
  py::array_t<double> out({f, j, py::ssize_t(3)}, {j * 3 * d, 3 * d, d},
                          reinterpret_cast<const double*>(c.motion.translations.data()), self);
  out.attr("setflags")(py::arg("write") = false);
  return out;
}

// Rotations must be reordered to w, x, y, z, so they are copied once and cached on the object.
py::object Rotations(const py::object& self) {
  if (py::hasattr(self, kRotationsCacheAttr)) return self.attr(kRotationsCacheAttr);
  const ImportedClip& c = self.cast<const ImportedClip&>();
  CheckMotion(c);
  py::array_t<double> out(
      {py::ssize_t(c.motion.frame_count), py::ssize_t(c.motion.joint_count), py::ssize_t(4)});
  double* data = out.mutable_data();
  {
    py::gil_scoped_release release;
    CopyQuaternions(c.motion.rotations.data(), c.motion.rotations.size(), data);
  }
  out.attr("setflags")(py::arg("write") = false);
  self.attr(kRotationsCacheAttr) = out;
  return std::move(out);
}

py::array_t<double> ModelPositions(const ImportedClip& c) {
  CheckMotion(c);
  auto positions = std::make_unique<std::vector<Eigen::Vector3d>>();
  {
    py::gil_scoped_release release;
    *positions = ComputeModelPositions(c.skeleton, c.motion);
  }
  // The array takes ownership of the vector instead of copying it.
  const py::ssize_t f = c.motion.frame_count, j = c.motion.joint_count, d = sizeof(double);
  const double* data = reinterpret_cast<const double*>(positions->data());
  py::capsule owner(positions.get(), [](void* p) { delete static_cast<std::vector<Eigen::Vector3d>*>(p); });
  positions.release();
  return py::array_t<double>({f, j, py::ssize_t(3)}, {j * 3 * d, 3 * d, d}, data, owner);
}

py::tuple ModelTransforms(const ImportedClip& c) {
  CheckMotion(c);
  const int frames = c.motion.frame_count, joints = c.motion.joint_count;
  py::array_t<double> positions({py::ssize_t(frames), py::ssize_t(joints), py::ssize_t(3)});
  py::array_t<double> rotations({py::ssize_t(frames), py::ssize_t(joints), py::ssize_t(4)});
  double* pos_out = positions.mutable_data();
  double* rot_out = rotations.mutable_data();
  {
    py::gil_scoped_release release;
    // One frame of scratch, reused: FK writes Eigen types, the arrays want flat doubles.
    std::vector<Eigen::Vector3d> frame_pos(joints);
    std::vector<Eigen::Quaterniond> frame_rot(joints);
    LocalToModelJob job;
    job.skeleton = &c.skeleton;
    job.out_positions = frame_pos.data();
    job.out_rotations = frame_rot.data();
    for (int f = 0; f < frames; ++f) {
      job.translations = &c.motion.translations[size_t(f) * joints];
      job.rotations = &c.motion.rotations[size_t(f) * joints];
      if (!job.Run()) throw walktune::Error(c.source, 0, "forward kinematics rejected the clip's skeleton");
      double* p = pos_out + size_t(f) * joints * 3;
      for (int j = 0; j < joints; ++j)
        for (int k = 0; k < 3; ++k) p[3 * j + k] = frame_pos[j][k];
      CopyQuaternions(frame_rot.data(), size_t(joints), rot_out + size_t(f) * joints * 4);
    }
  }
  return py::make_tuple(positions, rotations);
}


void CheckHierarchy(const std::vector<std::string>& names, const std::vector<int>& parents) {
  if (names.size() != parents.size()) {
    throw walktune::Error("map_roles: " + std::to_string(names.size()) + " joint names but " +
                          std::to_string(parents.size()) + " parents; give one parent per joint");
  }
  for (size_t i = 0; i < parents.size(); ++i) {
    if (parents[i] < -1 || parents[i] >= int(i)) {
      throw walktune::Error("map_roles: parents[" + std::to_string(i) + "] = " + std::to_string(parents[i]) +
                            " (joint '" + names[i] +
                            "'); a parent must come before its child (-1 for the root)");
    }
  }
}

py::dict UnitDetectionDict(const UnitDetection& u) {
  py::dict d;
  d["metres_per_unit"] = u.metres_per_unit;
  d["rule"] = u.rule;
  d["leg_length_units"] = u.leg_length_units;
  d["pelvis_height_units"] = u.pelvis_height_units;
  d["span_units"] = u.span_units;
  d["warnings"] = u.warnings;
  return d;
}

py::dict UpAxisDict(const UpAxisDetection& u) {
  py::dict d;
  d["axis"] = u.axis;
  d["rule"] = u.rule;
  d["agreement"] = u.agreement;
  d["warnings"] = u.warnings;
  return d;
}

const bvh::RawClip& RawOf(const py::object& raw, const char* what) {
  if (!py::isinstance<bvh::RawClip>(raw))
    throw py::type_error(std::string(what) +
                         ": raw must be a walktune._native.RawClip (from read_bvh or parse_bvh), got " +
                         std::string(py::str(py::type::of(raw).attr("__name__"))));
  return raw.cast<const bvh::RawClip&>();
}

}  // namespace

const ImportedClip& ClipOf(const py::object& clip, const char* what) {
  if (!py::isinstance<ImportedClip>(clip))
    throw py::type_error(std::string(what) + ": clip must be a walktune._native.Clip (from import_clip), got " +
                         std::string(py::str(py::type::of(clip).attr("__name__"))));
  return clip.cast<const ImportedClip&>();
}

// Shared with bind_gait.cpp (declared there): the role dictionary of the Python API.
py::dict LimbDict(const LimbRoles& l) {
  py::dict d;
  d["hip"] = l.hip;
  d["knee"] = l.knee;
  d["ankle"] = l.ankle;
  d["toe"] = l.toe;
  d["clavicle"] = l.clavicle;
  d["shoulder"] = l.shoulder;
  d["elbow"] = l.elbow;
  d["wrist"] = l.wrist;
  return d;
}

py::dict RoleMapToDict(const RoleMap& roles) {
  py::dict d;
  d["preset"] = roles.preset;
  d["pelvis"] = roles.pelvis;
  d["spine"] = roles.spine;
  d["neck"] = roles.neck;
  d["head"] = roles.head;
  d["left"] = LimbDict(roles.limb(Side::kLeft));
  d["right"] = LimbDict(roles.limb(Side::kRight));
  std::vector<std::string> missing;
  d["complete"] = roles.IsComplete(&missing);
  d["missing"] = missing;
  return d;
}

void BindSkeleton(py::module_& m) {
  py::class_<ImportedClip, std::shared_ptr<ImportedClip>>(
      m, "Clip", py::dynamic_attr(),
      "A clip in the core's conventions: metres, right-handed, Z up. Arrays are read-only; "
      "quaternions are w, x, y, z.")
      .def_property_readonly("source", [](const ImportedClip& c) { return c.source; })
      .def_property_readonly("joint_count", [](const ImportedClip& c) { return c.skeleton.joint_count(); })
      .def_property_readonly("joint_names", [](const ImportedClip& c) { return c.skeleton.names; })
      .def_property_readonly("parents", [](const ImportedClip& c) { return c.skeleton.parents; })
      .def_property_readonly(
          "rest_translations", [](const ImportedClip& c) { return Vectors(c.skeleton.rest_translations); },
          "(J,3) local rest offsets, metres.")
      .def_property_readonly(
          "rest_rotations",
          [](const ImportedClip& c) {
            py::array_t<double> out({py::ssize_t(c.skeleton.rest_rotations.size()), py::ssize_t(4)});
            CopyQuaternions(c.skeleton.rest_rotations.data(), c.skeleton.rest_rotations.size(),
                            out.mutable_data());
            return out;
          },
          "(J,4) local rest orientations, w, x, y, z.")
      .def_property_readonly("has_end_site",
                             [](const ImportedClip& c) {
                               return std::vector<bool>(c.skeleton.has_end_site.begin(),
                                                        c.skeleton.has_end_site.end());
                             })
      .def_property_readonly(
          "end_sites", [](const ImportedClip& c) { return Vectors(c.skeleton.end_sites); },
          "(J,3) local end-site offsets, metres (zero where a joint has none).")
      .def_property_readonly("frame_count", [](const ImportedClip& c) { return c.motion.frame_count; })
      .def_property_readonly("fps", [](const ImportedClip& c) { return c.motion.fps; })
      .def_property_readonly(
          "unit_scale", [](const ImportedClip& c) { return c.unit_scale; },
          "Metres per file unit used on import.")
      .def_property_readonly("unit_detected", [](const ImportedClip& c) { return c.unit_detected; })
      .def_property_readonly(
          "unit_evidence", [](const ImportedClip& c) { return UnitDetectionDict(c.units); },
          "How the unit was chosen: rule (leg, pelvis, span or given) and the lengths in file units.")
      .def_property_readonly("axis_up", [](const ImportedClip& c) { return c.axis_up; })
      .def_property_readonly("axis_forward", [](const ImportedClip& c) { return c.axis_forward; })
      .def_property_readonly(
          "up_evidence", [](const ImportedClip& c) { return UpAxisDict(c.up); },
          "How the up axis was chosen: rule (motion, given or default) and the agreement over frames.")
      .def_property_readonly(
          "warnings", [](const ImportedClip& c) { return c.warnings; },
          "Doubts of the unit and axis detection, one sentence each.")
      .def_property_readonly(
          "axis_conversion",
          [](const ImportedClip& c) {
            py::array_t<double> out({3, 3});
            auto v = out.mutable_unchecked<2>();
            for (int r = 0; r < 3; ++r)
              for (int k = 0; k < 3; ++k) v(r, k) = c.axis_conversion(r, k);
            return out;
          },
          "(3,3) rotation taking file axes to the core's (core = M @ file).")
      .def_property_readonly("translations", &TranslationsView,
                             "(F,J,3) local translations per frame, metres (a read-only view).")
      .def_property_readonly("rotations", &Rotations,
                             "(F,J,4) local pose rotations per frame, w, x, y, z (read-only, computed once).")
      .def_property_readonly(
          "raw",
          [](const py::object& self) -> py::object {
            if (py::hasattr(self, kRawAttr)) return self.attr(kRawAttr);
            return py::none();
          },
          "The RawClip this clip was imported from (None for clips made otherwise).")
      .def_property_readonly(
          "standing_rotations",
          [](const ImportedClip& c) -> py::object {
            if (c.standing.empty()) return py::none();
            py::array_t<double> out({py::ssize_t(c.standing.size()), py::ssize_t(4)});
            CopyQuaternions(c.standing.data(), c.standing.size(), out.mutable_data());
            return std::move(out);
          },
          "(J,4) standing world rotation per joint the clip carries (w, x, y, z), or None when it is "
          "computed from its frames where needed (see standing_offsets).")
      .def("model_positions", &ModelPositions, "(F,J,3) world joint positions per frame, metres.")
      .def("model_transforms", &ModelTransforms,
           "World joint positions (F,J,3) and orientations (F,J,4, w, x, y, z) per frame.")
      .def("__repr__", [](const ImportedClip& c) {
        return "<walktune Clip '" + c.source + "': " + std::to_string(c.skeleton.joint_count()) +
               " joints, " + std::to_string(c.motion.frame_count) + " frames at " +
               std::to_string(c.motion.fps) + " fps>";
      });

  m.def(
      "import_clip",
      [](const py::object& raw, double unit_scale, const std::string& axis_forward,
         const std::string& axis_up) {
        const bvh::RawClip& clip = RawOf(raw, "import_clip");
        ImportOptions options;
        options.unit_scale = unit_scale;
        options.axis_forward = axis_forward;
        options.axis_up = axis_up;
        std::shared_ptr<ImportedClip> imported;
        {
          py::gil_scoped_release release;
          imported = std::make_shared<ImportedClip>(ImportClip(clip, options));
        }
        py::object out = py::cast(imported);
        out.attr(kRawAttr) = raw;
        return out;
      },
      py::arg("raw"), py::arg("unit_scale") = 0.0, py::arg("axis_forward") = "", py::arg("axis_up") = "",
      "Converts a RawClip to metres, Z up. unit_scale 0 detects it from the skeleton and the motion; an "
      "empty axis_up is detected from the motion and an empty axis_forward follows it.");

  m.def(
      "detect_units",
      [](const py::object& raw, const std::string& axis_up) {
        const bvh::RawClip& clip = RawOf(raw, "detect_units");
        UnitDetection u;
        {
          py::gil_scoped_release release;
          u = DetectUnits(clip, axis_up);
        }
        return UnitDetectionDict(u);
      },
      py::arg("raw"), py::arg("axis_up") = "",
      "The detected unit (metres_per_unit 0.0 when nothing fits) and its evidence, as a dict.");

  m.def(
      "detect_up_axis",
      [](const py::object& raw) {
        const bvh::RawClip& clip = RawOf(raw, "detect_up_axis");
        UpAxisDetection u;
        {
          py::gil_scoped_release release;
          u = DetectUpAxis(clip);
        }
        return UpAxisDict(u);
      },
      py::arg("raw"), "The up axis detected from the motion and how, as a dict.");

  m.def("role_presets", &RolePresetNames, "Names of the joint-role presets, in auto-detection order.");

  m.def(
      "map_roles",
      [](const std::vector<std::string>& names, const std::vector<int>& parents, const std::string& preset) {
        CheckHierarchy(names, parents);
        return RoleMapToDict(MapRoles(names, parents, preset));
      },
      py::arg("joint_names"), py::arg("parents"), py::arg("preset") = "auto",
      "Maps joint names to roles; indices are -1 where a role is unmapped.");

  m.def(
      "clip_from_rest",
      [](const std::vector<std::string>& names, const std::vector<int>& parents,
         const py::array_t<double, py::array::c_style | py::array::forcecast>& rest_translations,
         const py::array_t<double, py::array::c_style | py::array::forcecast>& rest_rotations,
         const std::string& source, const py::object& standing_offsets) {
        CheckHierarchy(names, parents);
        const py::ssize_t n = py::ssize_t(names.size());
        if (n == 0) throw walktune::Error(source, 0, "a rig needs at least one joint");
        if (rest_translations.ndim() != 2 || rest_translations.shape(0) != n || rest_translations.shape(1) != 3)
          throw walktune::Error(source, 0, "rest_translations must be a (" + std::to_string(n) + ", 3) array");
        if (rest_rotations.ndim() != 2 || rest_rotations.shape(0) != n || rest_rotations.shape(1) != 4)
          throw walktune::Error(source, 0, "rest_rotations must be a (" + std::to_string(n) + ", 4) array (w, x, y, z)");
        auto clip = std::make_shared<ImportedClip>();
        clip->source = source;
        Skeleton& sk = clip->skeleton;
        sk.names = names;
        sk.parents = parents;
        const double* t = rest_translations.data();
        const double* q = rest_rotations.data();
        for (py::ssize_t j = 0; j < n; ++j) {
          const Eigen::Vector3d tj(t[3 * j], t[3 * j + 1], t[3 * j + 2]);
          Eigen::Quaterniond qj(q[4 * j], q[4 * j + 1], q[4 * j + 2], q[4 * j + 3]);
          if (!tj.allFinite() || !qj.coeffs().allFinite() || qj.norm() < 1e-6)
            throw walktune::Error(source, 0, "joint '" + names[size_t(j)] + "': rest transform is not finite or its rotation is zero");
          qj.normalize();
          sk.rest_translations.push_back(tj);
          sk.rest_rotations.push_back(qj);
          sk.rotation_orders.push_back(RotationOrder::kZXY);
          sk.has_end_site.push_back(false);
          sk.end_sites.push_back(Eigen::Vector3d::Zero());
        }
        clip->motion.frame_count = 1;
        clip->motion.joint_count = int(n);
        clip->motion.fps = 30.0;
        clip->motion.translations = sk.rest_translations;
        clip->motion.rotations.assign(size_t(n), Eigen::Quaterniond::Identity());
        if (!standing_offsets.is_none()) {
          const auto d = standing_offsets.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
          if (d.ndim() != 2 || d.shape(0) != n || d.shape(1) != 4)
            throw walktune::Error(source, 0, "standing_offsets must be a (" + std::to_string(n) +
                                                 ", 4) array (w, x, y, z per joint)");
          std::vector<Eigen::Quaterniond> offsets;
          for (py::ssize_t j = 0; j < n; ++j)
            offsets.emplace_back(d.data()[4 * j], d.data()[4 * j + 1], d.data()[4 * j + 2], d.data()[4 * j + 3]);
          try {
            clip->standing = StandingFromOffsets(sk, offsets);
          } catch (const walktune::Error& e) {
            throw walktune::Error(source, 0, e.message());
          }
        }
        return clip;
      },
      py::arg("joint_names"), py::arg("parents"), py::arg("rest_translations"), py::arg("rest_rotations"),
      py::arg("source") = "rig", py::arg("standing_offsets") = py::none(),
      "A Clip of one rest frame from a rig's hierarchy: local rest offsets (J,3, metres, Z up) and local "
      "rest orientations (J,4, w, x, y, z; a Blender bone's frame). Parents must come before children. "
      "standing_offsets (J,4, from standing_offsets() of the clip the rig was built from) gives its standing "
      "pose; without them it is computed from the rest pose and the joint roles.");

  m.def(
      "standing_positions",
      [](const py::object& clip, const std::string& preset) {
        const ImportedClip& c = ClipOf(clip, "standing_positions");
        const size_t n = static_cast<size_t>(c.skeleton.joint_count());
        std::vector<Eigen::Vector3d> joints(n), ends(n);
        {
          py::gil_scoped_release release;
          const RoleMap roles = MapRoles(c.skeleton.names, c.skeleton.parents, preset);
          const Skeleton standing = StandingSkeleton(c.skeleton, StandingRotationsOf(c, roles));
          // The standing skeleton's rest pose is the standing figure: FK of its rest offsets.
          const std::vector<Eigen::Quaterniond> identity(n, Eigen::Quaterniond::Identity());
          std::vector<Eigen::Quaterniond> world(n);
          LocalToModelJob job;
          job.skeleton = &standing;
          job.translations = standing.rest_translations.data();
          job.rotations = identity.data();
          job.out_positions = joints.data();
          job.out_rotations = world.data();
          if (n > 0 && !job.Run())
            throw walktune::Error(c.source, 0, "forward kinematics rejected the clip's standing skeleton");
          for (size_t j = 0; j < n; ++j)
            ends[j] = standing.has_end_site[j] ? Eigen::Vector3d(joints[j] + world[j] * standing.end_sites[j])
                                               : joints[j];
        }
        return py::make_tuple(Vectors(joints), Vectors(ends));
      },
      py::arg("clip"), py::arg("preset") = "auto",
      "World positions of the joints (J,3) and of their end sites (J,3; a joint without one repeats its "
      "own position) in the clip's standing pose, metres, Z up, the root at its rest offset: the figure "
      "standing whatever the file's rest pose (walktune/skeleton/standing_pose.h).");

  m.def(
      "standing_offsets",
      [](const py::object& clip, const std::string& preset) {
        const ImportedClip& c = ClipOf(clip, "standing_offsets");
        std::vector<Eigen::Quaterniond> offsets;
        {
          py::gil_scoped_release release;
          const RoleMap roles = MapRoles(c.skeleton.names, c.skeleton.parents, preset);
          offsets = StandingOffsets(c.skeleton, StandingRotationsOf(c, roles));
        }
        py::array_t<double> out({py::ssize_t(offsets.size()), py::ssize_t(4)});
        CopyQuaternions(offsets.data(), offsets.size(), out.mutable_data());
        return out;
      },
      py::arg("clip"), py::arg("preset") = "auto",
      "(J,4) world rotation from each joint's rest frame to its frame in the clip's standing pose (w, x, y, z; "
      "computed from the frames, walktune/skeleton/standing_pose.h). It does not depend on the axes of the "
      "joint frames in the rest pose, so an armature built on the clip's rest stores it and gives it to "
      "clip_from_rest.");
}

}  // namespace walktune::python
