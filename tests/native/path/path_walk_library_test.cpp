#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "../procedure/procedure_fixtures.h"
#include "walktune/library/gait_library_index.h"
#include "walktune/path/path_walk.h"
#include "walktune/procedure/params.h"

// What the walk along a path says about steps the gait library has no walks for: steps beyond it
// (longer or higher) always, full steps shorter than it, and never the steps that are short by design
// (into and out of standing, turning).
namespace walktune {
namespace {

using testing::FixtureSkeleton;
using testing::LoadBvhSkeleton;

// Walks at the corners and the middle of step lengths 0.6-1.1 and step heights 0.1-0.2 leg lengths.
GaitLibraryIndex RectangleLibrary() {
  RawGaitLibrary raw;
  raw.dimension = kParamCount;
  const double sites[][2] = {{0.6, 0.1}, {1.1, 0.1}, {1.1, 0.2}, {0.6, 0.2}, {0.85, 0.15}};
  int id = 0;
  for (const auto& s : sites) raw.samples.push_back({id++, s[0], s[1], DefaultParams()});
  return BuildGaitLibraryIndex(raw);
}

struct Fixture {
  testing::LoadedSkeleton loaded = LoadBvhSkeleton(FixtureSkeleton("cmu_like.bvh"));
  WalkRig rig = BuildWalkRig(loaded.clip.skeleton, loaded.roles);
  GaitLibraryIndex library = RectangleLibrary();

  // A walk along a straight 6 m path, its one segment's step length and height in leg lengths.
  PathWalk Walk(double length, double height, WalkEnd ends,
                const std::vector<Eigen::Vector3d>& points = {{0, 0, 0}, {0, 6, 0}}) const {
    PathWalkOptions options;
    options.start = options.end = ends;
    const double leg = rig.leg_length_m;
    return SynthesizePathWalk(rig, PathPolyline::Build(points), {{0, length * leg, height * leg, 0}}, &library,
                              options);
  }
};

int Count(const PathWalk& walk, LibrarySide side, bool shortened) {
  return int(std::count_if(walk.steps.begin(), walk.steps.end(), [&](const PathWalkStep& s) {
    return s.library_side == side && s.shortened == shortened;
  }));
}

std::string Warnings(const PathWalk& walk) {
  std::string all;
  for (const std::string& w : walk.warnings) all += w + "\n";
  return all;
}

TEST(PathWalkLibrary, AStraightWalkAtALibraryStepSaysNothingOfItsShortStartAndStop) {
  const Fixture fx;
  const PathWalk walk = fx.Walk(0.85, 0.15, WalkEnd::kStanding);
  EXPECT_TRUE(walk.warnings.empty()) << Warnings(walk);
  // The half steps into and out of standing are short by design; they take their segment's gait from
  // the library, which it holds.
  EXPECT_GE(Count(walk, LibrarySide::kInside, true), 2);
  for (const PathWalkStep& s : walk.steps) EXPECT_EQ(s.library_side, LibrarySide::kInside);
}

TEST(PathWalkLibrary, AUTurnSaysNothingOfItsTurningSteps) {
  const Fixture fx;
  const PathWalk walk = fx.Walk(0.85, 0.15, WalkEnd::kStanding, {{0, 0, 0}, {0, 3, 0}, {0.6, 3, 0}, {0.6, 0, 0}});
  ASSERT_GT(walk.plan.turning_steps, 0);
  EXPECT_TRUE(walk.warnings.empty()) << Warnings(walk);
}

TEST(PathWalkLibrary, StepsBeyondTheLibraryAreCountedLongerOrHigher) {
  const Fixture fx;
  const PathWalk longer = fx.Walk(1.15, 0.15, WalkEnd::kMidStride);
  const int n = int(longer.steps.size());
  ASSERT_EQ(Count(longer, LibrarySide::kLonger, false), n);
  ASSERT_EQ(longer.warnings.size(), 1u) << Warnings(longer);
  EXPECT_EQ(longer.warnings[0], std::to_string(n) + " of " + std::to_string(n) +
                                    " steps are longer or higher than the gait library's walks; they use its "
                                    "closest walk");
  // Higher: every step, the short ones into and out of standing too.
  const PathWalk higher = fx.Walk(0.85, 0.3, WalkEnd::kStanding);
  const int m = int(higher.steps.size());
  EXPECT_EQ(Count(higher, LibrarySide::kHigher, false) + Count(higher, LibrarySide::kHigher, true), m);
  ASSERT_EQ(higher.warnings.size(), 1u) << Warnings(higher);
  EXPECT_EQ(higher.warnings[0].rfind(std::to_string(m) + " of " + std::to_string(m) + " steps are longer or higher", 0),
            0u);
}

TEST(PathWalkLibrary, FullStepsShorterThanTheLibraryAreCountedApart) {
  const Fixture fx;
  const PathWalk walk = fx.Walk(0.4, 0.15, WalkEnd::kStanding);
  const int full = Count(walk, LibrarySide::kShorter, false);
  ASSERT_GT(full, 0);
  // The steps into and out of standing take their segment's gait, which is as short.
  ASSERT_GT(Count(walk, LibrarySide::kShorter, true), 0);
  EXPECT_EQ(Count(walk, LibrarySide::kInside, false), 0);
  ASSERT_EQ(walk.warnings.size(), 1u) << Warnings(walk);
  EXPECT_EQ(walk.warnings[0], std::to_string(full) + " of " + std::to_string(full) +
                                  " full steps are shorter than the gait library's walks; they use its closest walk");
}

TEST(PathWalkLibrary, LowStepsAreNotReported) {
  const Fixture fx;
  const PathWalk walk = fx.Walk(0.85, 0.05, WalkEnd::kMidStride);
  EXPECT_EQ(Count(walk, LibrarySide::kLower, false), int(walk.steps.size()));
  EXPECT_TRUE(walk.warnings.empty()) << Warnings(walk);
  EXPECT_STREQ(LibrarySideName(LibrarySide::kLower), "lower");
}

}  // namespace
}  // namespace walktune
