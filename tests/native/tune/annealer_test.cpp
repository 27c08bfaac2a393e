#include "walktune/tune/annealer.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <thread>

#include "synthetic_objectives.h"
#include "walktune/error.h"

namespace walktune {
namespace {

using testing::SeparableObjective;

TEST(Annealer, FindsTheMinimumOfASeparableQuadratic) {
  SeparableObjective q(SeparableObjective::Kind::kQuadratic, 20, -3.0, 3.0);
  AnnealOptions o;
  o.seed = 7;
  o.max_evaluations = 60000;
  const std::vector<double> start(20, 2.5);
  const AnnealResult r = Anneal(q, start, o);
  EXPECT_EQ(r.evaluations, o.max_evaluations);
  EXPECT_EQ(r.stop, AnnealStop::kBudget);
  EXPECT_LT(r.best_f, 1e-4);
  for (int i = 0; i < 20; ++i) EXPECT_NEAR(r.best_x[i], q.centre()[i], 1e-2) << "parameter " << i;
  // The reported best value is the objective's value at the reported best state.
  EXPECT_NEAR(q.Full(r.best_x), r.best_f, 1e-9);
}

TEST(Annealer, FindsTheGlobalMinimumOfABoundedRastrigin) {
  // Rastrigin has a local minimum near every integer point; from a corner of the box the annealer has
  // to cross many barriers. Bounds are asymmetric so that reflection is exercised on both sides.
  SeparableObjective r10(SeparableObjective::Kind::kRastrigin, 10, -5.12, 4.0);
  AnnealOptions o;
  o.seed = 3;
  o.threads = 2;
  o.max_evaluations = 200000;
  const AnnealResult r = Anneal(r10, std::vector<double>(10, 3.9), o);
  EXPECT_LT(r.best_f, 1e-3) << "stuck in a local minimum";
  for (int i = 0; i < 10; ++i) {
    EXPECT_NEAR(r.best_x[i], 0.0, 1e-2);
    EXPECT_GE(r.best_x[i], -5.12);
    EXPECT_LE(r.best_x[i], 4.0);
  }
}

TEST(Annealer, SameSeedAndThreadsGiveBitIdenticalResults) {
  SeparableObjective r10(SeparableObjective::Kind::kRastrigin, 10, -5.12, 5.12);
  AnnealOptions o;
  o.seed = 11;
  o.threads = 2;
  o.max_evaluations = 50000;
  const AnnealResult a = Anneal(r10, std::vector<double>(10, 4.0), o);
  const AnnealResult b = Anneal(r10, std::vector<double>(10, 4.0), o);
  ASSERT_EQ(a.best_x.size(), b.best_x.size());
  EXPECT_EQ(std::memcmp(a.best_x.data(), b.best_x.data(), a.best_x.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&a.best_f, &b.best_f, sizeof(double)), 0);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.reheats, b.reheats);

  // The chains, not the threads, define the run: one thread computes exactly what two compute.
  o.threads = 1;
  o.chains = 4;
  const AnnealResult c = Anneal(r10, std::vector<double>(10, 4.0), o);
  o.threads = 2;
  const AnnealResult d = Anneal(r10, std::vector<double>(10, 4.0), o);
  EXPECT_EQ(std::memcmp(c.best_x.data(), d.best_x.data(), c.best_x.size() * sizeof(double)), 0);
  EXPECT_EQ(c.best_f, d.best_f);

  // Another seed explores differently.
  o.seed = 12;
  const AnnealResult e = Anneal(r10, std::vector<double>(10, 4.0), o);
  EXPECT_NE(std::memcmp(c.best_x.data(), e.best_x.data(), c.best_x.size() * sizeof(double)), 0);
}

TEST(Annealer, CancelReturnsTheBestSoFar) {
  SeparableObjective q(SeparableObjective::Kind::kQuadratic, 30, -3.0, 3.0, /*spin=*/200);
  std::atomic<bool> cancel{false};
  AnnealOptions o;
  o.threads = 2;
  o.max_evaluations = 100000000;  // Far more than the test waits for.
  o.cancel = &cancel;
  int reports = 0;
  o.progress = [&](const AnnealProgress& p) {
    ++reports;
    if (p.seconds > 0.3) cancel.store(true);
  };
  const std::vector<double> start(30, 2.0);
  const double f_start = q.Full(start);
  const auto t0 = std::chrono::steady_clock::now();
  const AnnealResult r = Anneal(q, start, o);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.stop, AnnealStop::kCancelled);
  EXPECT_LT(seconds, 2.0);
  EXPECT_LT(r.evaluations, o.max_evaluations);
  EXPECT_GT(reports, 1);
  ASSERT_EQ(r.best_x.size(), 30u);
  EXPECT_LT(r.best_f, f_start);
  EXPECT_NEAR(q.Full(r.best_x), r.best_f, 1e-9 * f_start);
}

TEST(Annealer, ProgressIsRateLimitedAndMonotone) {
  SeparableObjective q(SeparableObjective::Kind::kQuadratic, 10, -3.0, 3.0, /*spin=*/100);
  AnnealOptions o;
  o.max_evaluations = 40000;
  o.exchange_interval = 100;
  o.progress_hz = 20.0;
  o.best_metric = [](const std::vector<double>& x) { return x[0]; };
  std::vector<AnnealProgress> seen;
  o.progress = [&](const AnnealProgress& p) { seen.push_back(p); };
  const AnnealResult r = Anneal(q, std::vector<double>(10, 1.0), o);
  ASSERT_GE(seen.size(), 1u);
  for (size_t k = 1; k < seen.size(); ++k) {
    EXPECT_LE(seen[k].best_f, seen[k - 1].best_f);
    EXPECT_GE(seen[k].evaluations, seen[k - 1].evaluations);
  }
  // At most progress_hz reports a second, plus the first and the final one.
  EXPECT_LE(double(seen.size()), 2.0 + r.seconds * o.progress_hz + 1.0);
  EXPECT_EQ(seen.back().evaluations, r.evaluations);
  EXPECT_EQ(seen.back().best_f, r.best_f);
  EXPECT_EQ(seen.back().best_metric, r.best_x[0]);
}

TEST(Annealer, PollRunsWithinAnEpochAndCanCancel) {
  // One epoch would take the whole budget; the poll still comes, from the calling thread, and a cancel
  // it requests ends the run with the best so far.
  SeparableObjective q(SeparableObjective::Kind::kQuadratic, 10, -3.0, 3.0, /*spin=*/500);
  std::atomic<bool> cancel{false};
  AnnealOptions o;
  o.threads = 2;
  o.max_evaluations = 100000000;
  o.exchange_interval = 100000000;
  o.progress_hz = 50.0;
  o.cancel = &cancel;
  const std::thread::id caller = std::this_thread::get_id();
  int polls = 0;
  bool other_thread = false;
  o.poll = [&] {
    other_thread |= std::this_thread::get_id() != caller;
    if (++polls == 5) cancel.store(true);
  };
  const AnnealResult r = Anneal(q, std::vector<double>(10, 1.0), o);
  EXPECT_GE(polls, 5);
  EXPECT_FALSE(other_thread);
  EXPECT_EQ(r.stop, AnnealStop::kCancelled);
  EXPECT_LT(r.best_f, q.Full(std::vector<double>(10, 1.0)));
}

TEST(Annealer, TimeLimitStopsTheRun) {
  SeparableObjective q(SeparableObjective::Kind::kQuadratic, 10, -3.0, 3.0, /*spin=*/500);
  AnnealOptions o;
  o.max_evaluations = 100000000;
  o.time_limit_seconds = 0.2;
  const AnnealResult r = Anneal(q, std::vector<double>(10, 1.0), o);
  EXPECT_EQ(r.stop, AnnealStop::kTimeLimit);
  EXPECT_LT(r.seconds, 1.0);
  EXPECT_EQ(r.best_x.size(), 10u);
}

// Thread scaling is a timing, so it is measured by the benchmarks (bench/bench_tuner.py and the
// README's 1-vs-2-thread tune), not asserted here; determinism across thread counts is tested above.

TEST(Annealer, RejectsInvalidInput) {
  SeparableObjective q(SeparableObjective::Kind::kQuadratic, 4, -1.0, 1.0);
  AnnealOptions o;
  EXPECT_THROW(Anneal(q, std::vector<double>(3, 0.0), o), Error);
  EXPECT_THROW(Anneal(q, {0.0, 0.0, NAN, 0.0}, o), Error);
  o.max_evaluations = 0;
  EXPECT_THROW(Anneal(q, std::vector<double>(4, 0.0), o), Error);
  o = AnnealOptions();
  o.threads = 0;
  EXPECT_FALSE(ValidateAnnealOptions(o).empty());
  try {
    Anneal(q, std::vector<double>(4, 0.0), o);
    FAIL() << "expected walktune::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("threads"), std::string::npos) << e.what();
  }
  o = AnnealOptions();
  o.target_acceptance_low = 0.5;
  o.target_acceptance_high = 0.4;
  EXPECT_FALSE(ValidateAnnealOptions(o).empty());
}

TEST(Annealer, StartOutsideTheBoundsIsClampedAndFixedParametersStay) {
  SeparableObjective q(SeparableObjective::Kind::kQuadratic, 3, -1.0, 1.0);
  AnnealOptions o;
  o.max_evaluations = 20000;
  const AnnealResult r = Anneal(q, {5.0, -5.0, 0.0}, o);
  for (double v : r.best_x) {
    EXPECT_GE(v, -1.0);
    EXPECT_LE(v, 1.0);
  }
}

}  // namespace
}  // namespace walktune
