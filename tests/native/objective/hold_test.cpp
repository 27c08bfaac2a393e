#include <gtest/gtest.h>

#include <random>

#include "../procedure/procedure_fixtures.h"
#include "walktune/error.h"
#include "walktune/objective/joint_weights.h"
#include "walktune/objective/walk_objective.h"
#include "walktune/tune/annealer.h"

// WalkObjective::Hold: a parameter the annealer must leave where it is.
namespace walktune {
namespace {

// Target: the procedure's own positions at a parameter set away from the defaults, so that tuning moves
// every parameter it may.
std::unique_ptr<WalkObjective> SelfTarget(const testing::LoadedSkeleton& s) {
  const Skeleton& sk = s.clip.skeleton;
  CycleTarget t;
  t.frames_per_cycle = 24;
  t.joint_count = sk.joint_count();
  t.positions.assign(size_t(t.frames_per_cycle) * sk.joint_count(), Eigen::Vector3d::Zero());
  WalkObjective probe(sk, s.roles, t, JointWeights(sk, s.roles));
  std::vector<double> x = DefaultParams();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.3, 0.7);
  for (int i = 0; i < kKeyParamCount; ++i) x[size_t(i)] = Param(i).lower + u(rng) * (Param(i).upper - Param(i).lower);
  probe.Reset(x);
  t.positions = probe.ProcedurePositions();
  return std::make_unique<WalkObjective>(sk, s.roles, t, JointWeights(sk, s.roles));
}

TEST(Hold, TheAnnealerLeavesAHeldParameterAtItsValue) {
  const auto s = testing::LoadBvhSkeleton(testing::FixtureSkeleton("cmu_like.bvh"));
  auto o = SelfTarget(s);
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
  auto o = SelfTarget(s);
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
