#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace walktune {

// Rotation modes of a Blender pose bone. Euler modes name the axes in the order they are applied:
// kXYZ is R = Rz * Ry * Rx (the reverse of a BVH CHANNELS order).
enum class BasisMode { kQuaternion, kXYZ, kXZY, kYXZ, kYZX, kZXY, kZYX };

// Pose-bone basis rotations of every joint on every frame, for keying an armature.
//
// A bone's basis rotation is its local pose rotation seen in the bone's own rest frame:
// to_bone[j] * pose_j * to_bone[j]^T, with to_bone[j] = B_j^T * G_rest_j (bone rest orientation and
// the joint's world rest rotation), so no forward kinematics is needed. Quaternion joints get
// (w, x, y, z) with signs made continuous over frames, so linear F-curves do not pass through zero;
// Euler joints get (x, y, z, 0) in radians, unwrapped over frames so keys do not jump by a turn.
// This is the importer's hot loop, which is why it is in the core rather than in numpy.
struct BoneBasisJob {
  // Job input.
  // frame_count * joint_count local pose rotations as w, x, y, z (the layout numpy and Blender use).
  const double* rotations_wxyz = nullptr;
  int frame_count = 0;
  int joint_count = 0;
  const Eigen::Matrix3d* to_bone = nullptr;       // joint_count.
  const BasisMode* modes = nullptr;               // joint_count.
  // Job output: frame_count * joint_count * 4 values, [frame][joint][component].
  float* out = nullptr;  // Single precision: what F-curves store.

  // Validates job parameters.
  bool Validate() const;
  // Runs the job; returns false (and does nothing) when Validate() fails.
  bool Run() const;
};

}  // namespace walktune
