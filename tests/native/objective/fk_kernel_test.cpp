// The objective's FK kernel is compiled per vector width and picked at run time. Every width must give
// the same bits as plain doubles (values, positions and every proposal of an annealing-like run), so
// results never depend on the machine; and the widest the CPU runs is the default.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "../procedure/procedure_fixtures.h"
#include "objective_fixture.h"
#include "walktune/error.h"
#include "walktune/objective/joint_weights.h"
#include "walktune/objective/walk_objective.h"

namespace walktune {
namespace {

using testing::FixtureSkeleton;
using testing::LoadBvhSkeleton;

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// An objective on a fixture skeleton (no shared clips needed) whose target is the rest pose, jittered:
// the Rigify fixture has rest rotations that are not the identity, the CMU-like one has none.
struct FixtureObjective {
  testing::LoadedSkeleton s;
  std::unique_ptr<WalkObjective> objective;

  FixtureObjective(const std::string& skeleton, int frames) : s(LoadBvhSkeleton(FixtureSkeleton(skeleton))) {
    const Skeleton& sk = s.clip.skeleton;
    const WalkRig rig = BuildWalkRig(sk, s.roles);
    CycleTarget t;
    t.frames_per_cycle = frames;
    t.joint_count = sk.joint_count();
    t.leg_length_m = rig.leg_length_m;
    std::mt19937_64 rng(17);
    std::normal_distribution<double> n(0.0, 0.05);
    for (int k = 0; k < frames; ++k)
      for (int j = 0; j < sk.joint_count(); ++j)
        t.positions.push_back(rig.rest_world_positions[j] + Eigen::Vector3d(n(rng), n(rng), n(rng)));
    objective = std::make_unique<WalkObjective>(sk, s.roles, t, JointWeights(sk, s.roles));
  }
};

// Everything an objective computes, at one FK width: full evaluations, the stand-alone FK, positions,
// and a run of proposals (some accepted) whose ranges start and end anywhere.
struct Run {
  std::vector<double> values;
  std::vector<Eigen::Vector3d> positions;
};

Run Exercise(WalkObjective& o, int width) {
  o.SetFkWidth(width);
  EXPECT_EQ(o.fk_width(), width);
  Run r;
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> x = DefaultParams();
  for (int i = 0; i < kParamCount; ++i) x[i] = o.lower()[i] + (0.3 + 0.4 * u(rng)) * (o.upper()[i] - o.lower()[i]);
  r.values.push_back(o.Reset(x));
  const double L = x[kStepLength] * o.target().leg_length_m;
  r.values.push_back(o.FkDistanceOfState(L));
  r.values.push_back(o.FkDistance(o.local_translations().data(), o.local_rotations().data(), L));
  std::uniform_int_distribution<int> pick(0, kParamCount - 1);
  for (int move = 0; move < 300; ++move) {
    const int i = pick(rng);
    const double v = o.lower()[i] + u(rng) * (o.upper()[i] - o.lower()[i]);
    r.values.push_back(o.Propose(&i, &v, 1));
    if (move % 3 == 0) o.Accept();
  }
  r.values.push_back(o.value());
  r.positions = o.ProcedurePositions();
  return r;
}

void ExpectEveryWidthMatchesPlainDoubles(WalkObjective& o, const std::string& what) {
  const Run reference = Exercise(o, 1);
  for (int width : WalkObjective::SupportedFkWidths()) {
    SCOPED_TRACE(what + ", width " + std::to_string(width));
    const Run r = Exercise(o, width);
    ASSERT_EQ(r.values.size(), reference.values.size());
    for (size_t i = 0; i < r.values.size(); ++i)
      ASSERT_TRUE(SameBits(r.values[i], reference.values[i]))
          << "value " << i << ": " << r.values[i] << " against " << reference.values[i];
    ASSERT_EQ(r.positions.size(), reference.positions.size());
    for (size_t i = 0; i < r.positions.size(); ++i)
      for (int a = 0; a < 3; ++a) ASSERT_TRUE(SameBits(r.positions[i][a], reference.positions[i][a])) << "position " << i;
  }
}

TEST(FkKernel, EveryWidthGivesTheBitsOfPlainDoublesOnFixtureSkeletons) {
  // Frame counts that fill whole registers, and ones that leave every narrower loop a remainder.
  for (const char* skeleton : {"cmu_like.bvh", "rigify_metarig.bvh", "mixamo_like.bvh"})
    for (int frames : {8, 30, 61}) {
      FixtureObjective f(skeleton, frames);
      ExpectEveryWidthMatchesPlainDoubles(*f.objective, std::string(skeleton) + ", " + std::to_string(frames) + " frames");
    }
}

TEST(FkKernel, EveryWidthGivesTheBitsOfPlainDoublesOnACmuClip) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const ClipFit& fit = testing::SharedClipFit();
  for (int frames : {60, 62}) {
    CycleTargetOptions options;
    options.frames_per_cycle = frames;
    auto o = MakeCycleObjective(fit, testing::MiddleCycle(fit), options);
    ExpectEveryWidthMatchesPlainDoubles(*o, std::to_string(frames) + " frames");
  }
}

TEST(FkKernel, TheWidestSupportedWidthIsTheDefault) {
  const std::vector<int> widths = WalkObjective::SupportedFkWidths();
  ASSERT_FALSE(widths.empty());
  EXPECT_EQ(widths.front(), 1);
  EXPECT_TRUE(std::is_sorted(widths.begin(), widths.end()));
#if defined(__x86_64__)
  EXPECT_NE(std::find(widths.begin(), widths.end(), 2), widths.end()) << "SSE2 is part of x86-64";
#endif
  FixtureObjective f("cmu_like.bvh", 8);
  EXPECT_EQ(f.objective->fk_width(), widths.back());
  // A clone runs at its original's width.
  f.objective->SetFkWidth(1);
  EXPECT_EQ(static_cast<WalkObjective&>(*f.objective->Clone()).fk_width(), 1);
  EXPECT_THROW(f.objective->SetFkWidth(3), Error);
  EXPECT_THROW(f.objective->SetFkWidth(16), Error);
  EXPECT_EQ(f.objective->fk_width(), 1);
}

}  // namespace
}  // namespace walktune
