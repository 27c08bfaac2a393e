#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

// Rotation arithmetic on a block of frames at once (structure of arrays, one array per component), so
// the pose job's joint pass runs in vector registers. Every function gives, lane by lane, the bits of
// the Eigen expression named in its comment: the same operations in the same order (tests check it on
// random inputs), so the procedure's results do not depend on whether a frame went through a block.
namespace walktune::procedure_internal::lanes {

constexpr int kLanes = 8;

struct Quat {
  alignas(64) double w[kLanes];
  alignas(64) double x[kLanes];
  alignas(64) double y[kLanes];
  alignas(64) double z[kLanes];

  void Set(int l, const Eigen::Quaterniond& q) { w[l] = q.w(), x[l] = q.x(), y[l] = q.y(), z[l] = q.z(); }
  Eigen::Quaterniond Get(int l) const { return Eigen::Quaterniond(w[l], x[l], y[l], z[l]); }
  void Fill(const Eigen::Quaterniond& q) {
    for (int l = 0; l < kLanes; ++l) Set(l, q);
  }
};

struct Vec {
  alignas(64) double x[kLanes];
  alignas(64) double y[kLanes];
  alignas(64) double z[kLanes];

  void Set(int l, const Eigen::Vector3d& v) { x[l] = v.x(), y[l] = v.y(), z[l] = v.z(); }
  Eigen::Vector3d Get(int l) const { return Eigen::Vector3d(x[l], y[l], z[l]); }
  void Fill(const Eigen::Vector3d& v) {
    for (int l = 0; l < kLanes; ++l) Set(l, v);
  }
};

// a * b, one lane. Eigen's product of double quaternions on x86-64 is its SSE2 kernel, which groups the
// sums differently from the textbook formula; these are its groupings.
inline void MulLane(double aw, double ax, double ay, double az, double bw, double bx, double by, double bz,
                    double* rw, double* rx, double* ry, double* rz) {
  *rx = (aw * bx + ay * bz) - (az * by - ax * bw);
  *ry = (aw * by + ay * bw) + (az * bx - ax * bz);
  *rz = (aw * bz - ay * bx) + (az * bw + ax * by);
  *rw = (aw * bw - ay * by) - (az * bz + ax * bx);
}

// r = a * b. The result goes to a local first: r may alias a or b, and a compiler that cannot rule
// that out does not vectorise the loop.
inline void Mul(const Quat& a, const Quat& b, Quat* r) {
  Quat t;
  for (int l = 0; l < kLanes; ++l)
    MulLane(a.w[l], a.x[l], a.y[l], a.z[l], b.w[l], b.x[l], b.y[l], b.z[l], &t.w[l], &t.x[l], &t.y[l], &t.z[l]);
  *r = t;
}
inline void Mul(const Quat& a, const Eigen::Quaterniond& b, Quat* r) {
  const double bw = b.w(), bx = b.x(), by = b.y(), bz = b.z();
  Quat t;
  for (int l = 0; l < kLanes; ++l)
    MulLane(a.w[l], a.x[l], a.y[l], a.z[l], bw, bx, by, bz, &t.w[l], &t.x[l], &t.y[l], &t.z[l]);
  *r = t;
}
// r = a.conjugate() * b.
inline void ConjugateMul(const Quat& a, const Quat& b, Quat* r) {
  Quat t;
  for (int l = 0; l < kLanes; ++l)
    MulLane(a.w[l], -a.x[l], -a.y[l], -a.z[l], b.w[l], b.x[l], b.y[l], b.z[l], &t.w[l], &t.x[l], &t.y[l], &t.z[l]);
  *r = t;
}

// q * v (Eigen's _transformVector: uv = 2 (q.vec x v), v + w uv + q.vec x uv).
inline void RotateLane(double w, double qx, double qy, double qz, double vx, double vy, double vz, double* rx,
                       double* ry, double* rz) {
  double ux = qy * vz - qz * vy, uy = qz * vx - qx * vz, uz = qx * vy - qy * vx;
  ux += ux, uy += uy, uz += uz;
  *rx = (vx + w * ux) + (qy * uz - qz * uy);
  *ry = (vy + w * uy) + (qz * ux - qx * uz);
  *rz = (vz + w * uz) + (qx * uy - qy * ux);
}
inline void Rotate(const Quat& q, const Vec& v, Vec* r) {
  for (int l = 0; l < kLanes; ++l)
    RotateLane(q.w[l], q.x[l], q.y[l], q.z[l], v.x[l], v.y[l], v.z[l], &r->x[l], &r->y[l], &r->z[l]);
}
inline void Rotate(const Quat& q, const Eigen::Vector3d& v, Vec* r) {
  const double vx = v.x(), vy = v.y(), vz = v.z();
  for (int l = 0; l < kLanes; ++l)
    RotateLane(q.w[l], q.x[l], q.y[l], q.z[l], vx, vy, vz, &r->x[l], &r->y[l], &r->z[l]);
}
// q.conjugate() * v.
inline void ConjugateRotate(const Quat& q, const Vec& v, Vec* r) {
  for (int l = 0; l < kLanes; ++l)
    RotateLane(q.w[l], -q.x[l], -q.y[l], -q.z[l], v.x[l], v.y[l], v.z[l], &r->x[l], &r->y[l], &r->z[l]);
}

// Eigen's squaredNorm / dot of 3-vectors: left to right.
inline double Dot(double ax, double ay, double az, double bx, double by, double bz) {
  return (ax * bx + ay * by) + az * bz;
}

// Quaterniond::FromTwoVectors(from, to) * base where `to` is not tiny, else base (the aim of the pose
// job), lane by lane.
void AimLanes(const Quat& base, const Vec& from, const Vec& to, Quat* r);

}  // namespace walktune::procedure_internal::lanes
