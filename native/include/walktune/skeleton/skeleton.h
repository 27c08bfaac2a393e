#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "walktune/math/euler.h"

namespace walktune {

// Built, immutable runtime skeleton in metres, right-handed, Z up (Blender's convention).
// Joints are in depth-first order with parents[i] < i, so FK is one forward pass.
// A joint's local transform is  T(translation) * R(rest_rotation * pose_rotation), where translation
// is the rest offset unless the motion carries its own (BVH position channels). Skeletons from BVH have
// identity rest rotations; rigs from Blender carry their bones' rest orientation there.
struct Skeleton {
  std::vector<std::string> names;
  std::vector<int> parents;                        // -1 for the root.
  std::vector<Eigen::Vector3d> rest_translations;  // Local offsets, metres.
  std::vector<Eigen::Quaterniond> rest_rotations;  // Local rest orientation.
  std::vector<RotationOrder> rotation_orders;      // From the file; used when writing back.
  std::vector<bool> has_end_site;
  std::vector<Eigen::Vector3d> end_sites;          // Local, metres (zero when absent).

  int joint_count() const { return int(names.size()); }
  int Find(const std::string& name) const;  // -1 if absent.
};

// Per-frame local pose of every joint: the runtime animation data.
struct Motion {
  int frame_count = 0;
  int joint_count = 0;
  double fps = 0.0;
  std::vector<Eigen::Vector3d> translations;    // [frame * joint_count + joint], metres.
  std::vector<Eigen::Quaterniond> rotations;    // [frame * joint_count + joint], pose rotation.

  const Eigen::Vector3d& translation(int frame, int joint) const {
    return translations[size_t(frame) * joint_count + joint];
  }
  const Eigen::Quaterniond& rotation(int frame, int joint) const {
    return rotations[size_t(frame) * joint_count + joint];
  }
};

}  // namespace walktune
