#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fdi/common/state_archive.hpp"
#include "fdi/decision/persistence_check.hpp"
#include "fdi/decision/sliding_max.hpp"
#include "fdi/geometric/residual_generator_design.hpp"
#include "fdi/residual/low_pass_filter.hpp"

namespace fdi::decision {

/// How a system-level residual is turned into alarms.
enum class DetectorKind {
  kAdaptive,  ///< |r̄| against TA(k) = θ + ε·max_{N_W} Σ_{i∈I} |y_i| (DESIGN §6, eq. 49–52).
  kFixed,     ///< |r̄| against θ alone.
  kCusum,     ///< Two-sided CUSUM of the raw residual: g± = max(0, g± ± r − ν) against h.
  kGlr,       ///< GLR for a change of mean of the raw residual (known σ) over a sliding window.
  /// |r̄ᶜ|, the residual with the engine lags' term removed, against
  /// TC(k) = θ + ε_τ·max_{N_W} Σ_{i∈I} |LPF(τ_i Δ(c M ξ_i)/T)| (DESIGN §6).
  kLagCompensated,
};

/// Every detector, in the order they are listed and compared.
inline constexpr DetectorKind kDetectorKinds[] = {DetectorKind::kAdaptive, DetectorKind::kFixed,
                                                  DetectorKind::kCusum, DetectorKind::kGlr,
                                                  DetectorKind::kLagCompensated};

/// The detector's name (what the command line and the campaign files call it).
std::string_view ToString(DetectorKind k);
/// The detector of that name; std::nullopt if none has it.
std::optional<DetectorKind> ParseDetectorKind(std::string_view name);
/// The names of kDetectorKinds, in its order (for option checks).
std::vector<std::string> DetectorNames();
/// The names as a sentence, for messages: "adaptive, fixed, cusum, glr or lag_compensated".
std::string DetectorNameList();

/// Parameters of SystemResidualEvaluator. Defaults: DESIGN §7 for the adaptive and fixed
/// thresholds; the CUSUM and GLR defaults were tuned on scenario A (docs/EVALUATION.md).
struct DetectorOptions {
  DetectorKind kind = DetectorKind::kAdaptive;
  double period_s = 0.01;
  double filter_s = 0.5;           ///< Low-pass τ of r̄ [s].
  double theta = 0.012;            ///< θ [m/s].
  double epsilon = 0.6;            ///< ε.
  double window_s = 3.0;           ///< N_W·T of the max-hold [s].
  int confirm_samples = 20;        ///< N_c: consecutive samples above the threshold to raise.
  double clear_fraction = 0.8;     ///< Clear below this fraction of the threshold, N_c samples.
  double input_gain_floor = 1e-8;  ///< i ∈ I_j when |c M (I − F)⁻¹ QΓ_O e_i| exceeds it.
  double cusum_drift = 0.006;      ///< ν [m/s], half the smallest change of interest θ.
  double cusum_threshold = 0.5;    ///< h [m/s · samples].
  double glr_window_s = 1.0;       ///< Longest change age considered [s].
  double glr_threshold = 40.0;     ///< h on the log-likelihood ratio.
  double glr_sigma = 0.0;          ///< σ of the raw residual; 0: estimated before warm-up ends.
  /// τ_i [s] of every input i (the engine lags of model::PlatoonParams), for kLagCompensated.
  std::vector<double> engine_tau_s;
  double lag_uncertainty = 0.3;  ///< ε_τ: the relative error of every τ_i that TC covers.
};

/// Evaluates one channel of the system-level bank sample by sample. Step() allocates nothing.
class SystemResidualEvaluator {
 public:
  struct Output {
    double filtered = 0.0;  ///< r̄ (kLagCompensated: r̄ᶜ, the lag-compensated one)
    double statistic = 0.0;  ///< What is compared: |r̄| (adaptive, fixed), g (CUSUM), GLR, |r̄ᶜ|.
    double threshold = 0.0;  ///< TA(k), θ, h or TC(k).
    bool alarm = false;
    PersistenceCheck::Transition transition = PersistenceCheck::Transition::kNone;
    template <class Archive>
    void SerializeState(Archive& ar) {
      ar(filtered, statistic, threshold, alarm, transition);
    }
  };

  /// @param channel a feasible channel of a discrete design (F, M, c, Q_Gamma_O are used).
  /// @throws fdi::InvalidArgument for kLagCompensated without a finite τ_i > 0 for every input.
  SystemResidualEvaluator(const geometric::ChannelDesign& channel, const DetectorOptions& options);

  /// @param r the raw residual r_j,k.  @param O the measured accelerations (m entries).
  /// @param decide false during warm-up or while an input is refused: statistics keep
  ///        running but no alarm is raised or cleared.
  /// @param estimate_noise true while the GLR may learn σ (fault-free start).
  const Output& Step(double r, const Eigen::VectorXd& O, bool decide, bool estimate_noise);

  /// The inputs I_j whose uncertainty reaches this residual.
  const std::vector<int>& inputs() const { return inputs_; }
  const Output& output() const { return out_; }

  /// The mutable state for pipeline::SavePipelineState: the filters, the thresholds' and the
  /// detectors' statistics (the options, the inputs I_j, F, cM, the input columns, the engine
  /// lags and every length come from the constructor).
  template <class Archive>
  void SerializeState(Archive& ar) {
    const auto ring = static_cast<long long>(glr_ring_.size());
    ar(out_, filter_, persistence_, xi_, xi_next_, y_filters_, window_max_, response_,
       response_before_, lag_filters_, lag_window_max_, compensated_filter_, lag_bound_, g_plus_,
       g_minus_, glr_ring_, state::InRange(glr_head_, 0, ring - 1, "GLR ring head"),
       state::InRange(glr_filled_, 0, ring, "GLR ring fill"), noise_sum2_,
       state::Count(noise_count_, "GLR noise count"));
  }

 private:
  double AdaptiveThreshold(const Eigen::VectorXd& O);
  /// Σ_i τ_i Δ(c M ξ_i)/T, the engine lags' term of r_k; updates the filters of TC.
  double LagTerm();
  double Glr(double r);

  DetectorOptions o_;
  Output out_;
  residual::LowPassFilter filter_;
  PersistenceCheck persistence_;
  // Adaptive threshold: one ξ_i per input i ∈ I_j, with its filter.
  std::vector<int> inputs_;
  Eigen::MatrixXd F_;
  Eigen::RowVectorXd cM_;
  Eigen::MatrixXd b_;  // q × |I|, columns QΓ_O e_i
  Eigen::MatrixXd xi_, xi_next_;
  std::vector<residual::LowPassFilter> y_filters_;
  SlidingMax window_max_;
  // Lag compensation: c M ξ_i now and one sample ago, τ_i, and TC's filters.
  Eigen::VectorXd response_, response_before_, lag_tau_;
  std::vector<residual::LowPassFilter> lag_filters_;
  SlidingMax lag_window_max_;
  residual::LowPassFilter compensated_filter_;
  double lag_bound_ = 0.0;  // ε_τ·max_{N_W} Σ_i |LPF(τ_i Δ(c M ξ_i)/T)|
  // CUSUM.
  double g_plus_ = 0.0, g_minus_ = 0.0;
  // GLR: ring of the last N raw residuals and the noise estimate.
  std::vector<double> glr_ring_;
  int glr_head_ = 0, glr_filled_ = 0;
  double noise_sum2_ = 0.0;
  long noise_count_ = 0;
};

}  // namespace fdi::decision
