#include "walktune/math/euler.h"

#include <cmath>

namespace walktune {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;

// Axis indices per order, in channel order.
constexpr int kOrderAxes[6][3] = {
    {0, 1, 2},  // kXYZ
    {0, 2, 1},  // kXZY
    {1, 0, 2},  // kYXZ
    {1, 2, 0},  // kYZX
    {2, 0, 1},  // kZXY
    {2, 1, 0},  // kZYX
};

// Below this |cos(middle angle)| the first and third axes are treated as aligned (gimbal lock): only
// their sum or difference is defined, so the split between them is chosen rather than computed.
constexpr double kGimbalCos = 1e-9;

Eigen::Matrix3d AxisRotation(int axis, double radians) {
  return Eigen::AngleAxisd(radians, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

// Angle of a rotation matrix known to be a rotation about `axis`.
double AngleAbout(const Eigen::Matrix3d& m, int axis) {
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  return std::atan2(m(a2, a1), m(a1, a1));
}

// Wraps `deg` by whole turns to the value nearest `target`.
double WrapNear(double deg, double target) {
  return deg - 360.0 * std::round((deg - target) / 360.0);
}

double WrapTo180(double deg) { return WrapNear(deg, 0.0); }

double SquaredDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).squaredNorm();
}

struct Decomposition {
  Eigen::Vector3d angles_deg;  // Principal solution, middle angle in [-90, 90].
  bool locked = false;         // First and third axes aligned.
  double lock_sign = 1.0;      // When locked, only (first + lock_sign * third) is defined.
};

// Decomposes R = R_i(a) * R_j(b) * R_k(c). The middle angle comes from R(i, k) = s * sin(b), with s
// the parity of the axis permutation; the first from the remaining entries of row j and k of column
// k, and the third from the residual rotation, which stays exact even close to gimbal lock.
Decomposition Decompose(RotationOrder order, const Eigen::Matrix3d& r, double first_when_locked_rad) {
  const int* ax = kOrderAxes[int(order)];
  const int i = ax[0], j = ax[1], k = ax[2];
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;  // Even permutation of XYZ.
  Decomposition d;
  const double sb = std::max(-1.0, std::min(1.0, s * r(i, k)));
  const double b = std::asin(sb);
  const double cb = std::sqrt(std::max(0.0, 1.0 - sb * sb));
  double a;
  if (cb > kGimbalCos) {
    a = std::atan2(-s * r(j, k), r(k, k));
  } else {
    d.locked = true;
    a = first_when_locked_rad;
    // With b = +-90 degrees, R_j(b) maps axis k onto +-axis i, so R = R_i(a +- c) * R_j(b).
    const Eigen::Vector3d k_after = AxisRotation(j, b) * Eigen::Vector3d::Unit(k);
    d.lock_sign = k_after[i] >= 0 ? 1.0 : -1.0;
  }
  const Eigen::Matrix3d residual = (AxisRotation(i, a) * AxisRotation(j, b)).transpose() * r;
  const double c = AngleAbout(residual, k);
  d.angles_deg = Eigen::Vector3d(a * kRadToDeg, b * kRadToDeg, c * kRadToDeg);
  return d;
}

}  // namespace

int RotationOrderAxis(RotationOrder order, int i) { return kOrderAxes[int(order)][i]; }

Eigen::Quaterniond EulerToQuaternion(RotationOrder order, const Eigen::Vector3d& angles_deg) {
  const int* ax = kOrderAxes[int(order)];
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int n = 0; n < 3; ++n)
    q = q * Eigen::Quaterniond(Eigen::AngleAxisd(angles_deg[n] * kDegToRad, Eigen::Vector3d::Unit(ax[n])));
  return q.normalized();
}

Eigen::Vector3d QuaternionToEuler(RotationOrder order, const Eigen::Quaterniond& q) {
  const Decomposition d = Decompose(order, q.normalized().toRotationMatrix(), 0.0);
  Eigen::Vector3d out = d.angles_deg;
  for (int n = 0; n < 3; ++n) out[n] = WrapTo180(out[n]);
  return out;
}

Eigen::Vector3d QuaternionToEuler(RotationOrder order, const Eigen::Quaterniond& q,
                                  const Eigen::Vector3d& hint_deg) {
  const Decomposition d = Decompose(order, q.normalized().toRotationMatrix(), hint_deg[0] * kDegToRad);
  if (d.locked) {
    // Only first + sign * third is defined: split the change from the hint evenly between the two
    // so that neither channel jumps.
    const double sum = d.angles_deg[0] + d.lock_sign * d.angles_deg[2];
    const double hint_sum = hint_deg[0] + d.lock_sign * hint_deg[2];
    const double change = WrapTo180(sum - hint_sum);
    Eigen::Vector3d out(hint_deg[0] + 0.5 * change, WrapNear(d.angles_deg[1], hint_deg[1]),
                        hint_deg[2] + d.lock_sign * 0.5 * change);
    return out;
  }
  // Every rotation has two Euler solutions: (a, b, c) and (a + 180, 180 - b, c + 180). Take each
  // nearest the hint by whole turns and keep the closer one.
  const Eigen::Vector3d& p = d.angles_deg;
  Eigen::Vector3d first(WrapNear(p[0], hint_deg[0]), WrapNear(p[1], hint_deg[1]),
                        WrapNear(p[2], hint_deg[2]));
  Eigen::Vector3d second(WrapNear(p[0] + 180.0, hint_deg[0]), WrapNear(180.0 - p[1], hint_deg[1]),
                         WrapNear(p[2] + 180.0, hint_deg[2]));
  return SquaredDistance(first, hint_deg) <= SquaredDistance(second, hint_deg) ? first : second;
}

}  // namespace walktune
