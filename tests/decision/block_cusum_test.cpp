// BlockCusum against the theory it cites (DESIGN §6, "Sequential component evidence"): the mean
// time to a false rise on white noise and the mean delay on a step of known size are Siegmund's
// average run lengths; blocks, signs, clearing and bad options behave as documented.
#include "fdi/decision/block_cusum.hpp"

#include <gtest/gtest.h>

#include <random>

#include "fdi/common/error.hpp"

namespace fdi::decision {
namespace {

constexpr double kPeriod = 0.01;
constexpr int kPerBlock = 50;  // 0.5 s blocks of 0.01 s samples
constexpr double kSigmaRaw = 0.007;
const double kSigmaBlock = kSigmaRaw / std::sqrt(static_cast<double>(kPerBlock));

// Blocks from a fresh test to its first rise, white noise of mean shift·σ_B per sample.
int BlocksToRise(double shift, const BlockCusumOptions& o, std::mt19937* rng, int* sign) {
  std::normal_distribution<double> noise(shift * kSigmaBlock, kSigmaRaw);
  BlockCusum test(kSigmaBlock, o);
  int blocks = 0;
  for (long k = 0; k < 50'000'000L; ++k) {
    const auto r = test.Update(k * kPeriod, true, noise(*rng));
    if (!r.block_ended || r.block_empty) continue;
    ++blocks;
    if (r.change == BlockCusum::Change::kRaised) {
      *sign = test.sign();
      return blocks;
    }
  }
  return -1;
}

double MeanBlocksToRise(double shift, const BlockCusumOptions& o, int runs, int* positive) {
  std::mt19937 rng(7);
  double sum = 0.0;
  *positive = 0;
  for (int i = 0; i < runs; ++i) {
    int sign = 0;
    sum += BlocksToRise(shift, o, &rng, &sign);
    *positive += sign > 0;
  }
  return sum / runs;
}

TEST(BlockCusum, FalseRisesOnWhiteNoiseComeAtSiegmundsRate) {
  // k = 0.5, h = 2: one side every 39 blocks, either side every 19.5 (a rate measurable here).
  BlockCusumOptions o;
  o.reference = 0.5;
  o.threshold = 2.0;
  const double one_side = CusumAverageRunLength(0.0, o.reference, o.threshold);
  EXPECT_NEAR(one_side, 39.1, 0.1);
  int positive = 0;
  const double measured = MeanBlocksToRise(0.0, o, 3000, &positive);
  EXPECT_NEAR(measured, one_side / 2.0, 0.1 * one_side / 2.0);
  // Either side as often.
  EXPECT_NEAR(positive, 1500, 120);
}

TEST(BlockCusum, DelayOnAStepOfKnownSizeIsTheAverageRunLength) {
  // The defaults (k = 1, h = 5) on a 3 σ_B step: 2.96 blocks; on 8 σ_B: 1.06 (one block).
  const BlockCusumOptions o;
  for (double shift : {3.0, -3.0, 8.0}) {
    const double theory = CusumAverageRunLength(std::abs(shift), o.reference, o.threshold);
    int positive = 0;
    const double measured = MeanBlocksToRise(shift, o, 2000, &positive);
    EXPECT_NEAR(measured, theory, 0.1 * theory + 0.1) << "shift " << shift;
    EXPECT_EQ(positive, shift > 0 ? 2000 : 0) << "shift " << shift;
  }
  EXPECT_NEAR(CusumAverageRunLength(3.0, 1.0, 5.0), 2.96, 0.01);
  // In control, the defaults rise falsely once in 1.1·10⁵ blocks per side (7.8 h of 0.5 s
  // blocks for both sides).
  EXPECT_NEAR(CusumAverageRunLength(0.0, 1.0, 5.0), 1.13e5, 0.01e5);
}

TEST(BlockCusum, ClearsOnceTheShiftIsGoneAndIgnoresEmptyBlocks) {
  const BlockCusumOptions o;  // cap 2h = 10: cleared within 10 blocks of a shift's end
  BlockCusum test(kSigmaBlock, o);
  int rise_block = -1, clear_block = -1, empty = 0, block = 0;
  for (int k = 0; k < 60 * kPerBlock; ++k) {
    const double t = k * kPeriod;
    // 10 blocks of a −20 σ_B shift from block 10, then 5 blocks without any valid sample.
    const int b = k / kPerBlock;
    const bool valid = !(b >= 30 && b < 35);
    const double x = b >= 10 && b < 20 ? -20.0 * kSigmaBlock : 0.0;
    const auto r = test.Update(t, valid, x);
    if (!r.block_ended) continue;
    ++block;
    empty += r.block_empty;
    if (r.change == BlockCusum::Change::kRaised) rise_block = block;
    if (r.change == BlockCusum::Change::kCleared) clear_block = block;
  }
  EXPECT_EQ(rise_block, 11);  // the first block of the shift ends at block 11
  EXPECT_FALSE(test.active());
  EXPECT_EQ(clear_block, 20 + 10);
  EXPECT_EQ(empty, 5);
}

TEST(BlockCusum, RefusesOptionsOutsideTheirRange) {
  EXPECT_THROW(BlockCusum(0.0, {}), InvalidArgument);
  BlockCusumOptions o;
  o.threshold = 0.0;
  EXPECT_THROW(BlockCusum(1.0, o), InvalidArgument);
}

}  // namespace
}  // namespace fdi::decision
