#pragma once

#include <cstdio>
#include <string>

#include "fdi/sim/platoon_simulator.hpp"

namespace fdi::io {

/// Writes simulation frames as CSV, one row per tick and vehicle: the recorded-log format
/// that `fdi diagnose --log` and `vehicle_agent --replay` read. Columns (units in the names):
///
///   tick,t_s,vehicle,position_m,speed_m_s,accel_m_s2,gap_front_m,ir_front_m,ir_rear_m,
///   wheel_left_rad_s,wheel_right_rad_s,gyro_rad_s,accel_meas_m_s2,gps_lat_deg,gps_lon_deg,
///   gps_fresh,v_ref_m_s,roadside_gap_front_m,x_m,y_m,heading_rad,yaw_rate_rad_s,
///   u_command_m_s2,u_applied_m_s2
///
/// gap_front_m and roadside_gap_front_m are the true and the roadside-measured spacing to the
/// vehicle ahead. A missing value (no vehicle ahead, NaN reading) is an empty field. Numbers
/// are written with 17 significant digits so that a replay reads back the same doubles.
class RunCsvWriter {
 public:
  static const char* Header();

  /// @throws std::runtime_error if the file cannot be opened.
  explicit RunCsvWriter(const std::string& path);
  ~RunCsvWriter();
  RunCsvWriter(const RunCsvWriter&) = delete;
  RunCsvWriter& operator=(const RunCsvWriter&) = delete;

  void Write(const sim::Frame& frame);
  /// Flushes and closes. @throws std::runtime_error if a write failed (e.g. disk full).
  void Close();
  std::int64_t rows() const { return rows_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::int64_t rows_ = 0;
};

}  // namespace fdi::io
