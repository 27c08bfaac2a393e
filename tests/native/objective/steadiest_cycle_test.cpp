#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "objective_fixture.h"
#include "walktune/objective/clip_fit.h"

namespace walktune {
namespace {

constexpr int kFramesPerCycle = 120;
constexpr int kCycles = 6;

// A generated walk whose hands drift up and back down between frames `from` and `to`: the cycles with
// an end inside that window do not repeat themselves.
ClipFit DriftingWalk(int from, int to) {
  return testing::GeneratedWalkFit(kCycles, kFramesPerCycle, [&](ClipFit& fit) {
    const int n = fit.skeleton.joint_count();
    for (int f = from; f < to; ++f) {
      const double tent = 1.0 - std::abs(2.0 * (f - from) / double(to - from) - 1.0);
      for (int j = 0; j < n; ++j)
        if (fit.skeleton.names[size_t(j)].find("Hand") != std::string::npos)
          fit.world_positions[size_t(f) * n + j].z() += 0.08 * tent;
    }
  });
}

TEST(SteadiestCycle, AvoidsTheCyclesThatDoNotRepeatThemselves) {
  const int from = 2 * kFramesPerCycle, to = 4 * kFramesPerCycle;
  const ClipFit fit = DriftingWalk(from, to);
  ASSERT_GE(fit.gait.cycles.size(), 6u);
  auto disturbed = [&](int c) {
    const GaitCycle& g = fit.gait.cycles[size_t(c)];
    return (g.start_frame > from && g.start_frame < to) || (g.end_frame > from && g.end_frame < to);
  };
  // The check has teeth: the middle cycle, the old default, is a disturbed one.
  ASSERT_TRUE(disturbed(testing::MiddleCycle(fit)));
  const int c = SteadiestCycle(fit);
  ASSERT_GE(c, 0);
  EXPECT_FALSE(disturbed(c)) << "cycle " << c << " frames " << fit.gait.cycles[size_t(c)].start_frame << ".."
                             << fit.gait.cycles[size_t(c)].end_frame;
  // Its target can be prepared.
  EXPECT_NO_THROW(MakeCycleObjective(fit, c));
}

TEST(SteadiestCycle, TiesGoToTheCycleNearestTheMiddle) {
  const ClipFit fit = DriftingWalk(0, 0);  // Every cycle repeats itself exactly.
  EXPECT_EQ(SteadiestCycle(fit), testing::MiddleCycle(fit));
}

TEST(SteadiestCycle, SkipsTheStartOfASharedClip) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  // cmu_02_01 starts standing: its first cycle is the gait initiation.
  const ClipFit& fit = testing::SharedClipFit("cmu_02_01_walk.bvh");
  EXPECT_GT(SteadiestCycle(fit), 0);
}

}  // namespace
}  // namespace walktune
