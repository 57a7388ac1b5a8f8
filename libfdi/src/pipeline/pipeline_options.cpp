#include "fdi/pipeline/pipeline_options.hpp"

#include <algorithm>
#include <cmath>

namespace fdi::pipeline {

namespace {
// What the manoeuvres add to white noise on the block means (σ × 1.3; measured in
// tests/pipeline/sequential_evidence_test.cpp).
constexpr double kManoeuvreMargin = 1.3;
}  // namespace

SequentialOptions DefaultSequentialOptions() {
  SequentialOptions o;
  o[residual::kR5Gps].block_s = 1.0;
  return o;
}

std::array<double, residual::kComponentResidualCount> SequentialSigmas(
    const sim::NoiseParams& n, const model::PlatoonParams& p, double period_s,
    double increment_window_s, const SequentialOptions& tests) {
  const double r = p.wheel_radius_m, d = p.wheelbase_m;
  auto sq = [](double x) { return x * x; };
  auto samples = [&](int k) { return std::max(1.0, tests[k].block_s / period_s); };
  std::array<double, residual::kComponentResidualCount> s{};
  s[residual::kR1IrFront] =
      std::sqrt((sq(n.ir_m) + sq(n.roadside_m)) / samples(residual::kR1IrFront));
  s[residual::kR6IrRear] =
      std::sqrt((sq(n.ir_m) + sq(n.roadside_m)) / samples(residual::kR6IrRear));
  s[residual::kR2WheelGyro] = std::sqrt((2.0 * sq(n.wheel_rad_s) + sq(d / r) * sq(n.gyro_rad_s)) /
                                        samples(residual::kR2WheelGyro));
  for (int k : {residual::kR3RightIncrement, residual::kR4LeftIncrement}) {
    s[k] = std::sqrt(2.0 * (sq(r * n.wheel_rad_s) + sq(d / 2.0) * sq(n.gyro_rad_s)) / samples(k) +
                     sq(n.accel_m_s2) * period_s * increment_window_s);
  }
  const double fixes = std::max(1.0, tests[residual::kR5Gps].block_s * n.gps_rate_hz);
  s[residual::kR5Gps] = std::sqrt(sq(n.gps_speed_m_s / fixes) +
                                  sq(r * n.wheel_rad_s) / (2.0 * samples(residual::kR5Gps)));
  for (double& x : s) x *= kManoeuvreMargin;
  return s;
}

decision::EvidenceNoise EvidenceNoiseFor(const sim::NoiseParams& n, const model::PlatoonParams& p,
                                         double period_s, double increment_window_s) {
  decision::EvidenceNoise out;
  const double B = out.block_s, T = period_s, W = increment_window_s;
  out.increment_blocks = std::max(1, static_cast<int>(std::lround(W / B)));
  SequentialOptions blocks = DefaultSequentialOptions();
  for (auto& b : blocks) b.block_s = B;
  blocks[residual::kR5Gps].block_s = 2.0 * B;
  const auto sigma = SequentialSigmas(n, p, period_s, increment_window_s, blocks);
  out.sigma[decision::kEvR1] = sigma[residual::kR1IrFront];
  out.sigma[decision::kEvR2] = sigma[residual::kR2WheelGyro];
  out.sigma[decision::kEvR5] = sigma[residual::kR5Gps];
  out.sigma[decision::kEvR6] = sigma[residual::kR6IrRear];
  const int N = std::max(1, static_cast<int>(std::lround(B / T)));
  for (int c : {decision::kEvR1, decision::kEvR2, decision::kEvR6}) out.samples[c] = N;
  out.samples[decision::kEvR5] = std::max(1.0, std::round(2.0 * B * n.gps_rate_hz));
  const int lags = out.increment_blocks + 2;  // ∫a windows of blocks further apart do not meet
  const double wheel = p.wheel_radius_m * p.wheel_radius_m * n.wheel_rad_s * n.wheel_rad_s / N;
  out.increment_covariance.assign(lags, 0.0);
  for (int k = 0; k < lags; ++k) {
    double overlap = 0.0;
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j < N; ++j) overlap += std::max(0.0, W - std::abs(k * B + (j - i) * T));
    }
    double c = n.accel_m_s2 * n.accel_m_s2 * T * overlap / (static_cast<double>(N) * N);
    if (k == 0) c += wheel;
    if (k == out.increment_blocks) c -= 0.5 * wheel;
    out.increment_covariance[k] = c * kManoeuvreMargin * kManoeuvreMargin;
  }
  return out;
}

PipelineOptions OptionsFor(const sim::SimulationConfig& sim, const scenario::FdiParams& fdi,
                           decision::DetectorKind detector) {
  PipelineOptions o;
  o.platoon = sim.platoon;
  o.period_s = sim.period_s;
  o.fdi = fdi;
  o.detector = detector;
  o.gps_rate_hz = sim.noise.gps_rate_hz;
  o.sequential_sigma =
      SequentialSigmas(sim.noise, sim.platoon, sim.period_s, fdi.increment_window_s, o.sequential);
  o.evidence_noise = EvidenceNoiseFor(sim.noise, sim.platoon, sim.period_s, fdi.increment_window_s);
  return o;
}

PipelineOptions OptionsFor(const scenario::Scenario& s, decision::DetectorKind detector) {
  return OptionsFor(s.sim, s.fdi, detector);
}

double ComponentResponseBound(const PipelineOptions& o) {
  const double filtered = o.fdi.component_filter_s + o.component_confirm_s;
  const double gps = o.fdi.gps_filter_s + o.component_confirm_s + 1.0 / o.gps_rate_hz;
  return std::max(filtered, gps);
}

}  // namespace fdi::pipeline
