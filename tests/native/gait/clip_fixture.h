#pragma once

// Loads a shared CMU clip through the real pipeline (BVH reader, import, roles, FK) for gait tests.

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "test_paths.h"
#include "walktune/anim/local_to_model_job.h"
#include "walktune/bvh/bvh_reader.h"
#include "walktune/gait/gait_analysis.h"
#include "walktune/skeleton/clip_import.h"
#include "walktune/skeleton/roles.h"

namespace walktune::testing {

// The 22 clips of ../shared/mocap/ (SOURCES.md there describes them).
inline const std::vector<std::string>& SharedClipNames() {
  static const std::vector<std::string> names = {
      "cmu_02_01_walk.bvh",
      "cmu_02_02_walk.bvh",
      "cmu_03_01_walk_uneven_terrain.bvh",
      "cmu_03_03_walk_uneven_terrain.bvh",
      "cmu_03_04_walk_uneven_terrain.bvh",
      "cmu_05_01_walk.bvh",
      "cmu_07_01_walk.bvh",
      "cmu_07_03_walk.bvh",
      "cmu_07_04_slow_walk.bvh",
      "cmu_07_05_slow_walk.bvh",
      "cmu_07_08_walk.bvh",
      "cmu_07_11_walk.bvh",
      "cmu_07_12_brisk_walk.bvh",
      "cmu_08_01_walk.bvh",
      "cmu_08_04_slow_walk.bvh",
      "cmu_08_05_walk_stride.bvh",
      "cmu_08_06_walk.bvh",
      "cmu_08_07_walk_exaggerated_stride.bvh",
      "cmu_08_10_walk.bvh",
      "cmu_08_11_slow_walk_stride.bvh",
      "cmu_143_16_walk_and_step_over.bvh",
      "cmu_143_17_walk_up_stairs_and_over.bvh",
  };
  return names;
}

struct LoadedClip {
  ImportedClip clip;
  RoleMap roles;
  std::vector<Eigen::Vector3d> positions;  // [frame * joint_count + joint]
  int frames = 0;
  double fps = 0.0;
  int joints = 0;

  const Eigen::Vector3d& At(int frame, int joint) const {
    return positions[size_t(frame) * size_t(joints) + size_t(joint)];
  }
};

inline LoadedClip LoadSharedClip(const std::string& name) {
  LoadedClip out;
  out.clip = ImportClip(bvh::ReadBvhFile(SharedClip(name)));
  out.roles = MapRoles(out.clip.skeleton.names, out.clip.skeleton.parents, "auto");
  out.positions = ComputeModelPositions(out.clip.skeleton, out.clip.motion);
  out.frames = out.clip.motion.frame_count;
  out.fps = out.clip.motion.fps;
  out.joints = out.clip.skeleton.joint_count();
  return out;
}

// Smoothed horizontal ankle speed (central difference, centred 40 ms mean), for checks that must not
// reuse the analysis' own code.
inline std::vector<double> AnkleSpeed(const LoadedClip& c, int ankle, int first) {
  const int m = c.frames - first;
  std::vector<double> raw(size_t(m), 0.0), out(size_t(m), 0.0);
  for (int i = 1; i + 1 < m; ++i) {
    const Eigen::Vector3d d = c.At(first + i + 1, ankle) - c.At(first + i - 1, ankle);
    raw[size_t(i)] = std::hypot(d.x(), d.y()) * c.fps / 2.0;
  }
  const int h = std::max(1, int(std::lround(0.02 * c.fps)));
  for (int i = 0; i < m; ++i) {
    double s = 0.0;
    int n = 0;
    for (int j = std::max(0, i - h); j <= std::min(m - 1, i + h); ++j, ++n) s += raw[size_t(j)];
    out[size_t(i)] = s / n;
  }
  return out;
}

}  // namespace walktune::testing
