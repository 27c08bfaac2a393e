#include "walktune/math/euler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace walktune {
namespace {

constexpr RotationOrder kAllOrders[] = {RotationOrder::kXYZ, RotationOrder::kXZY, RotationOrder::kYXZ,
                                        RotationOrder::kYZX, RotationOrder::kZXY, RotationOrder::kZYX};
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Quaternions q and -q are the same rotation; compare rotations, not coefficients.
double RotationDistance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return std::min((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
}

// An independent composition with matrices, in channel order, for known-case checks.
Eigen::Matrix3d ComposeMatrices(RotationOrder order, const Eigen::Vector3d& deg) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i) {
    const int axis = RotationOrderAxis(order, i);
    const double c = std::cos(deg[i] * kDeg), s = std::sin(deg[i] * kDeg);
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    r(a1, a1) = c;
    r(a1, a2) = -s;
    r(a2, a1) = s;
    r(a2, a2) = c;
    m = m * r;
  }
  return m;
}

TEST(EulerTest, OrderAxesFollowTheName) {
  EXPECT_EQ(RotationOrderAxis(RotationOrder::kZYX, 0), 2);
  EXPECT_EQ(RotationOrderAxis(RotationOrder::kZYX, 1), 1);
  EXPECT_EQ(RotationOrderAxis(RotationOrder::kZYX, 2), 0);
  EXPECT_EQ(RotationOrderAxis(RotationOrder::kXZY, 1), 2);
  EXPECT_EQ(RotationOrderAxis(RotationOrder::kYXZ, 0), 1);
}

TEST(EulerTest, SingleAxisRotations) {
  // Zrotation 90 alone turns +X into +Y in every order that has Z.
  for (RotationOrder order : kAllOrders) {
    Eigen::Vector3d angles = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i)
      if (RotationOrderAxis(order, i) == 2) angles[i] = 90.0;
    const Eigen::Vector3d v = EulerToQuaternion(order, angles) * Eigen::Vector3d::UnitX();
    EXPECT_NEAR(v.x(), 0.0, 1e-12);
    EXPECT_NEAR(v.y(), 1.0, 1e-12);
    EXPECT_NEAR(v.z(), 0.0, 1e-12);
  }
}

TEST(EulerTest, FirstChannelIsOutermost) {
  // BVH "Zrotation Yrotation Xrotation" with Z=90, X=90: R = Rz(90) Rx(90). Rx(90) maps +Y to +Z,
  // and Rz(90) leaves +Z alone, so +Y ends on +Z; the other composition would give -X.
  const Eigen::Vector3d v =
      EulerToQuaternion(RotationOrder::kZYX, Eigen::Vector3d(90, 0, 90)) * Eigen::Vector3d::UnitY();
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), 0.0, 1e-12);
  EXPECT_NEAR(v.z(), 1.0, 1e-12);
}

TEST(EulerTest, MatchesMatrixCompositionForAllOrders) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-180.0, 180.0);
  for (RotationOrder order : kAllOrders) {
    for (int n = 0; n < 100; ++n) {
      const Eigen::Vector3d deg(angle(rng), angle(rng), angle(rng));
      const Eigen::Matrix3d expected = ComposeMatrices(order, deg);
      const Eigen::Matrix3d got = EulerToQuaternion(order, deg).toRotationMatrix();
      EXPECT_LT((expected - got).norm(), 1e-12);
    }
  }
}

TEST(EulerTest, RoundTripOnRandomRotationsAllOrders) {
  std::mt19937 rng(42);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (RotationOrder order : kAllOrders) {
    for (int n = 0; n < 2000; ++n) {
      const Eigen::Quaterniond q =
          Eigen::Quaterniond(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized();
      const Eigen::Vector3d deg = QuaternionToEuler(order, q);
      EXPECT_LE(std::abs(deg[1]), 90.0 + 1e-9);
      for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(deg[i]), 180.0 + 1e-9);
      EXPECT_LT(RotationDistance(EulerToQuaternion(order, deg), q), 1e-9)
          << "order " << int(order) << " angles " << deg.transpose();
    }
  }
}

TEST(EulerTest, RecoversAnglesInThePrincipalRange) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> outer(-179.0, 179.0), middle(-89.0, 89.0);
  for (RotationOrder order : kAllOrders) {
    for (int n = 0; n < 200; ++n) {
      const Eigen::Vector3d deg(outer(rng), middle(rng), outer(rng));
      const Eigen::Vector3d back = QuaternionToEuler(order, EulerToQuaternion(order, deg));
      EXPECT_LT((back - deg).norm(), 1e-7) << deg.transpose() << " -> " << back.transpose();
    }
  }
}

TEST(EulerTest, GimbalLockRoundTrips) {
  for (RotationOrder order : kAllOrders) {
    for (double b : {90.0, -90.0}) {
      const Eigen::Quaterniond q = EulerToQuaternion(order, Eigen::Vector3d(30, b, 40));
      const Eigen::Vector3d deg = QuaternionToEuler(order, q);
      EXPECT_LT(RotationDistance(EulerToQuaternion(order, deg), q), 1e-9);
      const Eigen::Vector3d hinted = QuaternionToEuler(order, q, Eigen::Vector3d(31, b, 39));
      EXPECT_LT(RotationDistance(EulerToQuaternion(order, hinted), q), 1e-9);
      // Locked: only the sum or difference of the outer angles is defined, so the hint decides the
      // split, and the answer is at least as close to the hint as the angles the rotation came from.
      const Eigen::Vector3d hint(31, b, 39);
      EXPECT_LE((hinted - hint).norm(), (Eigen::Vector3d(30, b, 40) - hint).norm() + 1e-9);
      EXPECT_NEAR(hinted[1], b, 1e-6);
    }
  }
}

TEST(EulerTest, HintUnwrapsWholeTurns) {
  const RotationOrder order = RotationOrder::kZYX;
  const Eigen::Quaterniond q = EulerToQuaternion(order, Eigen::Vector3d(190, 10, -200));
  const Eigen::Vector3d plain = QuaternionToEuler(order, q);
  EXPECT_NEAR(plain[0], -170.0, 1e-9);
  const Eigen::Vector3d hinted = QuaternionToEuler(order, q, Eigen::Vector3d(185, 12, -195));
  EXPECT_NEAR(hinted[0], 190.0, 1e-9);
  EXPECT_NEAR(hinted[1], 10.0, 1e-9);
  EXPECT_NEAR(hinted[2], -200.0, 1e-9);
  // Several turns away still lands next to the hint.
  const Eigen::Vector3d far = QuaternionToEuler(order, q, Eigen::Vector3d(190 + 720, 10, -200 - 360));
  EXPECT_NEAR(far[0], 190.0 + 720.0, 1e-9);
  EXPECT_NEAR(far[2], -560.0, 1e-9);
}

TEST(EulerTest, HintPicksTheAlternateSolution) {
  // (a, b, c) and (a + 180, 180 - b, c + 180) are the same rotation; a hint near the second must
  // get the second.
  for (RotationOrder order : kAllOrders) {
    const Eigen::Vector3d alternate(20.0 + 180.0, 180.0 - 70.0, -30.0 + 180.0);
    const Eigen::Quaterniond q = EulerToQuaternion(order, alternate);
    const Eigen::Vector3d got = QuaternionToEuler(order, q, alternate + Eigen::Vector3d(1, -1, 1));
    EXPECT_LT((got - alternate).norm(), 1e-7) << got.transpose();
  }
}

TEST(EulerTest, HintedCurvesAreContinuousThroughWrapsAndNearGimbalLock) {
  for (RotationOrder order : kAllOrders) {
    // A path whose first angle runs past 180, and whose middle angle passes 90 degrees (where the
    // principal solution flips to the alternate one).
    Eigen::Vector3d previous = Eigen::Vector3d::Zero();
    for (int f = 0; f <= 400; ++f) {
      const double t = f / 400.0;
      const Eigen::Vector3d truth(-170.0 + 400.0 * t, 60.0 + 60.0 * std::sin(t * 6.0), 30.0 - 250.0 * t);
      const Eigen::Quaterniond q = EulerToQuaternion(order, truth);
      const Eigen::Vector3d got = f == 0 ? QuaternionToEuler(order, q) : QuaternionToEuler(order, q, previous);
      EXPECT_LT(RotationDistance(EulerToQuaternion(order, got), q), 1e-9);
      if (f > 0) {
        // Truth moves at most ~2.5 degrees a step on each channel; the written curve must not jump.
        EXPECT_LT((got - previous).cwiseAbs().maxCoeff(), 12.0)
            << "order " << int(order) << " frame " << f << " " << previous.transpose() << " -> "
            << got.transpose();
      }
      previous = got;
    }
  }
}

}  // namespace
}  // namespace walktune
