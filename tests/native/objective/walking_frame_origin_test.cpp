#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "objective_fixture.h"
#include "walktune/objective/cycle_target.h"

namespace walktune {
namespace {

// A subject whose right steps are longer than its left ones (the right leg placed 4 cm further
// forward all the time): a cycle cut at the left foot's heel strikes and one cut at the right's see the
// body in the same place, because the walking frame's origin splits the difference between the feet.
TEST(WalkingFrameOrigin, LeftAndRightCyclesOfOneWalkAgree) {
  const int K = 120;
  const ClipFit fit = testing::GeneratedWalkFit(4, K, [](ClipFit& fit) {
    const int n = fit.skeleton.joint_count();
    for (int f = 0; f < fit.frame_count; ++f)
      for (int j = 0; j < n; ++j) {
        const std::string& name = fit.skeleton.names[size_t(j)];
        if (name.rfind("Right", 0) == 0 && name.find("Up") == std::string::npos &&
            (name.find("Leg") != std::string::npos || name.find("Foot") != std::string::npos ||
             name.find("Toe") != std::string::npos))
          fit.world_positions[size_t(f) * n + j].y() += 0.04;
      }
  });
  int left = -1, right = -1;
  for (int c = 0; c < int(fit.gait.cycles.size()); ++c) {
    const GaitCycle& g = fit.gait.cycles[size_t(c)];
    if (g.end_frame - g.start_frame != K) continue;  // Whole cycles only (the first may be short).
    if (g.foot == Side::kLeft && left < 0) left = c;
    if (g.foot == Side::kRight && right < 0 && left >= 0) right = c;
  }
  ASSERT_GE(left, 0);
  ASSERT_GE(right, 0);
  CycleTargetOptions options;
  options.frames_per_cycle = 60;
  const CycleTarget a = PrepareCycleTarget(fit.skeleton, fit.roles, fit.world_positions, fit.frame_count, fit.fps,
                                           fit.gait, left, options);
  const CycleTarget b = PrepareCycleTarget(fit.skeleton, fit.roles, fit.world_positions, fit.frame_count, fit.fps,
                                           fit.gait, right, options);
  double worst = 0.0;
  for (size_t i = 0; i < a.positions.size(); ++i) worst = std::max(worst, (a.positions[i] - b.positions[i]).norm());
  EXPECT_LT(worst, 1e-6);
  // The check has teeth: the steps really are unequal (right steps 4 cm longer, left ones 4 cm shorter),
  // which a frame anchored on the cycle foot alone would have handed to the other foot.
  double shortest = 1e9, longest = 0.0;
  for (const Step& s : fit.gait.steps) {
    shortest = std::min(shortest, s.step_length_m);
    longest = std::max(longest, s.step_length_m);
  }
  EXPECT_NEAR(longest - shortest, 0.08, 0.005);
}

}  // namespace
}  // namespace walktune
