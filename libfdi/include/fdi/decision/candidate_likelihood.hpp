#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "fdi/common/state_archive.hpp"
#include "fdi/residual/component_table.hpp"

namespace fdi::decision {

/// The evidence channels of the likelihood test (DESIGN §6, "Telling the open candidates
/// apart"): the component residuals' block means, R3 and R4 taken as their mean
/// S = (R3 + R4)/2. Their half-difference is not evidence: (R3 − R4)/2 = −(r/2)·(R2(t) −
/// R2(t−W)) sample by sample, whatever the fault (v̂_R − v̂_L = −r·R2 by the definitions of §5).
enum EvidenceChannel : int { kEvR1 = 0, kEvR2, kEvS, kEvR5, kEvR6, kEvidenceChannelCount };

/// How a monitored sensor's fault signal u moves the evidence channels (DESIGN §5's
/// residuals): u is read from its `anchor` channel (μ_anchor = u), and channel c then has mean
/// per_anchor[c]·u, for S per_anchor[S]·(u(t) − u(t−W)) (R3/R4 compare a wheel speed's change
/// over W). Channels with per_anchor 0 have mean 0.
struct SensorEvidenceModel {
  sim::Component sensor;
  EvidenceChannel anchor;
  std::array<double, kEvidenceChannelCount> per_anchor{};
};

/// The models of the seven monitored sensors (kMonitoredSensorTable order), for wheel radius
/// r. With u the speed error of the faulty wheel (encoders, Δω), the gyro's bias,
/// the accelerometer's, the GPS speed error, an IR's bias:
///   right encoder  R2 = −u, S = (r/2)·Δ_W u, R5 = −(r/2)·u   → S = −(r/2)·Δ_W R2, R5 = (r/2)·R2
///   left encoder   R2 = +u, S = (r/2)·Δ_W u, R5 = −(r/2)·u   → S = +(r/2)·Δ_W R2, R5 = −(r/2)·R2
///   gyro           R2 = (d/r)·u, R3 = −R4 = −(d/2)·Δ_W u     → S = 0, R5 = 0
///   accelerometer  S = −∫_W u;  GPS R5 = u;  front / rear IR R1 / R6 = u   → nothing else.
std::array<SensorEvidenceModel, residual::kMonitoredSensorCount> SensorEvidenceModels(
    double wheel_radius_m);

/// The noise of the evidence channels' block means (fault-free, white sensor noise; DESIGN §6).
struct EvidenceNoise {
  double block_s = 0.5;      ///< B: the block grid ⌊t/B⌋ of every channel.
  int increment_blocks = 4;  ///< W/B.
  /// σ of a block mean of R1, R2, R6 over B, and of R5 over 2B (its blocks are pairs).
  std::array<double, kEvidenceChannelCount> sigma{};
  /// The samples such a block mean averages (R5: the fixes of 2B); one with fewer (frames lost
  /// on the way) has its variance scaled by samples / count. 0: no scaling.
  std::array<double, kEvidenceChannelCount> samples{};
  /// Cov(S_b, S_{b+k}) for k = 0, 1, …: ∫a over W is shared by the blocks it overlaps
  /// (pipeline::EvidenceNoiseFor gives it); 0 beyond the last entry.
  std::vector<double> increment_covariance;
};

/// What CandidateLikelihood::Decide concluded.
struct LikelihoodDecision {
  std::optional<sim::Component> chosen;             ///< The candidate the evidence names, if any.
  sim::Component best = sim::Component::kActuator;  ///< The best fit (chosen or not).
  sim::Component runner_up = sim::Component::kActuator;
  double log_ratio = 0.0;  ///< ln Λ of the best against the runner-up: (Q_runner − Q_best)/2.
  double fit = 0.0;        ///< Q of the best: its standardised squared misfit.
  int terms = 0;           ///< The number of block means in that Q.
};

/// The generalised likelihood ratio between the sensors a partial signature leaves open
/// (DESIGN §6, "Telling the open candidates apart"). Every valid raw sample of every residual
/// of every vehicle is averaged over blocks of B on one time grid. For candidate c its fault
/// signal u_b is read block by block from its anchor channel, and
///
///   Q_c = Σ_{channels ≠ anchor} (x − μ_c(u))ᵀ Σ⁻¹ (x − μ_c(u))
///
/// over the blocks since `from_s` (Σ diagonal but for S, whose blocks share ∫a), for
/// candidates of one anchor (R2: the encoders and the gyro; with u free in every block, misfits of
/// different anchors are not comparable, and such a set is not weighed). The test names
/// candidate a when ln Λ_ac = (Q_c − Q_a)/2 ≥ ln(1/α) against every other open c — for simple
/// hypotheses, the wrong one is named at any look with probability at most α (Ville's
/// inequality on the likelihood ratio) — and Q_a itself is a plausible χ² of its terms (below
/// its 1 − α quantile): a fault of none of the candidates fits none of them.
class CandidateLikelihood {
 public:
  CandidateLikelihood() = default;
  /// @param alpha the error bound α above (10⁻³: ln(1/α) = 6.9).
  /// @throws fdi::InvalidArgument for a non-positive σ, block or W, or α outside (0, 1).
  CandidateLikelihood(int vehicles, double wheel_radius_m, EvidenceNoise noise,
                      double alpha = 1e-3);

  /// A valid raw sample of residual r of `vehicle` at frame time t_s.
  void OnSample(int vehicle, int r, double t_s, double raw);
  /// The test over the blocks of `vehicle` that ended in [from_s, now_s) (at most the last
  /// kHistoryBlocks), among `candidates` (monitored sensors). Nothing is chosen with fewer
  /// than two candidates, or candidates of different anchors.
  LikelihoodDecision Decide(int vehicle, const std::vector<sim::Component>& candidates,
                            double from_s, double now_s) const;
  /// The index of the block that holds t_s.
  long BlockOf(double t_s) const;
  bool enabled() const { return !history_.empty(); }

  /// The mutable state for pipeline::SavePipelineState: the block means held (the models, the
  /// noise, α and the vehicle count come from the constructor).
  template <class Archive>
  void SerializeState(Archive& ar) {
    ar(history_, last_t_s_, last_index_);
  }

  static constexpr int kHistoryBlocks = 64;
  static_assert((kHistoryBlocks & (kHistoryBlocks - 1)) == 0, "a ring indexed by a mask");

 private:
  struct Block {
    long index = -1;  // ⌊t/B⌋; −1: unused
    std::array<double, residual::kComponentResidualCount> sum{};
    std::array<int, residual::kComponentResidualCount> count{};
    template <class Archive>
    void SerializeState(Archive& ar) {
      ar(index, sum);
      for (int& c : count) ar(state::Count(c, "likelihood block count"));
    }
  };
  /// The block of `vehicle` with this index, if it is still held and has samples of r.
  std::optional<double> MeanOf(int vehicle, long index, int r) const;
  /// The block mean of channel c (S: the mean of R3's and R4's; R5: over the pair starting at
  /// an even index), if every residual it needs has samples.
  std::optional<double> ChannelMean(int vehicle, long index, int c) const;
  /// How much larger than σ² the variance of channel c's block mean is for the samples it has
  /// (EvidenceNoise::samples / count, at least 1; S: 1, its ∫a does not average out).
  double VarianceScale(int vehicle, long index, int c) const;
  /// Q of candidate `m` over the blocks [first, last] and its number of terms.
  std::pair<double, int> Misfit(int vehicle, const SensorEvidenceModel& m, long first,
                                long last) const;

  std::array<SensorEvidenceModel, residual::kMonitoredSensorCount> models_{};
  EvidenceNoise noise_;
  double log_threshold_ = 6.907755;
  double alpha_ = 1e-3;
  static size_t Slot(long index) { return static_cast<size_t>(index & (kHistoryBlocks - 1)); }

  std::vector<std::vector<Block>> history_;  // per vehicle, a ring of kHistoryBlocks
  double last_t_s_ = NAN;                    // the last sample's frame time, and its block
  long last_index_ = -1;
};

/// The p-quantile of a χ² with k degrees of freedom (Wilson–Hilferty: k(1 − 2/(9k) +
/// z_p √(2/(9k)))³, z_p the standard normal quantile).
double ChiSquareQuantile(int k, double p);

}  // namespace fdi::decision
