#include "fdi/decision/sensor_exclusion.hpp"

#include <cmath>
#include <limits>

namespace fdi::decision {

using residual::ComponentResidual;

PredictedResponse PredictResponse(sim::Component sensor, double f, const VehicleLoop& loop,
                                  double increment_window_s) {
  PredictedResponse p;
  const double dv = -f;  // encoder speed error
  switch (sensor) {
    case sim::Component::kIrFront:
      p.enters_loop = loop.has_front;
      if (p.enters_loop) p.shift[residual::kR1IrFront] = f / loop.front_gain_ratio;
      break;
    case sim::Component::kIrRear:
      p.enters_loop = loop.has_rear;
      if (p.enters_loop) p.shift[residual::kR6IrRear] = -f;
      break;
    case sim::Component::kEncoderRight:
      p.enters_loop = true;
      p.shift[residual::kR2WheelGyro] = -2.0 * dv / loop.wheel_radius_m;
      p.shift[residual::kR5Gps] = -dv;
      break;
    case sim::Component::kEncoderLeft:
      p.enters_loop = true;
      p.shift[residual::kR2WheelGyro] = 2.0 * dv / loop.wheel_radius_m;
      p.shift[residual::kR5Gps] = -dv;
      break;
    case sim::Component::kAccelerometer:
      p.enters_loop = true;
      p.shift[residual::kR3RightIncrement] = -loop.gain * f * increment_window_s;
      p.shift[residual::kR4LeftIncrement] = -loop.gain * f * increment_window_s;
      break;
    case sim::Component::kGyro:
    case sim::Component::kGps:
    case sim::Component::kActuator:
      break;
  }
  return p;
}

int BlocksToDetect(double shift, double reference, double threshold, double z, int max_blocks) {
  for (int n = 1; n <= max_blocks; ++n) {
    if (n * (shift - reference) - z * std::sqrt(static_cast<double>(n)) >= threshold) return n;
  }
  return 0;
}

SensorExclusion::SensorExclusion(
    std::vector<VehicleLoop> vehicles,
    const std::array<double, residual::kComponentResidualCount>& sigma_block,
    const std::array<BlockCusumOptions, residual::kComponentResidualCount>& cusum,
    double increment_window_s, double size_margin)
    : vehicles_(std::move(vehicles)),
      sigma_(sigma_block),
      cusum_(cusum),
      window_s_(increment_window_s),
      margin_(size_margin) {}

bool SensorExclusion::CannotEnterLoop(int vehicle, sim::Component sensor) const {
  return !PredictResponse(sensor, 1.0, vehicles_[vehicle], window_s_).enters_loop;
}

double SensorExclusion::QuietTimeToExclude(int vehicle, sim::Component sensor, double f,
                                           int r) const {
  constexpr double kNever = std::numeric_limits<double>::infinity();
  const PredictedResponse p = PredictResponse(sensor, f, vehicles_[vehicle], window_s_);
  if (!p.enters_loop || !(sigma_[r] > 0.0)) return kNever;
  const double shift = margin_ * std::abs(p.shift[r]) / sigma_[r];
  const BlockCusumOptions& test = cusum_[r];
  const int blocks = BlocksToDetect(shift, test.reference, test.threshold);
  if (blocks == 0) return kNever;
  return test.block_s * (blocks + 1);
}

}  // namespace fdi::decision
