#include <gtest/gtest.h>

#include <random>

#include "objective_fixture.h"
#include "walktune/error.h"
#include "walktune/objective/walk_objective.h"
#include "walktune/tune/annealer.h"

// WalkObjective::Hold: a parameter the annealer must leave where it is.
namespace walktune {
namespace {

TEST(Hold, TheAnnealerLeavesAHeldParameterAtItsValue) {
  const auto s = testing::LoadBvhSkeleton(testing::FixtureSkeleton("cmu_like.bvh"));
  std::mt19937_64 rng(5);
  auto o = testing::ObjectiveOn(s, 24, rng);
  o->Hold(kPelvisLead, 0.07);
  EXPECT_EQ(o->lower()[kPelvisLead], 0.07);
  EXPECT_EQ(o->upper()[kPelvisLead], 0.07);
  EXPECT_EQ(o->state()[kPelvisLead], 0.07);
  EXPECT_EQ(o->Clone()->upper()[kPelvisLead], 0.07);
  AnnealOptions options;
  options.max_evaluations = 4000;
  options.threads = 1;
  const AnnealResult r = Anneal(*o, DefaultParams(), options);
  EXPECT_EQ(r.best_x[kPelvisLead], 0.07);
  // The others did move: the run was not a no-op.
  EXPECT_NE(r.best_x[kStepLength], DefaultParams()[kStepLength]);
  EXPECT_LT(r.best_f, o->Evaluate(DefaultParams()));
}

TEST(Hold, RejectsAValueOutsideTheTable) {
  const auto s = testing::LoadBvhSkeleton(testing::FixtureSkeleton("cmu_like.bvh"));
  std::mt19937_64 rng(5);
  auto o = testing::ObjectiveOn(s, 24, rng);
  try {
    o->Hold(kPelvisLead, 0.5);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pelvis_lead"), std::string::npos) << e.what();
  }
  EXPECT_THROW(o->Hold(kParamCount, 0.0), Error);
  EXPECT_EQ(o->upper()[kPelvisLead], Param(kPelvisLead).upper);
}

}  // namespace
}  // namespace walktune
