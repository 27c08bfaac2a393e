#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include "walktune/tune/objective_interface.h"

namespace walktune::testing {

// A separable objective f(x) = sum_i term(i, x_i) whose proposals cost one term per changed coordinate,
// the shape the annealer is built for. `spin` adds busy work per evaluation to make evaluations
// expensive enough that thread scaling is measurable.
class SeparableObjective : public IncrementalObjective {
 public:
  enum class Kind { kQuadratic, kRastrigin };

  SeparableObjective(Kind kind, int dimension, double lo, double hi, int spin = 0)
      : kind_(kind), lower_(dimension, lo), upper_(dimension, hi), x_(dimension, 0.0), spin_(spin) {
    for (int i = 0; i < dimension; ++i) centre_.push_back(kind == Kind::kQuadratic ? 0.3 * (i % 5) - 0.5 : 0.0);
  }

  int dimension() const override { return int(x_.size()); }
  const std::vector<double>& lower() const override { return lower_; }
  const std::vector<double>& upper() const override { return upper_; }

  double Reset(const std::vector<double>& x) override {
    x_ = x;
    sum_ = 0.0;
    for (int i = 0; i < dimension(); ++i) sum_ += Term(i, x_[i]);
    Spin();
    return sum_;
  }
  double Propose(const int* indices, const double* values, int count) override {
    double s = sum_;
    for (int k = 0; k < count; ++k) s += Term(indices[k], values[k]) - Term(indices[k], x_[indices[k]]);
    pending_.assign(indices, indices + count);
    pending_values_.assign(values, values + count);
    proposed_ = s;
    Spin();
    return s;
  }
  void Accept() override {
    for (size_t k = 0; k < pending_.size(); ++k) x_[pending_[k]] = pending_values_[k];
    sum_ = proposed_;
  }
  const std::vector<double>& state() const override { return x_; }
  std::unique_ptr<IncrementalObjective> Clone() const override {
    return std::make_unique<SeparableObjective>(*this);
  }

  const std::vector<double>& centre() const { return centre_; }
  double Full(const std::vector<double>& x) const {
    double s = 0.0;
    for (int i = 0; i < dimension(); ++i) s += Term(i, x[i]);
    return s;
  }

 private:
  double Term(int i, double v) const {
    const double d = v - centre_[i];
    if (kind_ == Kind::kQuadratic) return (1.0 + 0.5 * (i % 3)) * d * d;
    return 10.0 + d * d - 10.0 * std::cos(2.0 * M_PI * d);
  }
  void Spin() {
    volatile double acc = 0.0;
    for (int k = 0; k < spin_; ++k) acc = acc + std::sqrt(double(k));
  }

  Kind kind_;
  std::vector<double> lower_, upper_, x_, centre_;
  double sum_ = 0.0, proposed_ = 0.0;
  std::vector<int> pending_;
  std::vector<double> pending_values_;
  int spin_ = 0;
};

}  // namespace walktune::testing
