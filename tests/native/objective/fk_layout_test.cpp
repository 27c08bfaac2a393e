// The objective's FK runs joint-major over frames, two frames a register, in blocks and frame ranges.
// These tests hold it to a plain per-frame Eigen FK on frame counts whose ranges and blocks do not
// divide evenly, with rest rotations that are not the identity, and after long runs of proposals.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "objective_fixture.h"
#include "walktune/objective/walk_objective.h"

namespace walktune {
namespace {

using testing::MiddleCycle;
using testing::SharedClipFit;

// Eq. 1 by the book: FK frame by frame in Eigen, then the weighted distances in the walking frame.
double ReferenceObjective(const Skeleton& sk, const std::vector<double>& weights, const CycleTarget& target,
                          const std::vector<Eigen::Vector3d>& t, const std::vector<Eigen::Quaterniond>& q,
                          double step_length_m) {
  const int J = sk.joint_count(), K = target.frames_per_cycle;
  std::vector<Eigen::Vector3d> wp(J);
  std::vector<Eigen::Quaterniond> wq(J);
  double total = 0.0;
  for (int k = 0; k < K; ++k) {
    for (int j = 0; j < J; ++j) {
      const size_t i = size_t(k) * J + j;
      const Eigen::Quaterniond local = sk.rest_rotations[j] * q[i];
      const int p = sk.parents[j];
      wq[j] = p < 0 ? local : wq[p] * local;
      wp[j] = p < 0 ? t[i] : Eigen::Vector3d(wp[p] + wq[p] * t[i]);
      Eigen::Vector3d e = wp[j] - target.positions[i];
      e.y() -= 2.0 * step_length_m * double(k) / double(K);
      total += weights[j] * e.norm();
    }
  }
  return total;
}

std::unique_ptr<WalkObjective> ObjectiveWithFrames(int frames) {
  const ClipFit& fit = SharedClipFit();
  CycleTargetOptions options;
  options.frames_per_cycle = frames;
  return MakeCycleObjective(fit, MiddleCycle(fit), options);
}

TEST(WalkObjectiveFk, MatchesAPerFrameFkOnUnevenFrameCounts) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  std::mt19937_64 rng(7);
  for (int frames : {30, 62}) {
    SCOPED_TRACE(frames);
    auto o = ObjectiveWithFrames(frames);
    std::vector<double> x = o->state();
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < kParamCount; ++i) x[i] = o->lower()[i] + u(rng) * (o->upper()[i] - o->lower()[i]);
    const double f = o->Reset(x);
    const double L = x[kStepLength] * o->target().leg_length_m;
    const double ref = ReferenceObjective(o->skeleton(), o->weights(), o->target(), o->local_translations(),
                                          o->local_rotations(), L);
    EXPECT_NEAR(f, ref, 1e-12 * ref);
    EXPECT_NEAR(o->FkDistance(o->local_translations().data(), o->local_rotations().data(), L), ref, 1e-12 * ref);
  }
}

TEST(WalkObjectiveFk, HonoursRestRotationsAndArbitraryPoses) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const ClipFit& fit = SharedClipFit();
  auto base = ObjectiveWithFrames(30);
  Skeleton sk = base->skeleton();
  std::mt19937_64 rng(11);
  auto random_rotation = [&] {
    std::normal_distribution<double> n(0.0, 1.0);
    return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
  };
  // Every third joint gets a rest rotation (leaves and inner joints alike), as a rig's bones would; a
  // small one, so the rest pose still stands upright as the procedure's rig requires.
  std::normal_distribution<double> axis(0.0, 1.0);
  for (int j = 0; j < sk.joint_count(); j += 3)
    sk.rest_rotations[j] = Eigen::AngleAxisd(0.2, Eigen::Vector3d(axis(rng), axis(rng), axis(rng)).normalized());
  WalkObjective o(sk, fit.roles, base->target(), base->weights());
  std::vector<Eigen::Vector3d> t(o.local_translations());
  std::vector<Eigen::Quaterniond> q(o.local_rotations());
  std::normal_distribution<double> n(0.0, 0.1);
  for (auto& v : t) v += Eigen::Vector3d(n(rng), n(rng), n(rng));
  for (auto& r : q) r = random_rotation();
  const double L = 0.7;
  const double ref = ReferenceObjective(sk, o.weights(), o.target(), t, q, L);
  EXPECT_NEAR(o.FkDistance(t.data(), q.data(), L), ref, 1e-12 * ref);
  // And the procedure's own poses on this rig, through a full evaluation.
  const double f = o.Reset(o.state());
  const double L2 = o.state()[kStepLength] * o.target().leg_length_m;
  EXPECT_NEAR(f, ReferenceObjective(sk, o.weights(), o.target(), o.local_translations(), o.local_rotations(), L2),
              1e-12 * f);
}

TEST(WalkObjectiveFk, CachesStayExactOverManyAcceptedProposals) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  auto o = ObjectiveWithFrames(62);
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> pick(0, kParamCount - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int move = 0; move < 2000; ++move) {
    const int i = pick(rng);
    const double v = o->lower()[i] + u(rng) * (o->upper()[i] - o->lower()[i]);
    o->Propose(&i, &v, 1);
    if (move % 2 == 0) o->Accept();
  }
  const double cached = o->value();
  const std::vector<Eigen::Vector3d> before = o->ProcedurePositions();
  auto fresh = ObjectiveWithFrames(62);
  const double full = fresh->Reset(o->state());
  EXPECT_NEAR(cached, full, 1e-12 * full);
  const std::vector<Eigen::Vector3d> after = fresh->ProcedurePositions();
  ASSERT_EQ(before.size(), after.size());
  double worst = 0.0;
  for (size_t k = 0; k < before.size(); ++k) worst = std::max(worst, (before[k] - after[k]).norm());
  EXPECT_LT(worst, 1e-12);
}

}  // namespace
}  // namespace walktune
