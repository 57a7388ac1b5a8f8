#include "fdi/decision/block_cusum.hpp"

#include <algorithm>

#include "fdi/common/error.hpp"

namespace fdi::decision {

BlockCusum::BlockCusum(double sigma_block, const BlockCusumOptions& options)
    : sigma_(sigma_block), o_(options) {
  if (!(sigma_block > 0.0)) throw InvalidArgument("a block CUSUM's σ_B must be positive");
  if (!(o_.block_s > 0.0) || !(o_.reference >= 0.0) || !(o_.threshold > 0.0) || !(o_.cap >= 1.0))
    throw InvalidArgument("block CUSUM options: block_s and threshold > 0, reference ≥ 0, cap ≥ 1");
}

BlockCusum::Result BlockCusum::Update(double t_s, bool valid, double raw) {
  Result out;
  if (std::isnan(block_start_)) block_start_ = t_s;
  // A block is the samples of [start, start + block_s); half a period of slack for rounding.
  if (t_s - block_start_ >= o_.block_s - 1e-9) {
    out.block_ended = true;
    out.block_empty = count_ == 0;
    if (count_ > 0) {
      const double y = sum_ / count_ / sigma_;
      const double cap = o_.cap * o_.threshold;
      upper_ = std::min(cap, std::max(0.0, upper_ + y - o_.reference));
      lower_ = std::min(cap, std::max(0.0, lower_ - y - o_.reference));
      if (sign_ == 0 && (upper_ >= o_.threshold || lower_ >= o_.threshold)) {
        sign_ = upper_ >= lower_ ? 1 : -1;
        out.change = Change::kRaised;
      } else if ((sign_ > 0 && upper_ == 0.0) || (sign_ < 0 && lower_ == 0.0)) {
        sign_ = 0;
        out.change = Change::kCleared;
      }
    }
    block_start_ = t_s;
    sum_ = 0.0;
    count_ = 0;
  }
  if (valid) {
    sum_ += raw;
    ++count_;
  }
  return out;
}

double CusumAverageRunLength(double shift, double reference, double threshold) {
  const double delta = shift - reference;
  const double b = threshold + 1.166;
  if (std::abs(delta) < 1e-9) return b * b;
  return (std::exp(-2.0 * delta * b) + 2.0 * delta * b - 1.0) / (2.0 * delta * delta);
}

}  // namespace fdi::decision
