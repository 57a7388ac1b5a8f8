#include "fdi/residual/vehicle_component_residuals.hpp"

#include <algorithm>
#include <cmath>

namespace fdi::residual {
namespace {

constexpr int kFixRing = 64;
// Consecutive fixes further apart than this give no velocity, and a course baseline longer
// than course_baseline_s by more than this no course [s].
constexpr double kMaxFixGapS = 0.5;

}  // namespace

VehicleComponentResiduals::VehicleComponentResiduals(const ComponentResidualOptions& options,
                                                     bool has_front, bool has_rear)
    : o_(options),
      has_front_(has_front),
      has_rear_(has_rear),
      plane_(options.origin_lat_deg, options.origin_lon_deg),
      window_samples_(std::max(
          1, static_cast<int>(std::lround(options.increment_window_s / options.period_s)))),
      v_right_ring_(window_samples_ + 1, 0.0),
      v_left_ring_(window_samples_ + 1, 0.0),
      accel_ring_(window_samples_ + 1, 0.0),
      fix_ring_(kFixRing) {
  residuals_[kR1IrFront].present = has_front;
  residuals_[kR6IrRear].present = has_rear;
  for (int r : {kR2WheelGyro, kR3RightIncrement, kR4LeftIncrement, kR5Gps}) {
    residuals_[r].present = true;
  }
  for (int r = 0; r < kComponentResidualCount; ++r) {
    filters_[r] = LowPassFilter(r == kR5Gps ? o_.gps_filter_s : o_.filter_s, o_.period_s);
  }
  const int stuck = o_.stuck_samples;
  validators_[MonitoredSensorIndex(sim::Component::kIrFront)] =
      SensorValidator(0.0, o_.ir_max_m, stuck);
  validators_[MonitoredSensorIndex(sim::Component::kIrRear)] =
      SensorValidator(0.0, o_.ir_max_m, stuck);
  for (sim::Component c : {sim::Component::kEncoderLeft, sim::Component::kEncoderRight}) {
    validators_[MonitoredSensorIndex(c)] =
        SensorValidator(-o_.wheel_max_rad_s, o_.wheel_max_rad_s, stuck);
  }
  validators_[MonitoredSensorIndex(sim::Component::kGyro)] =
      SensorValidator(-o_.gyro_max_rad_s, o_.gyro_max_rad_s, stuck);
  validators_[MonitoredSensorIndex(sim::Component::kAccelerometer)] =
      SensorValidator(-o_.accel_max_m_s2, o_.accel_max_m_s2, stuck);
  gps_lat_validator_ = SensorValidator(-90.0, 90.0, o_.gps_stuck_fixes);
  gps_lon_validator_ = SensorValidator(-180.0, 180.0, o_.gps_stuck_fixes);
}

DataStatus VehicleComponentResiduals::data_status(sim::Component c) const {
  if (c == sim::Component::kGps) return gps_status_;
  if ((c == sim::Component::kIrFront && !has_front_) ||
      (c == sim::Component::kIrRear && !has_rear_)) {
    return DataStatus::kValid;
  }
  const int i = MonitoredSensorIndex(c);
  return i < 0 ? DataStatus::kValid : validators_[i].status();
}

void VehicleComponentResiduals::Step(const sim::SensorSample& s, double z_front, double z_rear) {
  for (Residual& r : residuals_) r.updated = false;
  auto valid = [&](sim::Component c, double x) {
    return validators_[MonitoredSensorIndex(c)].Check(x) == DataStatus::kValid;
  };
  auto update = [&](int r, double raw) {
    residuals_[r].raw = raw;
    residuals_[r].value = filters_[r].Update(raw);
    residuals_[r].updated = true;
  };

  // R1, R6: each IR range against the roadside spacing it should equal.
  if (has_front_ && valid(sim::Component::kIrFront, s.ir_front_m) && std::isfinite(z_front)) {
    update(kR1IrFront, s.ir_front_m - z_front);
  }
  if (has_rear_ && valid(sim::Component::kIrRear, s.ir_rear_m) && std::isfinite(z_rear)) {
    update(kR6IrRear, s.ir_rear_m - z_rear);
  }

  const bool left_ok = valid(sim::Component::kEncoderLeft, s.wheel_left_rad_s);
  const bool right_ok = valid(sim::Component::kEncoderRight, s.wheel_right_rad_s);
  const bool gyro_ok = valid(sim::Component::kGyro, s.gyro_rad_s);
  const bool accel_ok = valid(sim::Component::kAccelerometer, s.accel_m_s2);
  const double r = o_.wheel_radius_m, d = o_.wheelbase_m;

  // R2 (eq. 41): ω = r(ω_R − ω_L)/d, so ω_L − ω_R + (d/r)ω_gyro = 0 for healthy sensors.
  if (left_ok && right_ok && gyro_ok) {
    update(kR2WheelGyro, s.wheel_left_rad_s - s.wheel_right_rad_s + d / r * s.gyro_rad_s);
  }
  StepIncrements(s.wheel_left_rad_s, s.wheel_right_rad_s, s.gyro_rad_s, s.accel_m_s2,
                 left_ok && right_ok && gyro_ok && accel_ok);
  const double v_hat = r * (s.wheel_left_rad_s + s.wheel_right_rad_s) / 2.0;
  StepGps(s, v_hat, left_ok && right_ok);
}

void VehicleComponentResiduals::StepIncrements(double omega_left, double omega_right, double gyro,
                                               double accel, bool inputs_valid) {
  // R3/R4 (eq. 42 corrected): the change of each wheel's speed estimate over the window W
  // minus the integral of the accelerometer over it; the window removes drift.
  const int size = window_samples_ + 1;
  const int prev = (ring_head_ + size - 1) % size;
  ring_head_ = (ring_head_ + 1) % size;
  if (!inputs_valid) {
    // Start the window afresh: R3/R4 come back once W clean samples have been seen.
    accel_integral_ = 0.0;
    ring_filled_ = 0;
    return;
  }
  const double r = o_.wheel_radius_m, half_d = o_.wheelbase_m / 2.0;
  v_right_ring_[ring_head_] = r * omega_right - half_d * gyro;
  v_left_ring_[ring_head_] = r * omega_left + half_d * gyro;
  accel_ring_[ring_head_] = accel;
  // Trapezoid segment ending at this sample; the segment ending at the new oldest sample has
  // left the window.
  if (ring_filled_ > 0) accel_integral_ += 0.5 * (accel_ring_[prev] + accel) * o_.period_s;
  ring_filled_ = std::min(ring_filled_ + 1, size);
  if (ring_filled_ < size) return;
  const int oldest = (ring_head_ + 1) % size;
  const int after_oldest = (oldest + 1) % size;
  {
    const double v_right = v_right_ring_[ring_head_] - v_right_ring_[oldest];
    const double v_left = v_left_ring_[ring_head_] - v_left_ring_[oldest];
    for (auto [index, dv] : {std::pair{kR3RightIncrement, v_right}, {kR4LeftIncrement, v_left}}) {
      residuals_[index].raw = dv - accel_integral_;
      residuals_[index].value = filters_[index].Update(residuals_[index].raw);
      residuals_[index].updated = true;
    }
  }
  // Drop the segment [oldest, after_oldest] now, so that the next sample's window is exact.
  accel_integral_ -= 0.5 * (accel_ring_[oldest] + accel_ring_[after_oldest]) * o_.period_s;
}

void VehicleComponentResiduals::StepGps(const sim::SensorSample& s, double v_hat,
                                        bool encoders_valid) {
  if (encoders_valid) {
    v_hat_sum_ += v_hat;
    ++v_hat_count_;
  } else {
    v_hat_clean_ = false;
  }
  if (!s.gps_fresh) {
    if (std::isnan(s.gps_lat_deg) || std::isnan(s.gps_lon_deg)) gps_status_ = DataStatus::kMissing;
    return;
  }
  const DataStatus lat = gps_lat_validator_.Check(s.gps_lat_deg);
  const DataStatus lon = gps_lon_validator_.Check(s.gps_lon_deg);
  gps_status_ = lat != DataStatus::kValid ? lat : lon;
  double east = 0.0, north = 0.0;
  if (gps_status_ == DataStatus::kValid) {
    plane_.ToEastNorth(s.gps_lat_deg, s.gps_lon_deg, &east, &north);
    if (std::hypot(east, north) > o_.gps_max_distance_m) gps_status_ = DataStatus::kOutOfRange;
  }
  const bool speed_clean = v_hat_clean_ && v_hat_count_ > 0;
  const double v_hat_mean = speed_clean ? v_hat_sum_ / v_hat_count_ : 0.0;
  v_hat_sum_ = 0.0;
  v_hat_count_ = 0;
  v_hat_clean_ = true;
  if (gps_status_ != DataStatus::kValid) {
    fix_filled_ = 0;  // the next valid fix has no predecessor
    return;
  }
  const Fix fix{east, north, s.t_s};
  if (fix_filled_ > 0) {
    const Fix& last = fix_ring_[fix_head_];
    const double dt = fix.t - last.t;
    // The course over the last baseline: the newest fix at least course_baseline_s old. After
    // a gap in the fixes that one is from before it, on a curve another heading's (R5 would
    // read the turn as a GPS error): then the oldest fix since the gap, a shorter baseline
    // (its course error ε costs R5 only v·ε²/2 to first order).
    // (Without a gap, fixes younger than the baseline give no course, as at the start.)
    const Fix* base = nullptr;
    const Fix* since_gap = nullptr;
    for (int k = 0; k < fix_filled_; ++k) {
      const Fix& f = fix_ring_[(fix_head_ - k + kFixRing) % kFixRing];
      if (k > 0) {
        const Fix& newer = fix_ring_[(fix_head_ - k + 1 + kFixRing) % kFixRing];
        if (newer.t - f.t > kMaxFixGapS) {  // a gap between f and the newer one
          base = since_gap;
          break;
        }
      }
      since_gap = &f;
      if (fix.t - f.t >= o_.course_baseline_s - 1e-9) {
        base = &f;
        break;
      }
    }
    if (dt > 0.0 && dt <= kMaxFixGapS && base && speed_clean) {
      const double de = fix.east - base->east, dn = fix.north - base->north;
      const double span = fix.t - base->t;
      if (std::hypot(de, dn) >= o_.min_course_speed_m_s * span) {
        const double course = std::atan2(dn, de);
        const double ve = (fix.east - last.east) / dt, vn = (fix.north - last.north) / dt;
        // Eq. 37–38 corrected: the GPS velocity projected on the course, minus the encoders'.
        residuals_[kR5Gps].raw = ve * std::cos(course) + vn * std::sin(course) - v_hat_mean;
        residuals_[kR5Gps].value = filters_[kR5Gps].UpdateOver(residuals_[kR5Gps].raw, dt);
        residuals_[kR5Gps].updated = true;
      }
    }
  }
  fix_head_ = (fix_head_ + 1) % kFixRing;
  fix_ring_[fix_head_] = fix;
  fix_filled_ = std::min(fix_filled_ + 1, kFixRing);
}

}  // namespace fdi::residual
