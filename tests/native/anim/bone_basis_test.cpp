#include "walktune/anim/bone_basis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace walktune {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Quaterniond AxisAngle(double angle, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

std::vector<double> Wxyz(const std::vector<Eigen::Quaterniond>& qs) {
  std::vector<double> out;
  for (const auto& q : qs) out.insert(out.end(), {q.w(), q.x(), q.y(), q.z()});
  return out;
}

TEST(BoneBasisJob, RejectsMissingBuffers) {
  const std::vector<double> rotations = {1, 0, 0, 0};
  const Eigen::Matrix3d to_bone = Eigen::Matrix3d::Identity();
  const BasisMode mode = BasisMode::kXYZ;
  float out[4];
  BoneBasisJob job;
  job.frame_count = 1;
  job.joint_count = 1;
  EXPECT_FALSE(job.Validate());
  job.rotations_wxyz = rotations.data();
  job.to_bone = &to_bone;
  job.modes = &mode;
  EXPECT_FALSE(job.Run());  // No output buffer.
  job.out = out;
  EXPECT_TRUE(job.Run());
  job.frame_count = -1;
  EXPECT_FALSE(job.Run());
}

TEST(BoneBasisJob, EulerAnglesRebuildTheConjugatedRotation) {
  // Blender mode XYZ applies X first: R = Rz * Ry * Rx.
  const Eigen::Matrix3d to_bone = AxisAngle(0.7, {1, 2, 3}).toRotationMatrix();
  const std::vector<Eigen::Quaterniond> poses = {AxisAngle(0.4, {0.3, -1, 0.2}), AxisAngle(1.1, {1, 0.5, 0})};
  const std::vector<double> rotations = Wxyz(poses);
  const BasisMode mode = BasisMode::kXYZ;
  std::vector<float> out(8);
  BoneBasisJob job{rotations.data(), 2, 1, &to_bone, &mode, out.data()};
  ASSERT_TRUE(job.Run());
  for (int f = 0; f < 2; ++f) {
    const Eigen::Matrix3d expected = to_bone * poses[size_t(f)].toRotationMatrix() * to_bone.transpose();
    const float* e = out.data() + 4 * f;
    const Eigen::Matrix3d rebuilt = (Eigen::AngleAxisd(e[2], Eigen::Vector3d::UnitZ()) *
                                     Eigen::AngleAxisd(e[1], Eigen::Vector3d::UnitY()) *
                                     Eigen::AngleAxisd(e[0], Eigen::Vector3d::UnitX())).toRotationMatrix();
    EXPECT_LT((rebuilt - expected).norm(), 1e-6) << "frame " << f;
    EXPECT_EQ(e[3], 0.0f);
  }
}

TEST(BoneBasisJob, QuaternionsStayInOneHemisphereAndEulersDoNotJumpATurn) {
  // A steady spin about Z through +-180 degrees: the principal Euler angle wraps, the keys must not.
  std::vector<Eigen::Quaterniond> poses;
  for (int f = 0; f < 40; ++f) poses.push_back(AxisAngle(0.25 * f, {0, 0, 1}));
  const std::vector<double> rotations = Wxyz(poses);
  const Eigen::Matrix3d to_bone = Eigen::Matrix3d::Identity();
  for (BasisMode mode : {BasisMode::kQuaternion, BasisMode::kZYX}) {
    std::vector<float> out(poses.size() * 4);
    BoneBasisJob job{rotations.data(), int(poses.size()), 1, &to_bone, &mode, out.data()};
    ASSERT_TRUE(job.Run());
    for (size_t f = 1; f < poses.size(); ++f) {
      const float* a = out.data() + 4 * (f - 1);
      const float* b = out.data() + 4 * f;
      if (mode == BasisMode::kQuaternion) {
        EXPECT_GT(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3], 0.0f) << "frame " << f;
      } else {
        EXPECT_NEAR(b[2] - a[2], 0.25, 1e-5) << "frame " << f;  // Z angle grows steadily past pi.
      }
    }
  }
  // The unwrapped Z angle ends past pi: 39 * 0.25 = 9.75 rad.
  std::vector<float> out(poses.size() * 4);
  const BasisMode mode = BasisMode::kZYX;
  BoneBasisJob job{rotations.data(), int(poses.size()), 1, &to_bone, &mode, out.data()};
  ASSERT_TRUE(job.Run());
  EXPECT_NEAR(out[4 * 39 + 2], 9.75, 1e-4);
  EXPECT_GT(9.75, 3 * kPi);
}

}  // namespace
}  // namespace walktune
