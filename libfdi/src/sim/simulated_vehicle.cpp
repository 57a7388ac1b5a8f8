#include "fdi/sim/simulated_vehicle.hpp"

#include <cmath>
#include <string>

#include "fdi/common/error.hpp"

namespace fdi::sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

int CheckedIndex(const SimulationConfig& config, int index) {
  config.Validate();
  if (index < 0 || index >= config.platoon.vehicles()) {
    throw InvalidArgument("vehicle index " + std::to_string(index) + " is not in the platoon (0.." +
                          std::to_string(config.platoon.vehicles() - 1) + ")");
  }
  return index;
}

}  // namespace

SimulatedVehicle::SimulatedVehicle(const SimulationConfig& config, int index,
                                   const LongitudinalState& initial)
    : index_(CheckedIndex(config, index)),
      has_front_(index > 0),
      has_rear_(index < config.platoon.vehicles() - 1),
      length_m_(config.platoon.length_m.at(index)),
      wheel_radius_m_(config.platoon.wheel_radius_m),
      wheelbase_m_(config.platoon.wheelbase_m),
      substeps_(config.substeps()),
      gps_every_ticks_(std::max<std::int64_t>(
          1, std::llround(1.0 / (config.noise.gps_rate_hz * config.period_s)))),
      gps_sigma_m_(config.noise.GpsPositionSigma_m()),
      noise_(config.noise),
      dynamics_(config.platoon.engine_tau_s.at(index), config.period_s / config.substeps()),
      state_(initial),
      controller_(index > 0 ? config.platoon.gains[index - 1] : 0.0, config.platoon.gains[index],
                  index > 0, index < config.platoon.vehicles() - 1, config.platoon.wheel_radius_m),
      plane_(config.platoon.origin.lat_deg, config.platoon.origin.lon_deg),
      faults_(config.seed, index) {
  const auto vehicle = static_cast<std::uint32_t>(index);
  for (std::uint32_t s = 0; s < kStreamCount; ++s)
    noise_streams_.emplace_back(config.seed, vehicle, s);
  for (const FaultSpec& f : config.faults) {
    if (f.vehicle == index) AddFault(f);
  }
  truth_.vehicle = index;
  sample_.vehicle = index;
  const double heading = config.platoon.origin.heading_deg * kDegToRad;
  truth_.heading_rad = heading;
  truth_.x_m = state_.position_m * std::cos(heading);
  truth_.y_m = state_.position_m * std::sin(heading);
  UpdateKinematicTruth(RoadProfile(config.road));
}

void SimulatedVehicle::AddFault(const FaultSpec& f) {
  const std::string what = "fault " + Describe(f) + ": ";
  if (f.vehicle != index_)
    throw InvalidArgument(what + "not for vehicle " + std::to_string(index_));
  if ((f.component == Component::kIrFront && !has_front_) ||
      (f.component == Component::kIrRear && !has_rear_)) {
    throw InvalidArgument(what + "this vehicle has no such sensor");
  }
  if ((NeedsValue(f.kind) && !f.value) || (f.value && !std::isfinite(*f.value))) {
    throw InvalidArgument(what + "needs a finite value");
  }
  if (f.component == Component::kGps) {
    gps_faults_.Add(f);
  } else {
    faults_.Add(f);
  }
}

void SimulatedVehicle::ClearFaults(std::optional<Component> component) {
  faults_.Clear(component);
  if (!component || *component == Component::kGps) gps_faults_.Clear();
}

double SimulatedVehicle::Measure(Component c, double truth, double sigma, Stream stream,
                                 double t_s) {
  // Every stream is drawn every tick, used or not, so that the streams stay aligned.
  const double healthy = truth + sigma * noise_streams_[stream].Next();
  return faults_.Apply(c, healthy, t_s, kNoReading);
}

const SensorSample& SimulatedVehicle::Sense(std::int64_t tick, double t_s, double v_ref_m_s,
                                            double gap_front_m, double gap_rear_m) {
  SensorSample& s = sample_;
  s.tick = tick;
  s.t_s = t_s;
  s.v_ref_m_s = v_ref_m_s;
  const double ir_front =
      Measure(Component::kIrFront, gap_front_m, noise_.ir_m, kIrFrontNoise, t_s);
  const double ir_rear = Measure(Component::kIrRear, gap_rear_m, noise_.ir_m, kIrRearNoise, t_s);
  s.ir_front_m = has_front_ ? ir_front : kNoReading;
  s.ir_rear_m = has_rear_ ? ir_rear : kNoReading;
  s.wheel_left_rad_s = Measure(Component::kEncoderLeft, truth_.wheel_left_rad_s, noise_.wheel_rad_s,
                               kWheelLeftNoise, t_s);
  s.wheel_right_rad_s = Measure(Component::kEncoderRight, truth_.wheel_right_rad_s,
                                noise_.wheel_rad_s, kWheelRightNoise, t_s);
  s.gyro_rad_s =
      Measure(Component::kGyro, truth_.yaw_rate_rad_s, noise_.gyro_rad_s, kGyroNoise, t_s);
  s.accel_m_s2 =
      Measure(Component::kAccelerometer, truth_.accel_m_s2, noise_.accel_m_s2, kAccelNoise, t_s);

  double east = truth_.x_m + gps_sigma_m_ * noise_streams_[kGpsEastNoise].Next();
  double north = truth_.y_m + gps_sigma_m_ * noise_streams_[kGpsNorthNoise].Next();
  const double fault_east = faults_.Draw(Component::kGps);
  const double fault_north = faults_.DrawGpsNorth();
  s.gps_fresh = tick % gps_every_ticks_ == 0;
  if (s.gps_fresh) {
    if (gps_faults_.Apply(t_s, truth_.heading_rad, fault_east, fault_north, &east, &north)) {
      plane_.ToLatLon(east, north, &s.gps_lat_deg, &s.gps_lon_deg);
    } else {
      s.gps_lat_deg = s.gps_lon_deg = kNoReading;
      s.gps_fresh = false;
    }
  }
  return s;
}

double SimulatedVehicle::Control(double desired_gap_m) {
  const double t_s = sample_.t_s;
  truth_.u_command_m_s2 = controller_.Command(sample_, desired_gap_m);
  // A dropped-out actuator passes no command: the engine sees u = 0.
  truth_.u_applied_m_s2 = faults_.Apply(Component::kActuator, truth_.u_command_m_s2, t_s, 0.0);
  return truth_.u_applied_m_s2;
}

void SimulatedVehicle::Advance(const RoadProfile& road) {
  const double h = dynamics_.step_s();
  for (int k = 0; k < substeps_; ++k) {
    const double v_before = state_.speed_m_s;
    const double s_before = state_.position_m;
    dynamics_.Advance(truth_.u_applied_m_s2, &state_);
    // Planar kinematics (eq. 3–7), midpoint rule over the substep: ω = κ(s)·v.
    const double v_mid = 0.5 * (v_before + state_.speed_m_s);
    const double omega = road.CurvatureAt(0.5 * (s_before + state_.position_m)) * v_mid;
    const double heading_mid = truth_.heading_rad + 0.5 * omega * h;
    truth_.x_m += v_mid * std::cos(heading_mid) * h;
    truth_.y_m += v_mid * std::sin(heading_mid) * h;
    truth_.heading_rad += omega * h;
  }
  UpdateKinematicTruth(road);
}

void SimulatedVehicle::UpdateKinematicTruth(const RoadProfile& road) {
  truth_.position_m = state_.position_m;
  truth_.speed_m_s = state_.speed_m_s;
  truth_.accel_m_s2 = state_.accel_m_s2;
  truth_.yaw_rate_rad_s = road.CurvatureAt(state_.position_m) * state_.speed_m_s;
  // Differential drive: v = r(ω_L + ω_R)/2, ω = r(ω_R − ω_L)/d.
  const double half_track = 0.5 * wheelbase_m_ * truth_.yaw_rate_rad_s;
  truth_.wheel_left_rad_s = (state_.speed_m_s - half_track) / wheel_radius_m_;
  truth_.wheel_right_rad_s = (state_.speed_m_s + half_track) / wheel_radius_m_;
}

}  // namespace fdi::sim
