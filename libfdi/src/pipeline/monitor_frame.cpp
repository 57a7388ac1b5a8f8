#include "fdi/pipeline/monitor_frame.hpp"

#include <cmath>

namespace fdi::pipeline {

void ToMonitorFrame(const sim::Frame& frame, MonitorFrame* out) {
  out->tick = frame.tick;
  out->t_s = frame.t_s;
  out->roadside_gap_m = frame.roadside_gap_m;
  out->samples = frame.samples;
}

MonitorFrame ToMonitorFrame(const sim::Frame& frame) {
  MonitorFrame f;
  ToMonitorFrame(frame, &f);
  return f;
}

bool HasReading(const sim::SensorSample& s) {
  for (double reading : {s.ir_front_m, s.ir_rear_m, s.wheel_left_rad_s, s.wheel_right_rad_s,
                         s.gyro_rad_s, s.accel_m_s2, s.gps_lat_deg, s.gps_lon_deg}) {
    if (std::isfinite(reading)) return true;
  }
  return false;
}

bool HasSampleData(const MonitorFrame& frame) {
  for (const sim::SensorSample& s : frame.samples) {
    if (HasReading(s)) return true;
  }
  return false;
}

}  // namespace fdi::pipeline
