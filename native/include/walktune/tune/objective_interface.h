#pragma once

#include <memory>
#include <vector>

namespace walktune {

// What the annealer needs of an objective: full evaluation that caches state, cheap evaluation of a
// proposal that changes a few coordinates, and committing an accepted proposal. Each chain owns one
// instance (Clone) so chains on different threads share nothing mutable.
class IncrementalObjective {
 public:
  virtual ~IncrementalObjective() = default;

  // Number of parameters.
  virtual int dimension() const = 0;
  // Lower and upper bounds per parameter.
  virtual const std::vector<double>& lower() const = 0;
  virtual const std::vector<double>& upper() const = 0;

  // Full evaluation at x (size dimension()); x becomes the current state.
  virtual double Reset(const std::vector<double>& x) = 0;
  // Value at the current state with x[indices[k]] = values[k]; does not change the current state.
  virtual double Propose(const int* indices, const double* values, int count) = 0;
  // Makes the last proposal the current state.
  virtual void Accept() = 0;
  // The current state.
  virtual const std::vector<double>& state() const = 0;

  // Independent copy (same data, own caches), for another chain or thread.
  virtual std::unique_ptr<IncrementalObjective> Clone() const = 0;
};

}  // namespace walktune
