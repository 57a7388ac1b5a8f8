// CandidateLikelihood against the theory it cites (DESIGN §6, "Telling the open candidates
// apart"): on block means with the noise the test assumes, a 5 % right-encoder gain error (the
// size that left "undetermined (encoder_right, gyro)") is named within a few blocks, a gyro bias
// of the same R2 is named an encoder in at most α of the episodes at any look (Ville's bound), a
// fault that neither candidate explains is named neither; the sensor models agree with the
// signature table's directions.
#include "fdi/decision/candidate_likelihood.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "fdi/common/error.hpp"
#include "fdi/pipeline/pipeline_options.hpp"

namespace fdi::decision {
namespace {

using sim::Component;

constexpr double kRadius = 0.033;
constexpr double kB = 0.5;
constexpr int kOnset = 10;   // the fault's first block
constexpr int kBlocks = 40;  // an episode

// Block means of one vehicle's residuals: what each candidate predicts plus the noise the
// test assumes (S with its covariance, drawn through its Cholesky factor).
class Episode {
 public:
  explicit Episode(std::mt19937* rng)
      : noise_(pipeline::EvidenceNoiseFor(sim::NoiseParams{}, model::PlatoonParams{}, 0.01, 2.0)),
        rng_(rng) {
    noise_.samples.fill(0.0);  // one sample per block stands for the block's mean
    Eigen::MatrixXd cov(kBlocks, kBlocks);
    for (int i = 0; i < kBlocks; ++i) {
      for (int j = 0; j < kBlocks; ++j) {
        const auto lag = static_cast<size_t>(std::abs(i - j));
        cov(i, j) = lag < noise_.increment_covariance.size() ? noise_.increment_covariance[lag] : 0;
      }
    }
    chol_ = cov.llt().matrixL();
  }
  const EvidenceNoise& noise() const { return noise_; }

  // R2 steps to `r2` at kOnset; S moves by s_per_r2·ΔW R2, R5 by r5_per_r2·R2, R1 by r1.
  void Fill(CandidateLikelihood* test, double r2, double s_per_r2, double r5_per_r2,
            double r1 = 0.0) {
    std::normal_distribution<double> unit(0.0, 1.0);
    Eigen::VectorXd z(kBlocks);
    for (int b = 0; b < kBlocks; ++b) z(b) = unit(*rng_);
    const Eigen::VectorXd s_noise = chol_ * z;
    const int w = noise_.increment_blocks;
    auto level = [&](int b) { return b >= kOnset ? r2 : 0.0; };
    double r5 = 0.0;
    for (int b = 0; b < kBlocks; ++b) {
      const double t = b * kB + 0.1;
      const double s = s_per_r2 * (level(b) - level(b - w)) + s_noise(b);
      test->OnSample(0, residual::kR1IrFront, t,
                     (b >= kOnset ? r1 : 0.0) + noise_.sigma[kEvR1] * unit(*rng_));
      test->OnSample(0, residual::kR2WheelGyro, t, level(b) + noise_.sigma[kEvR2] * unit(*rng_));
      test->OnSample(0, residual::kR3RightIncrement, t, s + 0.003);  // (R3 − R4)/2 is no
      test->OnSample(0, residual::kR4LeftIncrement, t, s - 0.003);   // evidence
      if (b % 2 == 0) r5 = r5_per_r2 * level(b) + noise_.sigma[kEvR5] * unit(*rng_);
      test->OnSample(0, residual::kR5Gps, t, r5);
      test->OnSample(0, residual::kR6IrRear, t, noise_.sigma[kEvR6] * unit(*rng_));
    }
  }

 private:
  EvidenceNoise noise_;
  std::mt19937* rng_;
  Eigen::MatrixXd chol_;
};

// The first block after the onset at whose end `expected` is named (−1: never within the
// episode); `other` is set when anything else was named first.
int BlocksToName(const CandidateLikelihood& test, const std::vector<Component>& candidates,
                 Component expected, bool* other) {
  for (int b = kOnset; b < kBlocks; ++b) {
    const LikelihoodDecision d = test.Decide(0, candidates, 0.0, (b + 1) * kB);
    if (!d.chosen) continue;
    if (*d.chosen != expected) *other = true;
    return *d.chosen == expected ? b - kOnset + 1 : -1;
  }
  return -1;
}

const double kRightS = -kRadius / 2.0, kRightR5 = kRadius / 2.0;  // per unit of R2

TEST(CandidateLikelihood, AFivePercentRightEncoderGainIsNamedWithinFourBlocks) {
  // 5 % of the wheel's 6.06 rad/s at 0.2 m/s: R2 = 0.30 rad/s, S = −5 mm/s for W, R5 = +5 mm/s.
  // S's step at the onset stands ~5 σ above what its past predicts of it (the ∫a it shares with
  // the blocks before): ln Λ ≈ 14 after one block (measured with this seed: 442 of 500 named
  // after one block, 463 within four, 498 within the 30 blocks).
  std::mt19937 rng(3);
  Episode episode(&rng);
  int named = 0, ever = 0, wrong = 0, slowest = 0;
  for (int run = 0; run < 500; ++run) {
    CandidateLikelihood test(1, kRadius, episode.noise());
    episode.Fill(&test, 0.30, kRightS, kRightR5);
    bool other = false;
    const int blocks = BlocksToName(test, {Component::kEncoderRight, Component::kGyro},
                                    Component::kEncoderRight, &other);
    named += blocks > 0 && blocks <= 4;
    ever += blocks > 0;
    wrong += other;
    slowest = std::max(slowest, blocks);
  }
  EXPECT_GE(named, 450) << "slowest " << slowest << " blocks";
  EXPECT_GE(ever, 495);
  EXPECT_EQ(wrong, 0);
}

TEST(CandidateLikelihood, AGyroIsNamedAnEncoderInAtMostAlphaOfTheEpisodesAtAnyLook) {
  // The gyro bias of the same R2: R3 and R4 move by ∓5 mm/s, their mean S not, nor R5. Ville's
  // inequality bounds naming an encoder at any of the 30 looks by α = 10⁻³ per episode
  // (measured with this seed: 1 of 2000 named an encoder, 1997 the gyro).
  std::mt19937 rng(5);
  Episode episode(&rng);
  int encoder = 0, gyro = 0;
  constexpr int kRuns = 2000;
  for (int run = 0; run < kRuns; ++run) {
    CandidateLikelihood test(1, kRadius, episode.noise());
    episode.Fill(&test, 0.30, 0.0, 0.0);
    bool other = false;
    gyro +=
        BlocksToName(test, {Component::kEncoderRight, Component::kEncoderLeft, Component::kGyro},
                     Component::kGyro, &other) > 0;
    encoder += other;
  }
  EXPECT_LE(encoder, 6) << "gyro named in " << gyro;  // ≤ 2 at α; 6: Poisson's 99.5 % point
  EXPECT_GE(gyro, kRuns - 10);
}

TEST(CandidateLikelihood, AFaultNoCandidateExplainsIsNamedNeither) {
  // A right encoder's R2, S and R5, and beside them R1 shifted by 10 σ_B: R1 is no candidate's,
  // so it leaves their likelihood ratio as it was, but the best one's misfit is no χ² of its
  // terms.
  std::mt19937 rng(11);
  Episode episode(&rng);
  for (int run = 0; run < 50; ++run) {
    CandidateLikelihood test(1, kRadius, episode.noise());
    episode.Fill(&test, 0.30, kRightS, kRightR5, 10.0 * episode.noise().sigma[kEvR1]);
    for (int b = kOnset; b < kBlocks; ++b) {
      const LikelihoodDecision d =
          test.Decide(0, {Component::kEncoderRight, Component::kGyro}, 0.0, (b + 1) * kB);
      EXPECT_FALSE(d.chosen.has_value())
          << "block " << b << ": fit " << d.fit << " over " << d.terms;
    }
  }
}

TEST(CandidateLikelihood, CandidatesOfDifferentAnchorsAreNotWeighed) {
  // The right encoder reads u off R2's blocks, the GPS off R5's pairs: each explains its own
  // anchor exactly and leaves the other's noise in its misfit. Compared as they were, on noise
  // alone the encoder was named over the GPS in 165 of 200 episodes (its misfit holds half as
  // many R5 terms as the GPS's holds R2 terms). Such a set is not weighed; nor the two IRs.
  std::mt19937 rng(29);
  Episode episode(&rng);
  for (int run = 0; run < 50; ++run) {
    CandidateLikelihood test(1, kRadius, episode.noise());
    episode.Fill(&test, 0.30, kRightS, kRightR5, /*r1=*/0.004);
    for (int b = kOnset; b < kBlocks; ++b) {
      const double now = (b + 1) * kB;
      EXPECT_FALSE(test.Decide(0, {Component::kEncoderRight, Component::kGps}, 0.0, now).chosen);
      EXPECT_FALSE(test.Decide(0, {Component::kIrFront, Component::kIrRear}, 0.0, now).chosen);
    }
  }
}

TEST(CandidateLikelihood, FewerThanTwoCandidatesOrUnknownOnesNameNothing) {
  std::mt19937 rng(17);
  Episode episode(&rng);
  CandidateLikelihood test(1, kRadius, episode.noise());
  episode.Fill(&test, 0.30, kRightS, kRightR5);
  EXPECT_FALSE(test.Decide(0, {Component::kEncoderRight}, 0.0, kBlocks * kB).chosen);
  EXPECT_FALSE(
      test.Decide(0, {Component::kEncoderRight, Component::kActuator}, 0.0, kBlocks * kB).chosen);
  EXPECT_FALSE(test.Decide(3, {Component::kEncoderRight, Component::kGyro}, 0.0, kBlocks * kB)
                   .chosen);  // no such vehicle
  EXPECT_TRUE(
      test.Decide(0, {Component::kEncoderRight, Component::kGyro}, 0.0, kBlocks * kB).chosen);
}

TEST(CandidateLikelihood, BlocksWithFewerSamplesThanTheirSigmaAssumesWeighLess) {
  // The same block means, once as full blocks and once as blocks of one sample where σ assumes
  // 50 (R5: 10 fixes): R5's evidence for the encoder counts 1/10, R1, R2 and R6's 1/50.
  std::mt19937 rng(19);
  Episode episode(&rng);
  EvidenceNoise counted = episode.noise();
  counted.samples[kEvR1] = counted.samples[kEvR2] = counted.samples[kEvR6] = 50;
  counted.samples[kEvR5] = 10;
  CandidateLikelihood full(1, kRadius, episode.noise()), sparse(1, kRadius, counted);
  std::mt19937 same(23);
  Episode a(&same);
  a.Fill(&full, 0.30, kRightS, kRightR5);
  same.seed(23);
  Episode b(&same);
  b.Fill(&sparse, 0.30, kRightS, kRightR5);
  const std::vector<Component> open{Component::kEncoderRight, Component::kGyro};
  const LikelihoodDecision d_full = full.Decide(0, open, 0.0, kBlocks * kB);
  const LikelihoodDecision d_sparse = sparse.Decide(0, open, 0.0, kBlocks * kB);
  EXPECT_EQ(d_full.best, Component::kEncoderRight);
  EXPECT_EQ(d_sparse.best, Component::kEncoderRight);
  EXPECT_LT(d_sparse.log_ratio, d_full.log_ratio);
  EXPECT_LT(d_sparse.fit, d_full.fit);
}

TEST(CandidateLikelihood, TheSensorModelsAgreeWithTheSignatureTable) {
  // Every channel a model moves is in the sensor's signature, with the signs of its direction
  // relative to the anchor's (R3/R4 through S = (R3 + R4)/2).
  const auto models = SensorEvidenceModels(kRadius);
  auto residual_sign = [](const residual::MonitoredSensorInfo& row, int channel) {
    switch (channel) {
      case kEvR1:
        return static_cast<int>(row.direction[residual::kR1IrFront]);
      case kEvR2:
        return static_cast<int>(row.direction[residual::kR2WheelGyro]);
      case kEvS:
        return row.direction[residual::kR3RightIncrement] +
               row.direction[residual::kR4LeftIncrement];
      case kEvR5:
        return static_cast<int>(row.direction[residual::kR5Gps]);
      default:
        return static_cast<int>(row.direction[residual::kR6IrRear]);
    }
  };
  for (int k = 0; k < residual::kMonitoredSensorCount; ++k) {
    const auto& row = residual::kMonitoredSensorTable[k];
    const SensorEvidenceModel& m = models[k];
    EXPECT_EQ(m.sensor, row.component);
    EXPECT_NE(residual_sign(row, m.anchor), 0) << sim::ComponentName(m.sensor);
    for (int c = 0; c < kEvidenceChannelCount; ++c) {
      if (c == m.anchor || m.per_anchor[c] == 0.0) continue;
      const int expected = residual_sign(row, c) * residual_sign(row, m.anchor);
      EXPECT_EQ(m.per_anchor[c] > 0 ? 1 : -1, expected > 0 ? 1 : -1)
          << sim::ComponentName(m.sensor) << " channel " << c;
    }
  }
}

TEST(CandidateLikelihood, ChiSquareQuantilesAreWilsonHilferty) {
  EXPECT_NEAR(ChiSquareQuantile(10, 0.999), 29.588, 0.3);
  EXPECT_NEAR(ChiSquareQuantile(50, 0.999), 86.661, 0.5);
  EXPECT_NEAR(ChiSquareQuantile(40, 0.5), 39.335, 0.1);
}

TEST(CandidateLikelihood, BadOptionsAreRefused) {
  EvidenceNoise noise =
      pipeline::EvidenceNoiseFor(sim::NoiseParams{}, model::PlatoonParams{}, 0.01, 2.0);
  EXPECT_NO_THROW(CandidateLikelihood(2, kRadius, noise));
  EXPECT_THROW(CandidateLikelihood(2, kRadius, noise, 0.0), InvalidArgument);
  EXPECT_THROW(CandidateLikelihood(2, kRadius, noise, 1.5), InvalidArgument);
  EvidenceNoise no_sigma = noise;
  no_sigma.sigma[kEvR2] = 0.0;
  EXPECT_THROW(CandidateLikelihood(2, kRadius, no_sigma), InvalidArgument);
  EvidenceNoise no_covariance = noise;
  no_covariance.increment_covariance.clear();
  EXPECT_THROW(CandidateLikelihood(2, kRadius, no_covariance), InvalidArgument);
  EvidenceNoise no_block = noise;
  no_block.block_s = 0.0;
  EXPECT_THROW(CandidateLikelihood(2, kRadius, no_block), InvalidArgument);
}

}  // namespace
}  // namespace fdi::decision
