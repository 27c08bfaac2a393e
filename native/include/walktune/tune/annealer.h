#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "walktune/tune/objective_interface.h"

namespace walktune {

// What the annealer reports while it runs.
struct AnnealProgress {
  int64_t evaluations = 0;   // Evaluations done so far, all chains together.
  int64_t budget = 0;        // Evaluations the run may spend.
  double best_f = 0.0;       // Best objective value seen by any chain.
  double best_metric = 0.0;  // AnnealOptions::best_metric of the best state, NaN without one.
  double temperature = 0.0;  // Temperature of the chain holding the best state.
  double seconds = 0.0;      // Wall time since the run started.
};

// Settings of a run. The defaults suit an objective of a few hundred bounded parameters whose
// single-parameter re-evaluation is cheap.
struct AnnealOptions {
  uint64_t seed = 1;
  // Threads that run the chains. The result does not depend on it (only on `chains`), because chains
  // exchange states at fixed evaluation counts, never by timing.
  int threads = 1;
  // Independent chains; 0 = max(threads, 4).
  int chains = 0;
  // Evaluations of the whole run (all chains, calibration and resets included). Must be > 0: the
  // cooling schedule is laid out over it.
  int64_t max_evaluations = 200000;
  // Stops early (keeping the best so far) after this much wall time; 0 = no limit. A run stopped by
  // the clock is, by nature, not reproducible.
  double time_limit_seconds = 0.0;
  // Evaluations each chain makes between two exchanges of the best state.
  int exchange_interval = 1000;
  // Probability that a chain whose best is worse than the global best moves to the global best at an
  // exchange (drawn from the chain's own generator, so deterministic).
  double adopt_probability = 0.5;
  // Moves sampled from the start to measure the scale of uphill steps, per chain.
  int calibration_moves = 64;
  // Fraction of those uphill moves the initial temperature accepts (Ben-Ameur's rule).
  double initial_acceptance = 0.3;
  // Final temperature as a fraction of the initial one (geometric cooling in between).
  double final_temperature_ratio = 1e-6;
  // Initial step size of every parameter, as a fraction of its range.
  double initial_step = 0.1;
  // Band of acceptance rate the per-parameter step sizes are steered into.
  double target_acceptance_low = 0.3;
  double target_acceptance_high = 0.45;
  // Attempts of a parameter between two adaptations of its step size.
  int adapt_interval = 16;
  // Steps are Cauchy-distributed (heavy tails, fast annealing) when true, Gaussian when false.
  bool cauchy_steps = true;
  // Most coordinates a move changes (1 .. this, smaller counts more likely).
  int max_move_coordinates = 3;
  // A chain whose best has not improved for this many of its own evaluations goes back to its best
  // state and reheats by `reheat_factor` (capped at the initial temperature).
  int64_t stall_evaluations = 4000;
  double reheat_factor = 10.0;
  // Optional measure of a state reported with progress (e.g. MPJPE); called from the reporting thread.
  std::function<double(const std::vector<double>&)> best_metric;
  // Called from the thread that called Anneal, at most progress_hz times a second and once at the end.
  std::function<void(const AnnealProgress&)> progress;
  double progress_hz = 10.0;
  // Called between evaluations on the thread that called Anneal, at most progress_hz times a second,
  // also in the middle of an epoch: where a caller polls for a cancel request (a UI, Ctrl-C) that it
  // then signals through `cancel`. It must not touch the objective.
  std::function<void()> poll;
  // Checked every few evaluations; when it becomes true the run stops and returns the best so far.
  const std::atomic<bool>* cancel = nullptr;
};

// Why a run ended.
enum class AnnealStop { kBudget, kTimeLimit, kCancelled };
const char* AnnealStopName(AnnealStop stop);

struct AnnealResult {
  std::vector<double> best_x;
  double best_f = 0.0;
  int64_t evaluations = 0;
  double seconds = 0.0;
  AnnealStop stop = AnnealStop::kBudget;
  int chains = 0;
  int threads = 0;
  int reheats = 0;           // All chains together.
  int exchanges = 0;
  double initial_temperature = 0.0;  // Of chain 0.
  double final_temperature = 0.0;    // Of the chain that found the best.
};

// Simulated annealing over the bounded box of `objective`, starting every chain from `start`.
// Each chain owns a Clone() of the objective. Throws walktune::Error for invalid options or a start
// point of the wrong size; a start outside the bounds is clamped into them.
AnnealResult Anneal(const IncrementalObjective& objective, const std::vector<double>& start,
                    const AnnealOptions& options);

// Checks options against an objective; returns "" when valid, else a message naming the field.
std::string ValidateAnnealOptions(const AnnealOptions& options);

}  // namespace walktune
