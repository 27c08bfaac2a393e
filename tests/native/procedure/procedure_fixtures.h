#pragma once

// Shared helpers of the procedure tests: loading a skeleton fixture with its roles, a small FK of our
// own (so these tests check the procedure against the documented convention
// local = T(translation) * R(rest_rotation * pose_rotation), not against another module), and the
// parameter vector of a walk with a given step length and height in metres.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "test_paths.h"
#include "walktune/bvh/bvh_reader.h"
#include "walktune/procedure/params.h"
#include "walktune/procedure/walk_procedure.h"
#include "walktune/skeleton/clip_import.h"
#include "walktune/skeleton/roles.h"

namespace walktune::testing {

struct LoadedSkeleton {
  bvh::RawClip raw;
  ImportedClip clip;
  RoleMap roles;
};

inline LoadedSkeleton LoadBvhSkeleton(const std::string& path) {
  LoadedSkeleton s;
  s.raw = bvh::ReadBvhFile(path);
  s.clip = ImportClip(s.raw);
  s.roles = MapRoles(s.clip.skeleton.names, s.clip.skeleton.parents, "auto");
  return s;
}

inline std::string FixtureSkeleton(const std::string& name) {
  return TestDataDir() + "/bvh/skeletons/" + name;
}

// The three hand-written fixtures: CMU cgspeed names, Mixamo names, Rigify metarig names.
inline std::vector<std::string> FixtureSkeletonNames() {
  return {"cmu_like.bvh", "mixamo_like.bvh", "rigify_metarig.bvh"};
}

// World positions [frame * joint_count + joint] by the skeleton's documented convention; the world
// rotations too, laid out the same way, when `rotations` is given.
inline std::vector<Eigen::Vector3d> WorldPositions(const Skeleton& sk, const Motion& m,
                                                   std::vector<Eigen::Quaterniond>* rotations = nullptr) {
  const int n = sk.joint_count();
  std::vector<Eigen::Vector3d> out(static_cast<size_t>(m.frame_count) * static_cast<size_t>(n));
  std::vector<Eigen::Quaterniond> rot(static_cast<size_t>(n));
  if (rotations) rotations->resize(out.size());
  for (int f = 0; f < m.frame_count; ++f) {
    for (int j = 0; j < n; ++j) {
      const int p = sk.parents[size_t(j)];
      const Eigen::Quaterniond local = sk.rest_rotations[size_t(j)] * m.rotation(f, j);
      const Eigen::Vector3d& t = m.translation(f, j);
      const size_t row = size_t(f) * size_t(n);
      if (p < 0) {
        out[row + size_t(j)] = t;
        rot[size_t(j)] = local;
      } else {
        out[row + size_t(j)] = out[row + size_t(p)] + rot[size_t(p)] * t;
        rot[size_t(j)] = rot[size_t(p)] * local;
      }
      if (rotations) (*rotations)[size_t(f) * size_t(n) + size_t(j)] = rot[size_t(j)];
    }
  }
  return out;
}

// Defaults with the step length and height set in metres for a rig.
inline std::vector<double> WalkParams(const WalkRig& rig, double step_length_m, double step_height_m) {
  std::vector<double> p = DefaultParams();
  p[kStepLength] = step_length_m / rig.leg_length_m;
  p[kStepHeight] = step_height_m / rig.leg_length_m;
  return p;
}

}  // namespace walktune::testing
