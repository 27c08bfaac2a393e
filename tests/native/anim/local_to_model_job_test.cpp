#include "walktune/anim/local_to_model_job.h"

#include <gtest/gtest.h>

#include <cmath>

#include "walktune/error.h"

namespace walktune {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Root at the origin, a chain of two 1 m bones along +X, and a side branch off the root.
Skeleton ThreeBoneSkeleton() {
  Skeleton s;
  s.names = {"root", "upper", "lower", "side"};
  s.parents = {-1, 0, 1, 0};
  s.rest_translations = {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 0, 0),
                         Eigen::Vector3d(0, 0.5, 0)};
  s.rest_rotations.assign(4, Eigen::Quaterniond::Identity());
  s.rotation_orders.assign(4, RotationOrder::kZYX);
  s.has_end_site = {false, false, true, false};
  s.end_sites = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d(0.25, 0, 0),
                 Eigen::Vector3d::Zero()};
  return s;
}

Eigen::Quaterniond AboutZ(double degrees) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * kPi / 180.0, Eigen::Vector3d::UnitZ()));
}

TEST(LocalToModelJobTest, ChainsTranslationsAndRotations) {
  const Skeleton s = ThreeBoneSkeleton();
  std::vector<Eigen::Quaterniond> rotations = {AboutZ(90), AboutZ(90), AboutZ(0), AboutZ(0)};
  std::vector<Eigen::Vector3d> positions(4), end(4);
  std::vector<Eigen::Quaterniond> world(4);
  LocalToModelJob job;
  job.skeleton = &s;
  job.translations = s.rest_translations.data();
  job.rotations = rotations.data();
  job.out_positions = positions.data();
  job.out_rotations = world.data();
  ASSERT_TRUE(job.Validate());
  ASSERT_TRUE(job.Run());
  // Root turned 90 about Z: "upper" (+X) lands on +Y; upper turned a further 90, so "lower" goes -X.
  EXPECT_LT((positions[0] - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  EXPECT_LT((positions[1] - Eigen::Vector3d(0, 1, 1)).norm(), 1e-12);
  EXPECT_LT((positions[2] - Eigen::Vector3d(-1, 1, 1)).norm(), 1e-12);
  EXPECT_LT((positions[3] - Eigen::Vector3d(-0.5, 0, 1)).norm(), 1e-12);
  EXPECT_TRUE(world[2].isApprox(AboutZ(180)) || world[2].coeffs().isApprox(-AboutZ(180).coeffs()));
  // The end site hangs off "lower" in its frame: 0.25 m further along -X.
  EXPECT_LT((EndSitePosition(s, 2, positions[2], world[2]) - Eigen::Vector3d(-1.25, 1, 1)).norm(), 1e-12);
  // A joint without an end site ends where it is.
  EXPECT_EQ(EndSitePosition(s, 1, positions[1], world[1]), positions[1]);

  // Without the optional rotation output the positions are the same.
  std::vector<Eigen::Vector3d> again(4);
  job.out_positions = again.data();
  job.out_rotations = nullptr;
  ASSERT_TRUE(job.Run());
  for (int j = 0; j < 4; ++j) EXPECT_EQ(again[j], positions[j]);
}

TEST(LocalToModelJobTest, RestRotationsComposeBeforePoseRotations) {
  Skeleton s = ThreeBoneSkeleton();
  s.rest_rotations[0] = AboutZ(90);
  std::vector<Eigen::Quaterniond> rotations(4, Eigen::Quaterniond::Identity());
  rotations[0] = Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()));
  std::vector<Eigen::Vector3d> positions(4);
  LocalToModelJob job;
  job.skeleton = &s;
  job.translations = s.rest_translations.data();
  job.rotations = rotations.data();
  job.out_positions = positions.data();
  ASSERT_TRUE(job.Run());
  // R = Rest * Pose = Rz(90) Rx(90): +X stays +X under Rx, then goes to +Y.
  EXPECT_LT((positions[1] - Eigen::Vector3d(0, 1, 1)).norm(), 1e-12);
}

TEST(LocalToModelJobTest, InvalidInputIsRejectedAndNothingIsWritten) {
  const Skeleton good = ThreeBoneSkeleton();
  std::vector<Eigen::Quaterniond> rotations(4, Eigen::Quaterniond::Identity());
  const Eigen::Vector3d sentinel(7, 7, 7);
  std::vector<Eigen::Vector3d> positions(4, sentinel);
  LocalToModelJob base;
  base.skeleton = &good;
  base.translations = good.rest_translations.data();
  base.rotations = rotations.data();
  base.out_positions = positions.data();
  ASSERT_TRUE(base.Validate());

  LocalToModelJob job = base;
  job.skeleton = nullptr;
  EXPECT_FALSE(job.Validate());
  EXPECT_FALSE(job.Run());
  job = base;
  job.translations = nullptr;
  EXPECT_FALSE(job.Run());
  job = base;
  job.rotations = nullptr;
  EXPECT_FALSE(job.Run());
  job = base;
  job.out_positions = nullptr;
  EXPECT_FALSE(job.Run());

  Skeleton bad_order = good;
  bad_order.parents = {-1, 2, 0, 0};  // "upper" after its child.
  job = base;
  job.skeleton = &bad_order;
  EXPECT_FALSE(job.Validate());
  EXPECT_FALSE(job.Run());
  Skeleton self_parent = good;
  self_parent.parents[2] = 2;
  job.skeleton = &self_parent;
  EXPECT_FALSE(job.Run());
  Skeleton short_arrays = good;
  short_arrays.rest_rotations.pop_back();
  job.skeleton = &short_arrays;
  EXPECT_FALSE(job.Run());
  Skeleton below_root = good;
  below_root.parents[3] = -2;
  job.skeleton = &below_root;
  EXPECT_FALSE(job.Run());
  for (const Eigen::Vector3d& p : positions) EXPECT_EQ(p, sentinel);
}

Motion TwoFrameMotion(const Skeleton& s) {
  Motion m;
  m.frame_count = 2;
  m.joint_count = s.joint_count();
  m.fps = 30;
  for (int f = 0; f < 2; ++f)
    for (int j = 0; j < m.joint_count; ++j) {
      m.translations.push_back(s.rest_translations[j] + Eigen::Vector3d(f, 0, 0) * (j == 0));
      m.rotations.push_back(AboutZ(f * 90.0 * (j == 1)));
    }
  return m;
}

TEST(ComputeModelPositionsTest, AllFramesAndRanges) {
  const Skeleton s = ThreeBoneSkeleton();
  const Motion m = TwoFrameMotion(s);
  const std::vector<Eigen::Vector3d> p = ComputeModelPositions(s, m);
  ASSERT_EQ(p.size(), 8u);
  EXPECT_LT((p[2] - Eigen::Vector3d(2, 0, 1)).norm(), 1e-12);      // Frame 0, "lower".
  EXPECT_LT((p[4 + 2] - Eigen::Vector3d(2, 1, 1)).norm(), 1e-12);  // Frame 1: root moved +1 X, upper bent.
  std::vector<Eigen::Vector3d> range(4);
  ComputeModelPositions(s, m, 1, 1, range.data());
  for (int j = 0; j < 4; ++j) EXPECT_EQ(range[j], p[4 + j]);
}

TEST(ComputeModelPositionsTest, InvalidInputThrows) {
  const Skeleton s = ThreeBoneSkeleton();
  const Motion m = TwoFrameMotion(s);
  std::vector<Eigen::Vector3d> out(8);
  Motion wrong_joints = m;
  wrong_joints.joint_count = 3;
  EXPECT_THROW(ComputeModelPositions(s, wrong_joints), Error);
  Motion short_motion = m;
  short_motion.rotations.pop_back();
  EXPECT_THROW(ComputeModelPositions(s, short_motion), Error);
  Skeleton bad = s;
  bad.parents[1] = 3;
  EXPECT_THROW(ComputeModelPositions(bad, m), Error);
  EXPECT_THROW(ComputeModelPositions(s, m, 1, 2, out.data()), Error);
  EXPECT_THROW(ComputeModelPositions(s, m, -1, 1, out.data()), Error);
  EXPECT_THROW(ComputeModelPositions(s, m, 0, 1, nullptr), Error);
  EXPECT_NO_THROW(ComputeModelPositions(s, m, 2, 0, nullptr));
}

TEST(EndSitePositionTest, InvalidJointThrows) {
  const Skeleton s = ThreeBoneSkeleton();
  EXPECT_THROW(EndSitePosition(s, 4, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()), Error);
  EXPECT_THROW(EndSitePosition(s, -1, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()), Error);
  Skeleton no_sites = s;
  no_sites.end_sites.clear();
  EXPECT_THROW(EndSitePosition(no_sites, 2, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()), Error);
}

}  // namespace
}  // namespace walktune
