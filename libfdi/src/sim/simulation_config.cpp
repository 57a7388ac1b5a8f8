#include "fdi/sim/simulation_config.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "fdi/common/error.hpp"

namespace fdi::sim {
namespace {

[[noreturn]] void Fail(const std::string& field, const std::string& rule, double value) {
  std::ostringstream os;
  os << "must be " << rule << " (got " << value << ")";
  throw FieldError(field, os.str());
}

void RequireNonNegative(const std::string& field, double v) {
  if (!std::isfinite(v) || v < 0.0) Fail(field, "non-negative and finite", v);
}

void RequirePositive(const std::string& field, double v) {
  if (!std::isfinite(v) || v <= 0.0) Fail(field, "positive and finite", v);
}

}  // namespace

double NoiseParams::GpsPositionSigma_m() const {
  return gps_speed_m_s / (gps_rate_hz * std::sqrt(2.0));
}

void NoiseParams::Validate() const {
  RequireNonNegative("noise.ir_m", ir_m);
  RequireNonNegative("noise.wheel_rad_s", wheel_rad_s);
  RequireNonNegative("noise.gyro_rad_s", gyro_rad_s);
  RequireNonNegative("noise.accel_m_s2", accel_m_s2);
  RequireNonNegative("noise.roadside_m", roadside_m);
  RequireNonNegative("noise.gps_speed_m_s", gps_speed_m_s);
  RequirePositive("noise.gps_rate_hz", gps_rate_hz);
}

int SimulationConfig::substeps() const {
  return std::max(1, static_cast<int>(std::ceil(period_s / 1e-3 - 1e-9)));
}

std::int64_t SimulationConfig::ticks() const {
  const double ratio = std::round(duration_s / period_s);
  // llround of a ratio beyond 64 bits (or NaN) is undefined: saturate instead.
  if (!(ratio >= 0.0)) return 0;
  if (ratio >= 9.2e18) return std::numeric_limits<std::int64_t>::max();
  return static_cast<std::int64_t>(ratio);
}

void SimulationConfig::Validate() const {
  platoon.Validate();
  const int n = platoon.vehicles();
  RequirePositive("period_s", period_s);
  if (period_s < kMinPeriodS || period_s > kMaxPeriodS) {
    Fail("period_s", "within [0.0001, 1] s", period_s);
  }
  RequirePositive("duration_s", duration_s);
  if (duration_s < period_s) Fail("duration_s", "at least one period", duration_s);
  if (duration_s / period_s > kMaxTicks) {
    std::ostringstream rule;
    rule << "at most 1e9 ticks of period_s (duration_s / period_s ≤ 1e9: " << kMaxTicks * period_s
         << " s at period_s " << period_s << ")";
    Fail("duration_s", rule.str(), duration_s);
  }
  noise.Validate();
  if (noise.gps_rate_hz * period_s > 1.0 + 1e-9) {
    Fail("noise.gps_rate_hz", "at most 1/period_s", noise.gps_rate_hz);
  }
  for (size_t i = 0; i < leader_profile.size(); ++i) {
    const SpeedProfileSegment& s = leader_profile[i];
    const std::string f = "leader.profile[" + std::to_string(i) + "]";
    RequireNonNegative(f + ".start_s", s.start_s);
    if (!std::isfinite(s.magnitude)) Fail(f + ".magnitude", "finite", s.magnitude);
    if (s.kind != SpeedProfileSegment::Kind::kStep)
      RequirePositive(f + ".duration_s", s.duration_s);
    if (s.kind == SpeedProfileSegment::Kind::kSinusoid)
      RequirePositive(f + ".period_s", s.period_s);
  }
  for (size_t i = 0; i < road.size(); ++i) {
    const std::string f = "road[" + std::to_string(i) + "]";
    RequireNonNegative(f + ".start_m", road[i].start_m);
    RequirePositive(f + ".length_m", road[i].length_m);
    if (!std::isfinite(road[i].curvature_1_m)) Fail(f + ".curvature_1_m", "finite", 0.0);
  }
  for (size_t i = 0; i < faults.size(); ++i) {
    const FaultSpec& fs = faults[i];
    const std::string f = "faults[" + std::to_string(i) + "]";
    if (fs.vehicle < 0 || fs.vehicle >= n) {
      Fail(f + ".vehicle", "a vehicle of the platoon, 0.." + std::to_string(n - 1), fs.vehicle);
    }
    if (fs.component == Component::kIrFront && fs.vehicle == 0) {
      throw FieldError(f + ".component",
                       "is ir_front, but the leader (vehicle 0) has no front IR sensor");
    }
    if (fs.component == Component::kIrRear && fs.vehicle == n - 1) {
      throw FieldError(f + ".component", "is ir_rear, but the last vehicle (" +
                                             std::to_string(n - 1) + ") has no rear IR sensor");
    }
    if (NeedsValue(fs.kind) && !fs.value) {
      throw FieldError(f + ".value",
                       "is required for a " + std::string(FaultKindName(fs.kind)) + " fault");
    }
    if (fs.value && !std::isfinite(*fs.value)) Fail(f + ".value", "finite", *fs.value);
    if (fs.kind == FaultKind::kNoise) RequireNonNegative(f + ".value", *fs.value);
    RequireNonNegative(f + ".start_s", fs.start_s);
    if (!(fs.end_s > fs.start_s)) Fail(f + ".end_s", "after start_s", fs.end_s);
  }
  if (!initial_gap_error_m.empty() && static_cast<int>(initial_gap_error_m.size()) != n - 1) {
    Fail("initial.gap_error_m", "one entry per spacing (" + std::to_string(n - 1) + "), count",
         static_cast<double>(initial_gap_error_m.size()));
  }
  if (!initial_speed_error_m_s.empty() && static_cast<int>(initial_speed_error_m_s.size()) != n) {
    Fail("initial.speed_error_m_s", "one entry per vehicle (" + std::to_string(n) + "), count",
         static_cast<double>(initial_speed_error_m_s.size()));
  }
  for (double e : initial_gap_error_m) {
    if (!std::isfinite(e)) Fail("initial.gap_error_m", "finite", e);
  }
  for (double e : initial_speed_error_m_s) {
    if (!std::isfinite(e)) Fail("initial.speed_error_m_s", "finite", e);
  }
}

std::vector<LongitudinalState> InitialStates(const SimulationConfig& config) {
  const int n = config.platoon.vehicles();
  const double v0 = config.Reference().SpeedAt(0.0);
  const double d_star = config.platoon.DesiredGap(v0);
  std::vector<LongitudinalState> states(n);
  for (int i = 0; i < n; ++i) {
    states[i].speed_m_s =
        v0 + (config.initial_speed_error_m_s.empty() ? 0.0 : config.initial_speed_error_m_s[i]);
    if (i > 0) {
      const double gap =
          d_star + (config.initial_gap_error_m.empty() ? 0.0 : config.initial_gap_error_m[i - 1]);
      states[i].position_m = states[i - 1].position_m - gap - config.platoon.length_m[i];
    }
  }
  return states;
}

}  // namespace fdi::sim
