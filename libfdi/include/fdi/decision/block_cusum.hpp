#pragma once

#include <cmath>

#include "fdi/common/state_archive.hpp"

namespace fdi::decision {

/// Options of BlockCusum (DESIGN §6, "Sequential component evidence"). Defaults: blocks of
/// 0.5 s, reference k = 1 (tuned to shifts of 2 σ_B and more), threshold h = 5.
struct BlockCusumOptions {
  double block_s = 0.5;    ///< Samples are averaged over blocks of this length [s].
  double reference = 1.0;  ///< k, in units of σ_B: the drift subtracted per block.
  double threshold = 5.0;  ///< h, in units of σ_B: the statistic that raises the flag.
  /// The statistic is held at most this multiple of h, so that a flag clears within
  /// (cap − 1)·h/k blocks of the shift's end.
  double cap = 2.0;
};

/// A two-sided CUSUM (Page 1954) on the block means of one residual's raw samples. Blocks of
/// white samples have independent Gaussian means of standard deviation σ_B; standardised,
/// y_b = x̄_b / σ_B, and
///
///   g⁺_b = max(0, g⁺_{b−1} + y_b − k),   g⁻_b = max(0, g⁻_{b−1} − y_b − k),
///
/// the flag rises when either reaches h (its sign: the side that did) and falls when that side
/// is back at 0. AverageRunLength gives the theory's mean number of blocks to a rise.
class BlockCusum {
 public:
  enum class Change { kNone, kRaised, kCleared };
  /// What a sample did: a block ended (with or without samples), and the flag's change.
  struct Result {
    bool block_ended = false;
    bool block_empty = false;  ///< The block that ended had no valid sample.
    Change change = Change::kNone;
  };

  BlockCusum() = default;
  /// @param sigma_block σ_B, the fault-free standard deviation of a block mean (> 0).
  BlockCusum(double sigma_block, const BlockCusumOptions& options);

  /// One sample time t_s; `valid`: `raw` is a valid new sample of the residual.
  Result Update(double t_s, bool valid, double raw);

  bool active() const { return sign_ != 0; }
  /// +1 / −1 while raised (the side that rose), 0 otherwise.
  int sign() const { return sign_; }
  double upper() const { return upper_; }
  double lower() const { return lower_; }

  /// The mutable state for pipeline::SavePipelineState (σ_B and the options come from the
  /// constructor).
  template <class Archive>
  void SerializeState(Archive& ar) {
    ar(block_start_, sum_, state::Count(count_, "block CUSUM count"), upper_, lower_,
       state::InRange(sign_, -1, 1, "block CUSUM sign"));
  }

 private:
  double sigma_ = 1.0;
  BlockCusumOptions o_;
  double block_start_ = NAN;
  double sum_ = 0.0;
  int count_ = 0;
  double upper_ = 0.0, lower_ = 0.0;
  int sign_ = 0;
};

/// Siegmund's approximation of a one-sided CUSUM's average run length, in blocks, for
/// standardised increments of mean `shift` (σ_B units): with Δ = shift − k and b = h + 1.166,
/// ARL = (e^{−2Δb} + 2Δb − 1) / (2Δ²) (b² at Δ = 0). shift = 0: the mean time between false
/// rises of one side; a two-sided test's is half that. shift ≫ k: about b / Δ.
double CusumAverageRunLength(double shift, double reference, double threshold);

}  // namespace fdi::decision
