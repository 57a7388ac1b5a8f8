#pragma once

namespace fdi::sim {

/// Sensor noise, 1σ (DESIGN §7 defaults).
struct NoiseParams {
  double ir_m = 0.005;        ///< Front and rear IR range.
  double wheel_rad_s = 0.05;  ///< Each wheel encoder's angular speed.
  double gyro_rad_s = 0.005;
  double accel_m_s2 = 0.01;
  double roadside_m = 0.005;    ///< The RSU's spacing sensor.
  double gps_speed_m_s = 0.03;  ///< σ of the speed obtained by differencing two fixes.
  double gps_rate_hz = 10.0;    ///< Fixes per second.

  /// σ of each position coordinate of a fix, chosen so that the difference of two
  /// consecutive independent fixes divided by 1/rate has σ gps_speed_m_s:
  /// σ_p = σ_v / (rate·√2).
  double GpsPositionSigma_m() const;

  /// @throws fdi::InvalidArgument naming the first negative or non-finite field
  ///         ("noise.ir_m must be ..."); gps_rate_hz must be positive.
  void Validate() const;
};

}  // namespace fdi::sim
