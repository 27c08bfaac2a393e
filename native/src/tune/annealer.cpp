#include "walktune/tune/annealer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <thread>

#include "walktune/error.h"
#include "walktune/tune/random.h"

namespace walktune {
namespace {

using Clock = std::chrono::steady_clock;

// How often (in evaluations) a chain looks at the cancellation flag and the clock. Small enough that a
// cancel is honoured within well under a millisecond of work, large enough to cost nothing.
constexpr int kStopCheckInterval = 32;

// Initial temperature that accepts a fraction `chi` of the sampled uphill moves on average:
// mean_k exp(-d_k / T) = chi, solved by bisection on log T (the function is monotone in T).
double TemperatureForAcceptance(const std::vector<double>& uphill, double chi) {
  if (uphill.empty()) return 0.0;
  const double dmax = *std::max_element(uphill.begin(), uphill.end());
  double lo = std::log(dmax * 1e-12), hi = std::log(dmax * 1e12);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double t = std::exp(mid);
    double mean = 0.0;
    for (double d : uphill) mean += std::exp(-d / t);
    mean /= double(uphill.size());
    (mean < chi ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

// Reflects v into [lo, hi] as a mirror would (a triangle wave), so a step that overshoots a bound
// comes back inside by the overshoot instead of sticking to the bound.
double Reflect(double v, double lo, double hi) {
  const double w = hi - lo;
  if (!(w > 0.0)) return lo;
  if (v >= lo && v <= hi) return v;
  double t = std::fmod(v - lo, 2.0 * w);
  if (t < 0.0) t += 2.0 * w;
  return t <= w ? lo + t : hi - (t - w);
}

// Aligned to a cache line: chains on different threads update their counters on every evaluation,
// and neighbours in one vector would otherwise share lines.
struct alignas(64) Chain {
  std::unique_ptr<IncrementalObjective> objective;
  Rng rng;
  double f = 0.0;
  std::vector<double> best_x;
  double best_f = std::numeric_limits<double>::infinity();
  std::vector<double> step;       // Per parameter, in parameter units.
  std::vector<int> attempts, accepts;
  double t0 = 0.0, t_end = 0.0, temperature = 0.0, cooling = 1.0;
  int64_t budget = 0, evaluations = 0, last_improvement = 0;
  int reheats = 0;
  bool started = false;
  bool adopt = false;             // Move to `adopt_x` before the next epoch's moves.
  std::vector<double> adopt_x;
  // Move scratch, reused so that a move allocates nothing.
  std::vector<int> indices;
  std::vector<double> values;
};

class Run {
 public:
  Run(const IncrementalObjective& objective, const std::vector<double>& start, const AnnealOptions& o)
      : options_(o), start_(start) {
    dim_ = objective.dimension();
    lower_ = objective.lower();
    upper_ = objective.upper();
    for (int i = 0; i < dim_; ++i) {
      if (!(lower_[i] <= upper_[i]))
        throw Error("annealer: bounds of parameter " + std::to_string(i) + " are empty or not numbers");
      start_[i] = std::clamp(start_[i], lower_[i], upper_[i]);
      if (upper_[i] > lower_[i]) free_.push_back(i);
    }
    threads_ = std::max(1, o.threads);
    const int chains = o.chains > 0 ? o.chains : std::max(threads_, 4);
    threads_ = std::min(threads_, chains);
    chains_.resize(chains);
    for (int c = 0; c < chains; ++c) {
      Chain& ch = chains_[c];
      ch.objective = objective.Clone();
      ch.rng = Rng(o.seed, uint64_t(c));
      ch.budget = o.max_evaluations / chains + (c < o.max_evaluations % chains ? 1 : 0);
      ch.step.resize(dim_);
      for (int i = 0; i < dim_; ++i) ch.step[i] = o.initial_step * (upper_[i] - lower_[i]);
      ch.attempts.assign(dim_, 0);
      ch.accepts.assign(dim_, 0);
      ch.indices.resize(std::max(1, o.max_move_coordinates));
      ch.values.resize(ch.indices.size());
    }
  }

  AnnealResult Execute() {
    started_ = Clock::now();
    last_poll_ = started_;
    if (options_.time_limit_seconds > 0)
      deadline_ = started_ + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(options_.time_limit_seconds));
    AnnealResult result;
    result.chains = int(chains_.size());
    result.threads = threads_;
    auto last_report = started_;
    bool reported = false;
    while (!AllDone() && stop_.load(std::memory_order_relaxed) == kRunning) {
      RunEpoch();
      if (stop_.load() != kRunning || AllDone()) break;
      Exchange(&result);
      if (options_.progress) {
        const auto now = Clock::now();
        if (!reported || std::chrono::duration<double>(now - last_report).count() * options_.progress_hz >= 1.0) {
          Report();
          last_report = now;
          reported = true;
        }
      }
    }
    if (options_.progress) Report();

    const int b = BestChain();
    result.best_x = chains_[b].best_x;
    result.best_f = chains_[b].best_f;
    result.evaluations = TotalEvaluations();
    result.seconds = std::chrono::duration<double>(Clock::now() - started_).count();
    const int s = stop_.load();
    result.stop = s == kCancelled ? AnnealStop::kCancelled : s == kTimeUp ? AnnealStop::kTimeLimit
                                                                           : AnnealStop::kBudget;
    for (const Chain& ch : chains_) result.reheats += ch.reheats;
    result.initial_temperature = chains_[0].t0;
    result.final_temperature = chains_[b].temperature;
    return result;
  }

 private:
  enum { kRunning = 0, kCancelled = 1, kTimeUp = 2 };

  bool AllDone() const {
    for (const Chain& ch : chains_)
      if (ch.evaluations < ch.budget) return false;
    return true;
  }
  int64_t TotalEvaluations() const {
    int64_t n = 0;
    for (const Chain& ch : chains_) n += ch.evaluations;
    return n;
  }
  // Lowest best value; ties go to the lower chain index so the choice never depends on timing.
  int BestChain() const {
    int b = 0;
    for (int c = 1; c < int(chains_.size()); ++c)
      if (chains_[c].best_f < chains_[b].best_f) b = c;
    return b;
  }

  void Report() {
    const int b = BestChain();
    const Chain& ch = chains_[b];
    AnnealProgress p;
    p.evaluations = TotalEvaluations();
    p.budget = options_.max_evaluations;
    p.best_f = ch.best_f;
    p.best_metric = options_.best_metric && !ch.best_x.empty() ? options_.best_metric(ch.best_x)
                                                               : std::numeric_limits<double>::quiet_NaN();
    p.temperature = ch.temperature;
    p.seconds = std::chrono::duration<double>(Clock::now() - started_).count();
    options_.progress(p);
  }

  // Each thread runs a fixed set of chains (t, t + threads, ...) for one epoch. The epoch's end is a
  // fixed evaluation count per chain, so what a chain computes never depends on the other threads.
  void RunEpoch() {
    std::vector<std::exception_ptr> errors(threads_);
    auto work = [&](int t) {
      try {
        for (int c = t; c < int(chains_.size()); c += threads_) RunChain(chains_[c], t == 0);
      } catch (...) {
        errors[t] = std::current_exception();
        stop_.store(kCancelled);
      }
    };
    std::vector<std::thread> pool;
    pool.reserve(threads_ - 1);
    for (int t = 1; t < threads_; ++t) pool.emplace_back(work, t);
    work(0);
    for (std::thread& th : pool) th.join();
    for (auto& e : errors)
      if (e) std::rethrow_exception(e);
  }

  // Chains that lag behind the global best move to it with some probability, so that the budget is
  // spent around the most promising state while the others keep some diversity.
  void Exchange(AnnealResult* result) {
    const int b = BestChain();
    ++result->exchanges;
    for (int c = 0; c < int(chains_.size()); ++c) {
      Chain& ch = chains_[c];
      if (c == b || ch.evaluations >= ch.budget) continue;
      if (ch.best_f > chains_[b].best_f && ch.rng.Uniform() < options_.adopt_probability) {
        ch.adopt = true;
        ch.adopt_x = chains_[b].best_x;
      }
    }
  }

  bool CheckStop() {
    if (stop_.load(std::memory_order_relaxed) != kRunning) return true;
    if (options_.cancel && options_.cancel->load(std::memory_order_relaxed)) {
      stop_.store(kCancelled);
      return true;
    }
    if (options_.time_limit_seconds > 0 && Clock::now() >= deadline_) {
      int expected = kRunning;
      stop_.compare_exchange_strong(expected, kTimeUp);
      return true;
    }
    return false;
  }

  void Improve(Chain& ch, double f) {
    if (f < ch.best_f) {
      ch.best_f = f;
      ch.best_x = ch.objective->state();
      ch.last_improvement = ch.evaluations;
    }
  }

  // Picks 1..max coordinates (each extra one half as likely), distinct, among the free parameters.
  int PickCoordinates(Chain& ch) {
    const int max_k = std::min<int>(int(ch.indices.size()), int(free_.size()));
    int k = 1;
    while (k < max_k && ch.rng.Uniform() < 0.5) ++k;
    for (int j = 0; j < k; ++j) {
      int idx;
      bool dup;
      do {
        idx = free_[ch.rng.Below(uint64_t(free_.size()))];
        dup = false;
        for (int m = 0; m < j; ++m) dup |= ch.indices[m] == idx;
      } while (dup);
      ch.indices[j] = idx;
    }
    return k;
  }

  int ProposeMove(Chain& ch) {
    const int k = PickCoordinates(ch);
    const std::vector<double>& x = ch.objective->state();
    for (int j = 0; j < k; ++j) {
      const int i = ch.indices[j];
      // Cauchy steps (Szu and Hartley's fast annealing): mostly local, with heavy tails that now and
      // then jump a coordinate across the barriers a Gaussian of the adapted width would never cross.
      const double r = options_.cauchy_steps ? ch.rng.Cauchy() : ch.rng.Normal();
      ch.values[j] = Reflect(x[i] + ch.step[i] * r, lower_[i], upper_[i]);
    }
    return k;
  }

  void Start(Chain& ch) {
    ch.started = true;
    ch.f = ch.objective->Reset(start_);
    ++ch.evaluations;
    Improve(ch, ch.f);
    // Calibration: uphill steps from the start measure the scale of f that the temperature must match.
    std::vector<double> uphill;
    const int moves = int(std::min<int64_t>(options_.calibration_moves, std::max<int64_t>(0, ch.budget / 10)));
    for (int m = 0; m < moves && !free_.empty(); ++m) {
      const int k = ProposeMove(ch);
      const double f = ch.objective->Propose(ch.indices.data(), ch.values.data(), k);
      ++ch.evaluations;
      if (f > ch.f) uphill.push_back(f - ch.f);
      if (f < ch.best_f) {
        // Keep a lucky calibration move: accept it so the best state is the objective's state.
        ch.objective->Accept();
        ch.f = f;
        Improve(ch, f);
      }
    }
    ch.t0 = TemperatureForAcceptance(uphill, options_.initial_acceptance);
    if (!(ch.t0 > 0.0)) ch.t0 = 1e-12 * std::max(1.0, std::abs(ch.f));
    ch.t_end = ch.t0 * options_.final_temperature_ratio;
    SetSchedule(ch, ch.t0);
  }

  // Geometric cooling from `from` to t_end over the chain's remaining evaluations.
  void SetSchedule(Chain& ch, double from) {
    ch.temperature = from;
    const int64_t left = std::max<int64_t>(1, ch.budget - ch.evaluations);
    ch.cooling = std::pow(ch.t_end / from, 1.0 / double(left));
  }

  void Adapt(Chain& ch, int i) {
    if (ch.attempts[i] < options_.adapt_interval) return;
    const double rate = double(ch.accepts[i]) / double(ch.attempts[i]);
    const double range = upper_[i] - lower_[i];
    if (rate > options_.target_acceptance_high) ch.step[i] = std::min(ch.step[i] * 1.3, range);
    else if (rate < options_.target_acceptance_low) ch.step[i] = std::max(ch.step[i] / 1.3, range * 1e-9);
    ch.attempts[i] = 0;
    ch.accepts[i] = 0;
  }

  // Polls the caller (see AnnealOptions::poll) when due; only the calling thread does.
  void MaybePoll() {
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_poll_).count() * options_.progress_hz >= 1.0) {
      last_poll_ = now;
      options_.poll();
    }
  }

  void RunChain(Chain& ch, bool caller_thread) {
    const bool poll = caller_thread && bool(options_.poll);
    if (ch.evaluations >= ch.budget) return;
    if (!ch.started) Start(ch);
    if (ch.adopt) {
      ch.adopt = false;
      ch.f = ch.objective->Reset(ch.adopt_x);
      ++ch.evaluations;
      ch.last_improvement = ch.evaluations;
      Improve(ch, ch.f);
    }
    const int64_t epoch_end = std::min(ch.budget, ch.evaluations + options_.exchange_interval);
    int until_check = kStopCheckInterval;
    while (ch.evaluations < epoch_end && !free_.empty()) {
      if (--until_check == 0) {
        until_check = kStopCheckInterval;
        if (poll) MaybePoll();
        if (CheckStop()) return;
      }
      const int k = ProposeMove(ch);
      const double f = ch.objective->Propose(ch.indices.data(), ch.values.data(), k);
      ++ch.evaluations;
      const double delta = f - ch.f;
      const bool accept = delta <= 0.0 || ch.rng.Uniform() < std::exp(-delta / ch.temperature);
      for (int j = 0; j < k; ++j) {
        const int i = ch.indices[j];
        ++ch.attempts[i];
        if (accept) ++ch.accepts[i];
        Adapt(ch, i);
      }
      if (accept) {
        ch.objective->Accept();
        ch.f = f;
        Improve(ch, f);
      }
      ch.temperature *= ch.cooling;
      // Stuck: go back to the best state and reheat, when enough budget is left to use the heat.
      if (ch.evaluations - ch.last_improvement > options_.stall_evaluations &&
          ch.budget - ch.evaluations > options_.stall_evaluations / 2) {
        ch.f = ch.objective->Reset(ch.best_x);
        ++ch.evaluations;
        ++ch.reheats;
        ch.last_improvement = ch.evaluations;
        SetSchedule(ch, std::min(ch.t0, ch.temperature * options_.reheat_factor));
      }
    }
    if (free_.empty()) ch.evaluations = ch.budget;
  }

  AnnealOptions options_;
  std::vector<double> start_;
  int dim_ = 0;
  std::vector<double> lower_, upper_;
  std::vector<int> free_;  // Parameters with a non-empty range; the others stay at their bound.
  int threads_ = 1;
  std::vector<Chain> chains_;
  std::atomic<int> stop_{kRunning};
  Clock::time_point started_, deadline_, last_poll_;
};

}  // namespace

const char* AnnealStopName(AnnealStop stop) {
  switch (stop) {
    case AnnealStop::kBudget: return "budget";
    case AnnealStop::kTimeLimit: return "time_limit";
    case AnnealStop::kCancelled: return "cancelled";
  }
  return "unknown";
}

std::string ValidateAnnealOptions(const AnnealOptions& o) {
  if (o.threads < 1) return "threads must be at least 1 (got " + std::to_string(o.threads) + ")";
  if (o.chains < 0) return "chains must be 0 (automatic) or positive (got " + std::to_string(o.chains) + ")";
  if (o.max_evaluations <= 0) return "max_evaluations must be positive (the schedule is laid out over it)";
  if (!(o.time_limit_seconds >= 0.0)) return "time_limit_seconds must be 0 (none) or positive";
  if (o.exchange_interval < 1) return "exchange_interval must be at least 1";
  if (!(o.adopt_probability >= 0.0 && o.adopt_probability <= 1.0)) return "adopt_probability must be in [0, 1]";
  if (o.calibration_moves < 0) return "calibration_moves must not be negative";
  if (!(o.initial_acceptance > 0.0 && o.initial_acceptance < 1.0)) return "initial_acceptance must be in (0, 1)";
  if (!(o.final_temperature_ratio > 0.0 && o.final_temperature_ratio <= 1.0))
    return "final_temperature_ratio must be in (0, 1]";
  if (!(o.initial_step > 0.0 && o.initial_step <= 1.0)) return "initial_step must be in (0, 1] (a fraction of the range)";
  if (!(o.target_acceptance_low > 0.0 && o.target_acceptance_low < o.target_acceptance_high &&
        o.target_acceptance_high < 1.0))
    return "target acceptance band must satisfy 0 < low < high < 1";
  if (o.adapt_interval < 1) return "adapt_interval must be at least 1";
  if (o.max_move_coordinates < 1) return "max_move_coordinates must be at least 1";
  if (o.stall_evaluations < 1) return "stall_evaluations must be at least 1";
  if (!(o.reheat_factor >= 1.0)) return "reheat_factor must be at least 1";
  if ((o.progress || o.poll) && !(o.progress_hz > 0.0))
    return "progress_hz must be positive when a progress or poll callback is set";
  return "";
}

AnnealResult Anneal(const IncrementalObjective& objective, const std::vector<double>& start,
                    const AnnealOptions& options) {
  const std::string problem = ValidateAnnealOptions(options);
  if (!problem.empty()) throw Error("annealer options: " + problem);
  if (int(start.size()) != objective.dimension())
    throw Error("annealer: start point has " + std::to_string(start.size()) + " values, the objective has " +
                std::to_string(objective.dimension()) + " parameters");
  if (int(objective.lower().size()) != objective.dimension() || int(objective.upper().size()) != objective.dimension())
    throw Error("annealer: the objective's bounds do not match its dimension");
  for (double v : start)
    if (!std::isfinite(v)) throw Error("annealer: start point holds a value that is not finite");
  Run run(objective, start, options);
  return run.Execute();
}

}  // namespace walktune
