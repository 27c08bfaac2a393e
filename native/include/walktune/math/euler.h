#pragma once

#include <Eigen/Geometry>

namespace walktune {

// Order in which three rotation channels appear in a BVH CHANNELS line, e.g. kZYX for
// "Zrotation Yrotation Xrotation". The rotation is R = R_first * R_second * R_third (BVH convention:
// rotations are applied to the child in listed order, outermost first).
enum class RotationOrder { kXYZ, kXZY, kYXZ, kYZX, kZXY, kZYX };

// Axis index (0 = X, 1 = Y, 2 = Z) of the i-th channel of an order.
int RotationOrderAxis(RotationOrder order, int i);

// Angles in degrees, given in channel order (angles[0] is the first channel's angle).
Eigen::Quaterniond EulerToQuaternion(RotationOrder order, const Eigen::Vector3d& angles_deg);

// Inverse of EulerToQuaternion: angles in degrees in channel order. Continuous with `hint` (degrees)
// where given, so that written curves do not jump by 360.
Eigen::Vector3d QuaternionToEuler(RotationOrder order, const Eigen::Quaterniond& q);
Eigen::Vector3d QuaternionToEuler(RotationOrder order, const Eigen::Quaterniond& q,
                                  const Eigen::Vector3d& hint_deg);

}  // namespace walktune
