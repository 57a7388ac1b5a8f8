#pragma once

#include <array>

#include "fdi/decision/block_cusum.hpp"
#include "fdi/decision/candidate_likelihood.hpp"
#include "fdi/decision/residual_evaluator.hpp"
#include "fdi/model/platoon_params.hpp"
#include "fdi/residual/component_table.hpp"
#include "fdi/scenario/fdi_params.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/sim/simulation_config.hpp"

namespace fdi::pipeline {

/// The options of each component residual's sequential test (decision::BlockCusum), indexed
/// like residual::ComponentResidual: k = 1, h = 5 for all; blocks of 0.5 s, R5's of 1 s (ten
/// fixes: its block means are 2× less noisy than over five, DESIGN §6).
using SequentialOptions =
    std::array<decision::BlockCusumOptions, residual::kComponentResidualCount>;
SequentialOptions DefaultSequentialOptions();

/// σ_B of each component residual's block means over its test's block_s (decision::BlockCusum),
/// indexed like residual::ComponentResidual, from the sensors' noise (DESIGN §6, "Sequential
/// component evidence"); N = block_s / period samples and F = block_s · rate fixes per block:
///   R1, R6  √(σ_IR² + σ_roadside²) / √N
///   R2      √(2σ_ω² + (d/r)² σ_gyro²) / √N
///   R3, R4  √(2(r²σ_ω² + (d/2)² σ_gyro²) / N + σ_a² T W)   (∫a over W hardly averages out)
///   R5      √((σ_GPS / F)² + r²σ_ω² / (2N))                 (fix differences telescope)
/// each × 1.3, the margin the manoeuvres need over white noise (measured in
/// tests/pipeline/sequential_evidence_test.cpp).
std::array<double, residual::kComponentResidualCount> SequentialSigmas(
    const sim::NoiseParams& noise, const model::PlatoonParams& platoon, double period_s,
    double increment_window_s, const SequentialOptions& tests);

/// The noise of the likelihood test's evidence channels (decision::EvidenceNoise, DESIGN §6
/// "Telling the open candidates apart") on blocks of B = 0.5 s: σ of R1, R2, R6 over B and of R5
/// over 2B as SequentialSigmas gives them (with the N samples and 2B·rate fixes they average),
/// and the covariance of S = (R3 + R4)/2's block means,
/// N = B/T samples each (× 1.3², SequentialSigmas' margin):
///   Cov(S_b, S_{b+k}) = σ_a² T · (1/N²) Σ_{i,j} max(0, W − |kB + (j − i)T|)   (∫a over W)
///                       + r²σ_ω²/N at k = 0,  − r²σ_ω²/(2N) at k = W/B       (v̂(t) − v̂(t−W))
decision::EvidenceNoise EvidenceNoiseFor(const sim::NoiseParams& noise,
                                         const model::PlatoonParams& platoon, double period_s,
                                         double increment_window_s);

/// Everything the FDI pipeline needs besides the frames. Defaults: a DESIGN §7 platoon of 3,
/// T = 0.01 s, the FdiParams defaults (DESIGN §7), the adaptive threshold, and the policy
/// numbers below.
struct PipelineOptions {
  model::PlatoonParams platoon;
  double period_s = 0.01;
  scenario::FdiParams fdi;
  decision::DetectorKind detector = decision::DetectorKind::kAdaptive;
  /// Multiplies the system-level detector's decision threshold — the adaptive threshold's θ and
  /// ε (TA scales with both), the fixed θ, CUSUM's h, GLR's h, the lag-compensated θ and ε_τ —
  /// and nothing else: the knob an ROC sweeps (`fdi evaluate --campaign`, threshold_scales).
  /// 1: the parameters as given.
  double threshold_scale = 1.0;
  double gps_rate_hz = 10.0;  ///< Fix rate: R5 counts its confirmation in fixes.
  /// After a refused roadside spacing or accelerometer reading, the system residuals that use
  /// it make no decision for this long [s].
  double input_hold_s = 1.0;
  /// Raise a component flag after |R̄| stays above its threshold this long [s].
  double component_confirm_s = 0.2;
  /// Clear a component flag once |R̄| stays below this fraction of its threshold as long
  /// (hysteresis, as the system level's DetectorOptions::clear_fraction).
  double component_clear_fraction = 0.8;
  /// A component-only signature must hold this long before it is diagnosed [s].
  double component_settle_s = 1.0;
  /// A sensor whose readings are all refused this long, while its vehicle's other sensors give
  /// valid ones, is diagnosed faulty (decision::DataFaultDiagnoser) [s].
  double data_fault_s = 1.0;
  /// The GLR learns the residuals' noise from here to the end of the warm-up: the bank's start
  /// transient has decayed below 1 % by then (ln(100)/2 s for λ = −2 s⁻¹, DESIGN §4) [s].
  double noise_estimation_start_s = 2.5;
  /// The sequential test on every component residual (DESIGN §6, "Sequential component
  /// evidence"): per residual, blocks, k and h.
  SequentialOptions sequential = DefaultSequentialOptions();
  /// Its σ_B per residual; OptionsFor sets them from the scenario's noise (SequentialSigmas).
  std::array<double, residual::kComponentResidualCount> sequential_sigma = SequentialSigmas(
      sim::NoiseParams{}, model::PlatoonParams{}, 0.01, 2.0, DefaultSequentialOptions());
  /// The likelihood test's noise model; OptionsFor sets it from the scenario's noise
  /// (EvidenceNoiseFor).
  decision::EvidenceNoise evidence_noise =
      EvidenceNoiseFor(sim::NoiseParams{}, model::PlatoonParams{}, 0.01, 2.0);
  /// A sensor is excluded on the residual shift its implied fault would give × this
  /// (decision::SensorExclusion's size_margin).
  double exclusion_margin = 0.5;
};

/// The options of a scenario: its platoon, period, fix rate and `fdi:` section.
PipelineOptions OptionsFor(const scenario::Scenario& s,
                           decision::DetectorKind detector = decision::DetectorKind::kAdaptive);
/// The same from a simulation config and detector parameters (defaults: DESIGN §7).
PipelineOptions OptionsFor(const sim::SimulationConfig& sim, const scenario::FdiParams& fdi = {},
                           decision::DetectorKind detector = decision::DetectorKind::kAdaptive);

/// How long after a fault's onset the slowest component residual has confirmed a flag, for a
/// fault whose raw residual is at least 1.6 times its threshold: one time constant of its
/// low-pass (63 % of a step) plus its confirmation, and for R5 one fix period before the
/// first faulty fix arrives. With DESIGN §7's parameters R5 decides it: 1.0 s + 0.2 s + 0.1 s
/// = 1.3 s (R1–R4, R6: 0.5 s + 0.2 s). A system alarm comes after the onset, so this long
/// after the alarm every component flag of the fault has been seen: it is the isolator's
/// decision wait (decision::IsolatorOptions::decision_wait_s) [s].
double ComponentResponseBound(const PipelineOptions& o);

}  // namespace fdi::pipeline
