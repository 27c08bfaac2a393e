// A proposal re-evaluates only what its parameters influence (Influence(): the joint groups on the
// frames of the phase intervals), from channel samples cached per frame (only the channels the
// parameters enter are resampled). Every single parameter must still give what a full evaluation
// gives, and accepting and rejecting must leave caches that a fresh evaluation reproduces.
#include <gtest/gtest.h>

#include <algorithm>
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

// A discarded proposal is undone only where the next proposal does not overwrite it, and a Reset's
// state reaches the proposal buffers only with the next proposal: neither may leave a trace. An
// objective that makes a random extra proposal before each real one (sometimes after a Reset) must
// give every real proposal, and end in, exactly the bits of a clone that makes only the real ones.
TEST(ProposalCache, DiscardedProposalsAndResetsChangeNoLaterBit) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const std::string& name : testing::FixtureSkeletonNames())
    for (int frames : {30, 61}) {
      SCOPED_TRACE(name + ", " + std::to_string(frames) + " frames");
      const auto s = LoadBvhSkeleton(FixtureSkeleton(name));
      auto a = ObjectiveOn(s, frames, rng);
      std::unique_ptr<IncrementalObjective> b = a->Clone();
      auto random_move = [&](std::vector<int>* indices, std::vector<double>* values) {
        indices->clear();
        values->clear();
        const int count = 1 + int(rng() % 3);
        for (int c = 0; c < count; ++c) {
          const int i = rng() % 5 == 0 ? int(rng() % kKeyParamCount) : kKeyParamCount + int(rng() % kTimingParamCount);
          if (std::find(indices->begin(), indices->end(), i) != indices->end()) continue;
          indices->push_back(i);
          values->push_back(a->lower()[i] + u(rng) * (a->upper()[i] - a->lower()[i]));
        }
      };
      std::vector<int> junk_i, real_i;
      std::vector<double> junk_v, real_v;
      for (int step = 0; step < 300; ++step) {
        if (step % 100 == 50) {
          std::vector<double> x = a->state();
          for (int i = 0; i < kParamCount; ++i) x[i] = a->lower()[i] + u(rng) * (a->upper()[i] - a->lower()[i]);
          ASSERT_EQ(a->Reset(x), b->Reset(x));
        }
        random_move(&junk_i, &junk_v);
        random_move(&real_i, &real_v);
        a->Propose(junk_i.data(), junk_v.data(), int(junk_i.size()));
        const double fa = a->Propose(real_i.data(), real_v.data(), int(real_i.size()));
        const double fb = b->Propose(real_i.data(), real_v.data(), int(real_i.size()));
        ASSERT_EQ(fa, fb) << "step " << step;
        if (rng() % 2) {
          a->Accept();
          b->Accept();
        }
      }
      // A last no-op proposal restores the pending one; then both hold the same state to the bit.
      const int i = kStepHeight;
      const double v = a->state()[i];
      ASSERT_EQ(a->Propose(&i, &v, 1), b->Propose(&i, &v, 1));
      const auto& wb = static_cast<const WalkObjective&>(*b);
      EXPECT_EQ(a->ProcedurePositions(), wb.ProcedurePositions());
      const auto qa = a->local_rotations(), qb = wb.local_rotations();
      for (size_t k = 0; k < qa.size(); ++k) ASSERT_EQ(qa[k].coeffs(), qb[k].coeffs()) << k;
      EXPECT_EQ(a->local_translations(), wb.local_translations());
    }
}

}  // namespace
}  // namespace walktune
