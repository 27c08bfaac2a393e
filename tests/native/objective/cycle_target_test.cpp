#include "walktune/objective/cycle_target.h"

#include <gtest/gtest.h>

#include <cmath>

#include "objective_fixture.h"
#include "walktune/error.h"

namespace walktune {
namespace {

using testing::MiddleCycle;
using testing::SharedClipFit;

CycleTarget Target(const ClipFit& fit, int cycle, int frames = 60) {
  CycleTargetOptions o;
  o.frames_per_cycle = frames;
  return PrepareCycleTarget(fit.skeleton, fit.roles, fit.world_positions, fit.frame_count, fit.fps, fit.gait, cycle, o);
}

TEST(CycleTarget, IsExpressedInTheWalkingFrame) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const ClipFit& fit = SharedClipFit();
  for (int c = 1; c < int(fit.gait.cycles.size()); ++c) {
    const CycleTarget t = Target(fit, c);
    const int J = t.joint_count, K = t.frames_per_cycle;
    ASSERT_EQ(t.positions.size(), size_t(K) * J);
    const int ankle = fit.roles.limb(t.foot).ankle;
    const int other = fit.roles.limb(t.foot == Side::kLeft ? Side::kRight : Side::kLeft).ankle;
    // The heel strike that starts the cycle falls on target frame K * phase_offset, on the origin.
    const int k0 = int(std::lround(t.phase_offset * K));
    const Eigen::Vector3d a = t.positions[size_t(k0) * J + ankle];
    EXPECT_LT(std::abs(a.y()), 0.1) << "cycle " << c;
    EXPECT_LT(a.z(), 0.2) << "cycle " << c;
    // Left is -X: the left ankle is on the -X side of the right one, on average over the cycle.
    double lateral = 0.0;
    for (int k = 0; k < K; ++k) lateral += t.positions[size_t(k) * J + ankle].x() - t.positions[size_t(k) * J + other].x();
    EXPECT_LT(t.foot == Side::kLeft ? lateral : -lateral, 0.0) << "cycle " << c;
    // With progression removed the pelvis stays near its mean: no drift of a whole stride.
    const int pelvis = fit.roles.pelvis;
    const double y_first = t.positions[size_t(k0) * J + pelvis].y();
    const double y_last = t.positions[size_t((k0 + K - 1) % K) * J + pelvis].y();
    EXPECT_LT(std::abs(y_last - y_first), 0.25 * t.stride_m) << "cycle " << c;
    EXPECT_GT(t.stride_m, 0.5);
    EXPECT_GT(t.duration_s, 0.5);
    EXPECT_DOUBLE_EQ(t.phase_offset, t.foot == Side::kLeft ? 0.0 : 0.5);
  }
}

TEST(CycleTarget, RejectsBadCyclesAndFrameCounts) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const ClipFit& fit = SharedClipFit();
  try {
    Target(fit, 99);
    FAIL() << "expected walktune::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cycle 99"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Target(fit, -1), Error);
  EXPECT_THROW(Target(fit, MiddleCycle(fit), 7), Error);
  EXPECT_THROW(Target(fit, MiddleCycle(fit), 61), Error);
  std::vector<Eigen::Vector3d> short_positions(10);
  EXPECT_THROW(PrepareCycleTarget(fit.skeleton, fit.roles, short_positions, fit.frame_count, fit.fps, fit.gait, 0),
               Error);
  GaitAnalysis empty;
  EXPECT_THROW(PrepareCycleTarget(fit.skeleton, fit.roles, fit.world_positions, fit.frame_count, fit.fps, empty, 0),
               Error);
}

TEST(CycleTarget, ResamplesToAnyEvenFrameCount) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const ClipFit& fit = SharedClipFit();
  const CycleTarget a = Target(fit, MiddleCycle(fit), 60);
  const CycleTarget b = Target(fit, MiddleCycle(fit), 120);
  const int J = a.joint_count;
  // Frame k of 60 and frame 2k of 120 sample the same instant.
  for (int k = 0; k < 60; k += 7)
    for (int j = 0; j < J; j += 5)
      EXPECT_LT((a.positions[size_t(k) * J + j] - b.positions[size_t(2 * k) * J + j]).norm(), 1e-9);
}

}  // namespace
}  // namespace walktune
