// The joint pass runs blocks of frames through lanes::, which must give the bits of the Eigen
// expressions it replaces: otherwise a tuned result would depend on how frames fall into blocks, and
// on the version of the code that tuned it.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include <Eigen/Geometry>

#include "procedure/lane_math.h"

namespace walktune::procedure_internal::lanes {
namespace {

void Set(Quat* q, int l, const Eigen::Quaterniond& v) { q->w[l] = v.w(), q->x[l] = v.x(), q->y[l] = v.y(), q->z[l] = v.z(); }
void Set(Vec* q, int l, const Eigen::Vector3d& v) { q->x[l] = v.x(), q->y[l] = v.y(), q->z[l] = v.z(); }
Eigen::Quaterniond Get(const Quat& q, int l) { return Eigen::Quaterniond(q.w[l], q.x[l], q.y[l], q.z[l]); }
Eigen::Vector3d Get(const Vec& v, int l) { return Eigen::Vector3d(v.x[l], v.y[l], v.z[l]); }

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSame(const Eigen::Quaterniond& want, const Quat& got, int l, const char* what) {
  EXPECT_TRUE(SameBits(want.w(), got.w[l]) && SameBits(want.x(), got.x[l]) && SameBits(want.y(), got.y[l]) &&
              SameBits(want.z(), got.z[l]))
      << what << " lane " << l << ": Eigen " << want.coeffs().transpose() << ", lanes " << Get(got, l).coeffs().transpose();
}

void ExpectSame(const Eigen::Vector3d& want, const Vec& got, int l, const char* what) {
  EXPECT_TRUE(SameBits(want.x(), got.x[l]) && SameBits(want.y(), got.y[l]) && SameBits(want.z(), got.z[l]))
      << what << " lane " << l << ": Eigen " << want.transpose() << ", lanes " << Get(got, l).transpose();
}

struct Random {
  std::mt19937_64 rng{31};
  std::normal_distribution<double> n{0.0, 1.0};
  Eigen::Quaterniond Rotation() { return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized(); }
  Eigen::Vector3d Vector() { return Eigen::Vector3d(n(rng), n(rng), n(rng)); }
};

TEST(LaneMath, ProductsAndRotationsGiveEigensBits) {
  Random r;
  for (int block = 0; block < 2000; ++block) {
    Quat a, b, p, cp, pc;
    Vec v, rv, crv, rc;
    const Eigen::Quaterniond constant = r.Rotation();
    const Eigen::Vector3d constant_v = r.Vector();
    Quat pcc;
    for (int l = 0; l < kLanes; ++l) Set(&a, l, r.Rotation()), Set(&b, l, r.Rotation()), Set(&v, l, r.Vector());
    Mul(a, b, &p);
    ConjugateMul(a, b, &cp);
    Mul(a, constant.coeffs().data(), &pc);
    MulConjugate(a, constant.coeffs().data(), &pcc);
    Rotate(a, v, &rv);
    ConjugateRotate(a, v, &crv);
    Rotate(a, constant_v.data(), &rc);
    for (int l = 0; l < kLanes; ++l) {
      ExpectSame(Get(a, l) * Get(b, l), p, l, "a * b");
      ExpectSame(Get(a, l).conjugate() * Get(b, l), cp, l, "a.conjugate() * b");
      ExpectSame(Get(a, l) * constant, pc, l, "a * constant");
      ExpectSame(Get(a, l) * constant.conjugate(), pcc, l, "a * constant.conjugate()");
      ExpectSame(Get(a, l) * Get(v, l), rv, l, "a * v");
      ExpectSame(Get(a, l).conjugate() * Get(v, l), crv, l, "a.conjugate() * v");
      ExpectSame(Get(a, l) * constant_v, rc, l, "a * constant v");
    }
    // In place, as the spine's repeated shares use it.
    Mul(a, b, &a);
    for (int l = 0; l < kLanes; ++l) ExpectSame(Get(p, l), a, l, "a *= b");
    if (HasFailure()) return;
  }
}

TEST(LaneMath, DotIsEigensSquaredNormAndDot) {
  Random r;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d a = r.Vector(), b = r.Vector();
    ASSERT_TRUE(SameBits(a.squaredNorm(), Dot(a.x(), a.y(), a.z(), a.x(), a.y(), a.z())));
    ASSERT_TRUE(SameBits(a.dot(b), Dot(a.x(), a.y(), a.z(), b.x(), b.y(), b.z())));
  }
}

// Aims in general position, at right angles, nearly and exactly opposite (Eigen's SVD branch), along
// the same direction, and at a target too short to aim at (the base is kept).
TEST(LaneMath, AimIsFromTwoVectorsTimesBaseInEveryCase) {
  Random r;
  for (int block = 0; block < 2000; ++block) {
    Quat base, got;
    Vec from, to;
    for (int l = 0; l < kLanes; ++l) {
      const Eigen::Vector3d f = r.Vector();
      Eigen::Vector3d t = r.Vector();
      switch ((block + l) % 7) {
        case 0: t = -f * 0.7; break;
        case 1: t = -f + Eigen::Vector3d(1e-9, -2e-9, 0.0); break;
        case 2: t = f * 3.0; break;
        case 3: t = f.cross(t); break;
        case 4: t *= 1e-13; break;
        default: break;
      }
      Set(&base, l, r.Rotation());
      Set(&from, l, f);
      Set(&to, l, t);
    }
    AimLanes(base, from, to, &got);
    for (int l = 0; l < kLanes; ++l) {
      const Eigen::Vector3d f = Get(from, l), t = Get(to, l);
      const Eigen::Quaterniond want =
          t.squaredNorm() < 1e-24 ? Get(base, l) : Eigen::Quaterniond::FromTwoVectors(f, t) * Get(base, l);
      ExpectSame(want, got, l, "aim");
    }
    if (HasFailure()) return;
  }
}

}  // namespace
}  // namespace walktune::procedure_internal::lanes
