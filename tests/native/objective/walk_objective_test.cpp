#include "walktune/objective/walk_objective.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "objective_fixture.h"
#include "walktune/error.h"
#include "walktune/objective/joint_weights.h"
#include "walktune/tune/annealer.h"

namespace walktune {
namespace {

using testing::MiddleCycle;
using testing::SharedClipFit;

std::vector<double> RandomParams(std::mt19937_64& rng, double spread) {
  std::vector<double> x = DefaultParams();
  for (int i = 0; i < kParamCount; ++i) {
    const ParamSpec& p = Param(i);
    std::uniform_real_distribution<double> u(-spread, spread);
    x[i] = std::clamp(x[i] + u(rng) * (p.upper - p.lower), p.lower, p.upper);
  }
  return x;
}

TEST(WalkObjective, ProposalsEqualFullEvaluations) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const ClipFit& fit = SharedClipFit();
  auto objective = MakeCycleObjective(fit, MiddleCycle(fit));
  std::mt19937_64 rng(5);
  std::vector<double> x = RandomParams(rng, 0.1);
  objective->Reset(x);
  std::uniform_int_distribution<int> pick(0, kParamCount - 1);
  for (int move = 0; move < 300; ++move) {
    int indices[3];
    double values[3];
    const int count = 1 + move % 3;
    std::vector<double> y = objective->state();
    for (int c = 0; c < count; ++c) {
      int i;
      bool dup;
      do {
        i = pick(rng);
        dup = false;
        for (int m = 0; m < c; ++m) dup |= indices[m] == i;
      } while (dup);
      // Every fourth move touches the step length, which moves the walking frame of every joint.
      if (c == 0 && move % 4 == 0) i = kStepLength;
      const ParamSpec& p = Param(i);
      indices[c] = i;
      values[c] = std::uniform_real_distribution<double>(p.lower, p.upper)(rng);
      y[i] = values[c];
    }
    const double proposed = objective->Propose(indices, values, count);
    const double full = objective->Evaluate(y);
    // Equal to rounding: the procedure may round a joint a last bit differently when it evaluates a
    // subset of groups, but nothing accumulates (totals are re-added from per-frame sums).
    ASSERT_NEAR(proposed, full, 1e-12 * full) << "move " << move << " changing parameter " << Param(indices[0]).name;
    if (move % 2 == 0) {
      objective->Accept();
      ASSERT_EQ(objective->state(), y);
      ASSERT_NEAR(objective->value(), full, 1e-12 * full);
    }
  }
  // After all that bookkeeping a fresh full evaluation of the state gives the tracked value.
  const double tracked = objective->value();
  EXPECT_NEAR(objective->Reset(objective->state()), tracked, 1e-12 * tracked);
}

TEST(WalkObjective, RejectedProposalLeavesTheStateAlone) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const ClipFit& fit = SharedClipFit();
  auto objective = MakeCycleObjective(fit, MiddleCycle(fit));
  const double f0 = objective->value();
  const std::vector<double> x0 = objective->state();
  const int i = kArmSwing;
  const double v = Param(i).upper;
  EXPECT_NE(objective->Propose(&i, &v, 1), f0);
  // No Accept: the next proposal starts from the original state.
  const int j = TimingParamIndex(kChFootLift, 1, true);
  const double w = Param(j).lower;
  const double fj = objective->Propose(&j, &w, 1);
  std::vector<double> y = x0;
  y[j] = w;
  EXPECT_NEAR(fj, objective->Evaluate(y), 1e-12 * fj);
  EXPECT_EQ(objective->state(), x0);
  EXPECT_EQ(objective->value(), f0);
}

TEST(WalkObjective, FkDistanceAndReportAgreeWithTheValue) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const ClipFit& fit = SharedClipFit();
  auto objective = MakeCycleObjective(fit, MiddleCycle(fit));
  const double L = objective->state()[kStepLength] * objective->target().leg_length_m;
  const double f = objective->FkDistance(objective->local_translations().data(),
                                         objective->local_rotations().data(), L);
  EXPECT_NEAR(f, objective->value(), 1e-9 * objective->value());

  const FitReport r = objective->Report();
  const auto p = objective->ProcedurePositions();
  const auto& m = objective->target().positions;
  double sum = 0.0, weighted = 0.0;
  const int J = objective->joint_count();
  for (size_t i = 0; i < p.size(); ++i) {
    sum += (p[i] - m[i]).norm();
    weighted += objective->weights()[i % J] * (p[i] - m[i]).norm();
  }
  EXPECT_NEAR(r.mpjpe_m, sum / double(p.size()), 1e-12);
  EXPECT_NEAR(weighted, objective->value(), 1e-9 * weighted);
  EXPECT_GE(r.max_joint_error_m, r.mpjpe_m);
  EXPECT_GE(r.peak_error_m, r.max_joint_error_m);
  ASSERT_GE(r.worst_joint, 0);
  EXPECT_EQ(r.joint_errors_m[r.worst_joint], r.max_joint_error_m);
}

TEST(WalkObjective, ItsOwnMotionAsTargetFitsExactly) {
  // The procedure's positions at a parameter set A*, used as the target, must give f(A*) = 0: the
  // procedure and the target are expressed in the same walking frame. From the defaults the
  // annealer must get most of the way back.
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const ClipFit& fit = SharedClipFit();
  auto probe = MakeCycleObjective(fit, MiddleCycle(fit));
  std::mt19937_64 rng(9);
  const std::vector<double> truth = RandomParams(rng, 0.15);
  probe->Reset(truth);
  CycleTarget target = probe->target();
  target.positions = probe->ProcedurePositions();
  WalkObjective self(fit.skeleton, fit.roles, target, probe->weights());
  EXPECT_LT(self.Reset(truth), 1e-9);
  const double f_default = self.Reset(DefaultParams());
  EXPECT_GT(f_default, 1.0);
  AnnealOptions o;
  o.threads = 2;
  o.max_evaluations = 6000;
  const AnnealResult r = Anneal(self, DefaultParams(), o);
  EXPECT_LT(r.best_f, 0.3 * f_default);
}

TEST(WalkObjective, ClonesAreIndependent) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const ClipFit& fit = SharedClipFit();
  auto objective = MakeCycleObjective(fit, MiddleCycle(fit));
  const double f0 = objective->value();
  auto clone = objective->Clone();
  const int i = kPelvisBob;
  const double v = Param(i).upper;
  const double fc = clone->Propose(&i, &v, 1);
  clone->Accept();
  EXPECT_NEAR(clone->Reset(clone->state()), fc, 1e-12 * fc);
  EXPECT_EQ(objective->value(), f0);
  EXPECT_EQ(objective->Reset(DefaultParams()), f0);
}

TEST(WalkObjective, RejectsParametersOutOfBounds) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const ClipFit& fit = SharedClipFit();
  auto objective = MakeCycleObjective(fit, MiddleCycle(fit));
  std::vector<double> x = DefaultParams();
  x[kStepHeight] = Param(kStepHeight).upper + 1.0;
  try {
    objective->Reset(x);
    FAIL() << "expected walktune::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("step_height"), std::string::npos) << e.what();
  }
  EXPECT_THROW(objective->Reset(std::vector<double>(10, 0.0)), Error);
  // The objective keeps its previous state.
  EXPECT_EQ(objective->state(), DefaultParams());
}

TEST(WalkObjective, RejectsInconsistentConstruction) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const ClipFit& fit = SharedClipFit();
  auto objective = MakeCycleObjective(fit, MiddleCycle(fit));
  std::vector<double> w = objective->weights();
  w.pop_back();
  EXPECT_THROW(WalkObjective(fit.skeleton, fit.roles, objective->target(), w), Error);
  CycleTarget t = objective->target();
  t.positions.resize(10);
  EXPECT_THROW(WalkObjective(fit.skeleton, fit.roles, t, objective->weights()), Error);
}

TEST(JointWeights, FeetAndHandsCountMoreAndBadWeightsAreRefused) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const ClipFit& fit = SharedClipFit();
  const std::vector<double> w = JointWeights(fit.skeleton, fit.roles);
  const LimbRoles& left = fit.roles.limb(Side::kLeft);
  EXPECT_EQ(w[left.ankle], 3.0);
  EXPECT_EQ(w[left.toe], 3.0);
  EXPECT_EQ(w[left.wrist], 2.0);
  EXPECT_EQ(w[left.knee], 1.0);
  EXPECT_EQ(w[fit.roles.pelvis], 1.0);
  // Fingers below the wrist are part of the hand.
  for (int j = 0; j < fit.skeleton.joint_count(); ++j)
    if (fit.skeleton.parents[j] == left.wrist) EXPECT_EQ(w[j], 2.0) << fit.skeleton.names[j];

  JointWeightOptions o;
  o.feet = -1.0;
  EXPECT_THROW(JointWeights(fit.skeleton, fit.roles, o), Error);
  o = JointWeightOptions();
  o.per_joint = {1.0, 2.0};
  EXPECT_THROW(JointWeights(fit.skeleton, fit.roles, o), Error);
  o.per_joint.assign(fit.skeleton.joint_count(), 0.0);
  EXPECT_THROW(JointWeights(fit.skeleton, fit.roles, o), Error);
  o.per_joint[3] = 0.5;
  EXPECT_EQ(JointWeights(fit.skeleton, fit.roles, o)[3], 0.5);
}

TEST(JointWeights, JointsOffTheBodyWeighNothing) {
  // joint_Root (a static placeholder the procedure does not drive) above Hips, Hips, a leg, a spine.
  Skeleton s;
  s.names = {"joint_Root", "Hips", "UpperLeg_L", "LowerLeg_L", "Foot_L", "Spine"};
  s.parents = {-1, 0, 1, 2, 3, 1};
  RoleMap roles;
  roles.pelvis = 1;
  roles.side[0].ankle = 4;
  const std::vector<double> w = JointWeights(s, roles);
  EXPECT_EQ(w, (std::vector<double>{0.0, 1.0, 1.0, 1.0, 3.0, 1.0}));
}

}  // namespace
}  // namespace walktune
