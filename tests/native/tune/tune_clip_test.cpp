#include <gtest/gtest.h>

#include <cstring>

#include "test_paths.h"
#include "walktune/bvh/bvh_reader.h"
#include "walktune/objective/clip_fit.h"
#include "walktune/tune/annealer.h"

namespace walktune {
namespace {

// The annealer on the real objective: it improves the fit, and one thread computes bit for bit what
// two compute (chains exchange at fixed evaluation counts, never by timing).
TEST(TuneClip, ImprovesTheFitAndIsDeterministicAcrossThreadCounts) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const ClipFit fit = PrepareClipFit(ImportClip(bvh::ReadBvhFile(testing::SharedClip("cmu_07_01_walk.bvh"))));
  auto objective = MakeCycleObjective(fit, int(fit.gait.cycles.size()) / 2);
  const double f0 = objective->value();
  const double mpjpe0 = objective->Report().mpjpe_m;
  AnnealOptions o;
  o.seed = 4;
  o.max_evaluations = 3000;
  o.threads = 1;
  const AnnealResult one = Anneal(*objective, DefaultParams(), o);
  o.threads = 2;
  const AnnealResult two = Anneal(*objective, DefaultParams(), o);
  EXPECT_EQ(std::memcmp(one.best_x.data(), two.best_x.data(), sizeof(double) * kParamCount), 0);
  EXPECT_EQ(one.best_f, two.best_f);
  EXPECT_LT(one.best_f, 0.8 * f0);
  objective->Reset(one.best_x);
  EXPECT_NEAR(objective->value(), one.best_f, 1e-12 * one.best_f);
  EXPECT_LT(objective->Report().mpjpe_m, mpjpe0);
}

}  // namespace
}  // namespace walktune
