#pragma once

#include <cstdint>
#include <limits>

namespace fdi::sim {

inline constexpr double kNoReading = std::numeric_limits<double>::quiet_NaN();

/// What one vehicle's sensors report at one tick (the in-process form of the IDL type
/// SensorSample of DESIGN §2). NaN marks a missing reading: no front IR on the leader, no
/// rear IR on the last vehicle, a dropout.
struct SensorSample {
  int vehicle = 0;
  std::int64_t tick = 0;
  double t_s = 0.0;
  double ir_front_m = kNoReading;  ///< d̂^F_i, gap to the vehicle ahead.
  double ir_rear_m = kNoReading;   ///< d̂^R_i, gap to the vehicle behind.
  double wheel_left_rad_s = kNoReading;
  double wheel_right_rad_s = kNoReading;
  double gyro_rad_s = kNoReading;
  double accel_m_s2 = kNoReading;   ///< Longitudinal accelerometer.
  double gps_lat_deg = kNoReading;  ///< Latest fix (repeated between fixes).
  double gps_lon_deg = kNoReading;
  bool gps_fresh = false;         ///< True on the tick a new fix arrived.
  double v_ref_m_s = kNoReading;  ///< Broadcast reference speed.
};

/// Simulation ground truth of one vehicle at one tick (DESIGN §2 VehicleTruth).
struct VehicleTruth {
  int vehicle = 0;
  double position_m = 0.0;  ///< P_i, rear bumper, arc length along the road.
  double speed_m_s = 0.0;
  double accel_m_s2 = 0.0;
  double x_m = 0.0;             ///< East of the GPS origin.
  double y_m = 0.0;             ///< North of the GPS origin.
  double heading_rad = 0.0;     ///< θ from the east axis.
  double yaw_rate_rad_s = 0.0;  ///< ω = κ(P)·v.
  double wheel_left_rad_s = 0.0;
  double wheel_right_rad_s = 0.0;
  double u_command_m_s2 = 0.0;  ///< What the controller asked for.
  double u_applied_m_s2 = 0.0;  ///< What reached the engine (after actuator faults).
};

}  // namespace fdi::sim
