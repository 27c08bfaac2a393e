#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "procedure_fixtures.h"
#include "walktune/procedure/walk_procedure.h"

// The pelvis lead and the head that keeps facing the walking direction.
namespace walktune {
namespace {

using testing::FixtureSkeleton;
using testing::LoadBvhSkeleton;
using testing::WorldPositions;

TEST(PelvisLead, MovesThePelvisForwardByItsValueAndLeavesThePlantedFeet) {
  const auto s = LoadBvhSkeleton(FixtureSkeleton("cmu_like.bvh"));
  const WalkRig rig = BuildWalkRig(s.clip.skeleton, s.roles);
  std::vector<double> p = DefaultParams();
  p[kPelvisLead] = 0.0;
  std::vector<double> q = p;
  q[kPelvisLead] = 0.08;
  const int K = 48;
  const auto a = WorldPositions(s.clip.skeleton, SynthesizeWalk(rig, p, 1, K, 40.0));
  const auto b = WorldPositions(s.clip.skeleton, SynthesizeWalk(rig, q, 1, K, 40.0));
  const int n = rig.joint_count, pelvis = rig.roles.pelvis;
  for (int f = 0; f < K; ++f) {
    const Eigen::Vector3d d = b[size_t(f) * n + pelvis] - a[size_t(f) * n + pelvis];
    EXPECT_NEAR(d.y(), 0.08 * rig.leg_length_m, 1e-12) << "frame " << f;
    EXPECT_NEAR(d.x(), 0.0, 1e-12) << "frame " << f;
  }
  // Mid-stance of the left foot (key K1, foot flat): the pelvis is the lead ahead of the ankle.
  const int ankle = rig.roles.side[0].ankle;
  EXPECT_NEAR(b[size_t(K / 4) * n + ankle].y(), a[size_t(K / 4) * n + ankle].y(), 1e-12);
  EXPECT_NEAR(b[size_t(K / 4) * n + pelvis].y() - b[size_t(K / 4) * n + ankle].y(),
              (0.08 - p[kPelvisSurge]) * rig.leg_length_m, 1e-9);
}

// Yaw of a world delta rotation: where it turns the walking direction +Y.
double Yaw(const Eigen::Quaterniond& delta) {
  const Eigen::Vector3d y = delta * Eigen::Vector3d::UnitY();
  return std::atan2(-y.x(), y.y());
}

TEST(HeadYaw, TheHeadKeepsFacingTheWalkingDirectionWhileTheChestTurns) {
  const auto s = LoadBvhSkeleton(FixtureSkeleton("cmu_like.bvh"));
  const Skeleton& sk = s.clip.skeleton;
  const WalkRig rig = BuildWalkRig(sk, s.roles);
  // Pure yaw: without rolls and pitches the rotations share one axis and the head's yaw is exactly
  // the sum of the pelvis yaw, the spine twist and the head yaw channels.
  std::vector<double> p = DefaultParams();
  for (int k : {kPelvisRoll, kPelvisTilt, kSpineLean, kSpineSideBend, kHeadPitch}) p[size_t(k)] = 0.0;
  p[kPelvisYaw] = 6.0;
  p[kSpineTwist] = 15.0;
  const int K = 48;
  const Motion m = SynthesizeWalk(rig, p, 1, K, 40.0);
  std::vector<Eigen::Quaterniond> W;
  WorldPositions(sk, m, &W);
  const int n = rig.joint_count, head = rig.roles.head, chest = rig.roles.spine.back();
  const Eigen::Quaterniond head_rest = rig.faced_rest_rotations[size_t(head)];
  const Eigen::Quaterniond chest_rest = rig.faced_rest_rotations[size_t(chest)];
  double chest_yaw = 0.0;
  for (int f = 0; f < K; ++f) {
    EXPECT_NEAR(Yaw(W[size_t(f) * n + head] * head_rest.conjugate()), 0.0, 1e-9) << "frame " << f;
    chest_yaw = std::max(chest_yaw, std::abs(Yaw(W[size_t(f) * n + chest] * chest_rest.conjugate())));
  }
  // The chest turns by the twist against the pelvis yaw at contact: 15 - 6 = 9 degrees.
  EXPECT_NEAR(chest_yaw * 180.0 / M_PI, 9.0, 0.05);
}

}  // namespace
}  // namespace walktune
