// Rotation arithmetic on a block of frames at once (structure of arrays, one array per component), so
// the joint pass runs in vector registers. Every function gives, lane by lane, the bits of the Eigen
// expression named in its comment: the same operations in the same order (lane_math_test checks it on
// random inputs), so the procedure's results do not depend on the block a frame went through or on the
// width of the kernel.
//
// No include guard and everything in an unnamed namespace on purpose (as the FK kernel's body): each
// per-width translation unit gets its own copy, compiled with its own instruction set, which the linker
// must not merge with another. Hence also no Eigen and no standard-library functions here.
#include "joint_pass_kernel.h"

namespace walktune::procedure_internal::lanes {
namespace {

constexpr int kLanes = kPassLanes;
using Quat = LaneQuat;
using Vec = LaneVec;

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
// r = a * b with b the same in every lane, stored x, y, z, w (as Eigen stores a quaternion).
inline void Mul(const Quat& a, const double* b_xyzw, Quat* r) {
  const double bx = b_xyzw[0], by = b_xyzw[1], bz = b_xyzw[2], bw = b_xyzw[3];
  Quat t;
  for (int l = 0; l < kLanes; ++l)
    MulLane(a.w[l], a.x[l], a.y[l], a.z[l], bw, bx, by, bz, &t.w[l], &t.x[l], &t.y[l], &t.z[l]);
  *r = t;
}
// r = a * b.conjugate(), b the same in every lane.
inline void MulConjugate(const Quat& a, const double* b_xyzw, Quat* r) {
  const double bx = -b_xyzw[0], by = -b_xyzw[1], bz = -b_xyzw[2], bw = b_xyzw[3];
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
  Vec t;
  for (int l = 0; l < kLanes; ++l)
    RotateLane(q.w[l], q.x[l], q.y[l], q.z[l], v.x[l], v.y[l], v.z[l], &t.x[l], &t.y[l], &t.z[l]);
  *r = t;
}
// q * v with v the same in every lane.
inline void Rotate(const Quat& q, const double* v, Vec* r) {
  const double vx = v[0], vy = v[1], vz = v[2];
  for (int l = 0; l < kLanes; ++l)
    RotateLane(q.w[l], q.x[l], q.y[l], q.z[l], vx, vy, vz, &r->x[l], &r->y[l], &r->z[l]);
}
// q.conjugate() * v.
inline void ConjugateRotate(const Quat& q, const Vec& v, Vec* r) {
  Vec t;
  for (int l = 0; l < kLanes; ++l)
    RotateLane(q.w[l], -q.x[l], -q.y[l], -q.z[l], v.x[l], v.y[l], v.z[l], &t.x[l], &t.y[l], &t.z[l]);
  *r = t;
}

inline void Fill(Quat* q, double w, double x, double y, double z) {
  for (int l = 0; l < kLanes; ++l) q->w[l] = w, q->x[l] = x, q->y[l] = y, q->z[l] = z;
}
inline void Fill(Vec* v, const double* xyz) {
  for (int l = 0; l < kLanes; ++l) v->x[l] = xyz[0], v->y[l] = xyz[1], v->z[l] = xyz[2];
}

// Eigen's squaredNorm / dot of 3-vectors: left to right.
inline double Dot(double ax, double ay, double az, double bx, double by, double bz) {
  return (ax * bx + ay * by) + az * bz;
}

// Quaterniond::FromTwoVectors(from, to) * base where `to` is not tiny, else base (the aim of the pose
// job). Every value is computed in every lane and then selected, so the loop has no branches; kept out
// of line, where the compiler vectorises it. The square root is the builtin (correctly rounded, as the
// packed instructions are), not std::sqrt, which is an inline function shared with other translation
// units.
__attribute__((noinline)) void AimLanes(const Quat& base, const Vec& from, const Vec& to, Quat* r) {
  alignas(64) double c_of[kLanes];
  Quat t;
  for (int l = 0; l < kLanes; ++l) {
    const double fz2 = Dot(from.x[l], from.y[l], from.z[l], from.x[l], from.y[l], from.z[l]);
    const double tz2 = Dot(to.x[l], to.y[l], to.z[l], to.x[l], to.y[l], to.z[l]);
    // normalized(): divided by the norm, left as is when zero.
    const double fs = __builtin_sqrt(fz2), ts = __builtin_sqrt(tz2);
    const double fn = fz2 > 0.0 ? fs : 1.0, tn = tz2 > 0.0 ? ts : 1.0;
    const double v0x = from.x[l] / fn, v0y = from.y[l] / fn, v0z = from.z[l] / fn;
    const double v1x = to.x[l] / tn, v1y = to.y[l] / tn, v1z = to.z[l] / tn;
    const double c = Dot(v1x, v1y, v1z, v0x, v0y, v0z);
    c_of[l] = c;
    const double ax = v0y * v1z - v0z * v1y, ay = v0z * v1x - v0x * v1z, az = v0x * v1y - v0y * v1x;
    const double s = __builtin_sqrt((1.0 + c) * 2.0);
    const double invs = 1.0 / s;
    const double qw = s * 0.5, qx = ax * invs, qy = ay * invs, qz = az * invs;
    const double bw = base.w[l], bx = base.x[l], by = base.y[l], bz = base.z[l];
    double rw, rx, ry, rz;
    MulLane(qw, qx, qy, qz, bw, bx, by, bz, &rw, &rx, &ry, &rz);
    const bool tiny = tz2 < 1e-24;
    t.w[l] = tiny ? bw : rw;
    t.x[l] = tiny ? bx : rx;
    t.y[l] = tiny ? by : ry;
    t.z[l] = tiny ? bz : rz;
  }
  *r = t;
  // Eigen's dummy_precision for double.
  bool opposite = false;
  for (int l = 0; l < kLanes; ++l) opposite |= c_of[l] < -1.0 + 1e-12;
  if (opposite) AimOpposite(base, from, to, c_of, r);
}

}  // namespace
}  // namespace walktune::procedure_internal::lanes
