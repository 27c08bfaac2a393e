#pragma once

// A deliberately naive forward kinematics in the file's own units and axes, written from the BVH
// definition (each joint: 4x4 translation by its OFFSET or position channels, then one 4x4 rotation
// per rotation channel in listed order) and sharing no code with the core's import, Euler or FK.
// Tests compare the core against it.

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "walktune/bvh/raw_clip.h"

namespace walktune::testing {

inline Eigen::Matrix4d ReferenceAxisRotation(int axis, double degrees) {
  const double r = degrees * 3.14159265358979323846 / 180.0;
  const double c = std::cos(r), s = std::sin(r);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  m(a1, a1) = c;
  m(a1, a2) = -s;
  m(a2, a1) = s;
  m(a2, a2) = c;
  return m;
}

// World matrices of every joint on one frame, file units and axes.
inline std::vector<Eigen::Matrix4d> ReferenceFileMatrices(const bvh::RawClip& clip, int frame) {
  std::vector<Eigen::Matrix4d> world(clip.joints.size());
  for (size_t j = 0; j < clip.joints.size(); ++j) {
    const bvh::RawJoint& joint = clip.joints[j];
    Eigen::Vector3d t = joint.offset;
    Eigen::Matrix4d rotation = Eigen::Matrix4d::Identity();
    for (size_t c = 0; c < joint.channels.size(); ++c) {
      const double v = clip.Value(frame, joint.first_channel + int(c));
      const int kind = int(joint.channels[c]);
      if (kind < 3)
        t[kind] = v;
      else
        rotation = rotation * ReferenceAxisRotation(kind - 3, v);
    }
    Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
    local.block<3, 1>(0, 3) = t;
    local = local * rotation;
    world[j] = joint.parent < 0 ? local : Eigen::Matrix4d(world[size_t(joint.parent)] * local);
  }
  return world;
}

// World positions in the core's frame: metres, Z up, through the given conversion and scale.
inline std::vector<Eigen::Vector3d> ReferenceCorePositions(const bvh::RawClip& clip, int frame,
                                                           const Eigen::Matrix3d& conversion,
                                                           double metres_per_unit) {
  const std::vector<Eigen::Matrix4d> world = ReferenceFileMatrices(clip, frame);
  std::vector<Eigen::Vector3d> out(world.size());
  for (size_t j = 0; j < world.size(); ++j)
    out[j] = conversion * (metres_per_unit * Eigen::Vector3d(world[j].block<3, 1>(0, 3)));
  return out;
}

}  // namespace walktune::testing
