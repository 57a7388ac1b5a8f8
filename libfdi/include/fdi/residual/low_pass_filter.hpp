#pragma once

#include <cmath>

namespace fdi::residual {

/// First-order low-pass y ← y + α(x − y) with α = 1 − e^{−Δt/τ}: the exact discretisation of
/// τẏ = x − y for x held over Δt. The first update sets y = x (no start-up transient).
class LowPassFilter {
 public:
  LowPassFilter() = default;
  /// @param time_constant_s τ > 0.  @param step_s Δt > 0 of Update().
  LowPassFilter(double time_constant_s, double step_s)
      : tau_(time_constant_s), alpha_(1.0 - std::exp(-step_s / time_constant_s)) {}

  double Update(double x) {
    y_ = started_ ? y_ + alpha_ * (x - y_) : x;
    started_ = true;
    return y_;
  }
  /// One update over an arbitrary interval Δt (irregular samples, e.g. GPS fixes).
  double UpdateOver(double x, double step_s) {
    const double alpha = 1.0 - std::exp(-step_s / tau_);
    y_ = started_ ? y_ + alpha * (x - y_) : x;
    started_ = true;
    return y_;
  }
  double value() const { return y_; }
  bool started() const { return started_; }
  void Reset() { started_ = false, y_ = 0.0; }

  /// The mutable state for pipeline::SavePipelineState (τ and α come from the constructor).
  template <class Archive>
  void SerializeState(Archive& ar) {
    ar(y_, started_);
  }

 private:
  double tau_ = 1.0;
  double alpha_ = 1.0;
  double y_ = 0.0;
  bool started_ = false;
};

}  // namespace fdi::residual
