// Gait analysis as walktune._native.analyze_gait: contacts, steps and gait cycles of an imported clip.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.h"
#include "walktune/anim/local_to_model_job.h"
#include "walktune/error.h"
#include "walktune/gait/gait_analysis.h"
#include "walktune/skeleton/clip_import.h"
#include "walktune/skeleton/roles.h"
#include "walktune/skeleton/standing_pose.h"

namespace py = pybind11;

namespace walktune::python {

namespace {

py::list Vec3(const Eigen::Vector3d& v) {
  py::list out;
  for (int k = 0; k < 3; ++k) out.append(v[k]);
  return out;
}

py::dict GaitToDict(const GaitAnalysis& g, const RoleMap& roles) {
  py::dict d;
  d["first_frame"] = g.first_frame;
  d["direction"] = Vec3(g.direction);
  d["speed_mps"] = g.speed_mps;
  d["leg_length_m"] = g.leg_length_m;
  d["roles"] = RoleMapToDict(roles);
  py::list contacts;
  for (const FootContact& c : g.contacts) {
    py::dict e;
    e["foot"] = SideName(c.foot);
    e["start_frame"] = c.start_frame;
    e["end_frame"] = c.end_frame;
    e["position"] = Vec3(c.position);
    contacts.append(e);
  }
  d["contacts"] = contacts;
  py::list steps;
  for (const Step& s : g.steps) {
    py::dict e;
    e["foot"] = SideName(s.foot);
    e["contact_frame"] = s.contact_frame;
    e["step_length_m"] = s.step_length_m;
    e["step_height_m"] = s.step_height_m;
    e["rise_m"] = s.rise_m;
    steps.append(e);
  }
  d["steps"] = steps;
  py::list cycles;
  for (const GaitCycle& c : g.cycles) {
    py::dict e;
    e["foot"] = SideName(c.foot);
    e["start_frame"] = c.start_frame;
    e["end_frame"] = c.end_frame;
    cycles.append(e);
  }
  d["cycles"] = cycles;
  return d;
}

}  // namespace

void BindGait(py::module_& m) {
  const GaitOptions defaults;
  m.def(
      "analyze_gait",
      [](const ImportedClip& clip, const std::string& preset, int first_frame, double contact_speed_mps,
         double contact_height_m, double min_contact_seconds) {
        const int frames = clip.motion.frame_count;
        if (first_frame < -1 || (first_frame >= 0 && first_frame >= frames)) {
          throw walktune::Error(clip.source, 0,
                                "analyze_gait: first_frame " + std::to_string(first_frame) +
                                    " is outside the clip's frames 0.." + std::to_string(frames - 1) +
                                    " (-1 detects it)");
        }
        GaitOptions options;
        options.first_frame = first_frame;
        options.contact_speed_mps = contact_speed_mps;
        options.contact_height_m = contact_height_m;
        options.min_contact_seconds = min_contact_seconds;
        RoleMap roles;
        GaitAnalysis gait;
        {
          py::gil_scoped_release release;
          roles = MapRoles(clip.skeleton.names, clip.skeleton.parents, preset);
          const std::vector<Eigen::Vector3d> positions = ComputeModelPositions(clip.skeleton, clip.motion);
          // Rest geometry (ankle heights) comes from the standing skeleton, not the file's rest pose.
          const Skeleton standing = StandingSkeleton(clip.skeleton, StandingRotationsOf(clip, roles));
          gait = AnalyzeGait(standing, roles, positions, frames, clip.motion.fps, options);
        }
        return GaitToDict(gait, roles);
      },
      py::arg("clip"), py::arg("preset") = "auto", py::arg("first_frame") = -1,
      py::arg("contact_speed_mps") = defaults.contact_speed_mps,
      py::arg("contact_height_m") = defaults.contact_height_m,
      py::arg("min_contact_seconds") = defaults.min_contact_seconds,
      "Finds foot contacts, steps (length, height, rise) and gait cycles of a clip. first_frame -1 "
      "skips the synthetic T-pose frame of cgspeed files.");
}

}  // namespace walktune::python
