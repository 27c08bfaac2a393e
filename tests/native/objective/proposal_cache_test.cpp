// A proposal re-evaluates only what its parameters influence (Influence(): the joint groups on the
// frames of the phase intervals), from channel samples cached per frame (only the channels the
// parameters enter are resampled). Every single parameter must still give what a full evaluation
// gives, and accepting and rejecting must leave caches that a fresh evaluation reproduces.
#include <gtest/gtest.h>

#include <random>

#include "objective_fixture.h"
#include "walktune/objective/walk_objective.h"

namespace walktune {
namespace {

using testing::FixtureSkeleton;
using testing::LoadBvhSkeleton;
using testing::ObjectiveOn;

TEST(ProposalCache, EveryParameterProposedAloneEqualsAFullEvaluation) {
  std::mt19937_64 rng(31);
  for (const std::string& name : testing::FixtureSkeletonNames())
    for (int frames : {30, 61}) {
      SCOPED_TRACE(name + ", " + std::to_string(frames) + " frames");
      const auto s = LoadBvhSkeleton(FixtureSkeleton(name));
      auto o = ObjectiveOn(s, frames, rng);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      for (int round = 0; round < 2; ++round)
        for (int i = 0; i < kParamCount; ++i) {
          std::vector<double> y = o->state();
          y[i] = o->lower()[i] + u(rng) * (o->upper()[i] - o->lower()[i]);
          const double proposed = o->Propose(&i, &y[i], 1);
          const double full = o->Evaluate(y);
          ASSERT_NEAR(proposed, full, 1e-12 * full) << "parameter " << Param(i).name;
          if ((i + round) % 2 == 0) {
            o->Accept();
            ASSERT_EQ(o->state(), y);
          }
        }
      // What the caches hold after all that is what a fresh evaluation of the state computes.
      WalkObjective same(o->skeleton(), s.roles, o->target(), o->weights());
      const double f = same.Reset(o->state());
      EXPECT_NEAR(o->value(), f, 1e-12 * f);
      const auto a = o->ProcedurePositions(), b = same.ProcedurePositions();
      double worst = 0.0;
      for (size_t k = 0; k < a.size(); ++k) worst = std::max(worst, (a[k] - b[k]).norm());
      EXPECT_LT(worst, 1e-12);
      const auto qa = o->local_rotations(), qb = same.local_rotations();
      double angle = 0.0;
      for (size_t k = 0; k < qa.size(); ++k) angle = std::max(angle, qa[k].angularDistance(qb[k]));
      EXPECT_LT(angle, 1e-9);
    }
}

TEST(ProposalCache, ARejectedProposalLeavesNoTrace) {
  std::mt19937_64 rng(37);
  const auto s = LoadBvhSkeleton(FixtureSkeleton("rigify_metarig.bvh"));
  auto o = ObjectiveOn(s, 30, rng);
  const double f0 = o->value();
  const std::vector<Eigen::Vector3d> p0 = o->ProcedurePositions();
  // Sided timings, a centre timing, keyframe parameters, several at once.
  const int sets[][3] = {{TimingParamIndex(kChElbowFlex, 0, false), -1, -1},
                         {TimingParamIndex(kChFootPitch, 3, true), TimingParamIndex(kChShoulderSwing, 1, true), -1},
                         {TimingParamIndex(kChPelvisSway, 2, false), kArmSwing, -1},
                         {kStepLength, kPelvisLead, TimingParamIndex(kChWristFlex, 2, true)}};
  for (const auto& set : sets) {
    int indices[3], count = 0;
    double values[3];
    for (int i : set)
      if (i >= 0) {
        indices[count] = i;
        values[count++] = Param(i).upper;
      }
    o->Propose(indices, values, count);
  }
  // The last proposal is still pending; a no-op proposal restores it, then nothing may have moved.
  const int i = kStepHeight;
  const double v = o->state()[i];
  EXPECT_EQ(o->Propose(&i, &v, 1), f0);
  o->Accept();
  EXPECT_EQ(o->value(), f0);
  EXPECT_EQ(o->ProcedurePositions(), p0);
}

}  // namespace
}  // namespace walktune
