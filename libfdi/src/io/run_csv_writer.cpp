#include "fdi/io/run_csv_writer.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace fdi::io {
namespace {

void Put(std::FILE* f, double v) {
  if (std::isfinite(v))
    std::fprintf(f, ",%.17g", v);
  else
    std::fputc(',', f);
}

}  // namespace

const char* RunCsvWriter::Header() {
  return "tick,t_s,vehicle,position_m,speed_m_s,accel_m_s2,gap_front_m,ir_front_m,ir_rear_m,"
         "wheel_left_rad_s,wheel_right_rad_s,gyro_rad_s,accel_meas_m_s2,gps_lat_deg,gps_lon_deg,"
         "gps_fresh,v_ref_m_s,roadside_gap_front_m,x_m,y_m,heading_rad,yaw_rate_rad_s,"
         "u_command_m_s2,u_applied_m_s2";
}

RunCsvWriter::RunCsvWriter(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) {
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  }
  std::fprintf(file_, "%s\n", Header());
}

RunCsvWriter::~RunCsvWriter() {
  if (file_) std::fclose(file_);
}

void RunCsvWriter::Write(const sim::Frame& frame) {
  const size_t n = frame.samples.size();
  for (size_t i = 0; i < n; ++i) {
    const sim::VehicleTruth& t = frame.truth[i];
    const sim::SensorSample& s = frame.samples[i];
    const double gap = i > 0 ? frame.true_gap_m[i - 1] : NAN;
    const double roadside = i > 0 ? frame.roadside_gap_m[i - 1] : NAN;
    std::fprintf(file_, "%lld", static_cast<long long>(frame.tick));
    Put(file_, frame.t_s);
    std::fprintf(file_, ",%zu", i);
    for (double v : {t.position_m, t.speed_m_s, t.accel_m_s2, gap, s.ir_front_m, s.ir_rear_m,
                     s.wheel_left_rad_s, s.wheel_right_rad_s, s.gyro_rad_s, s.accel_m_s2,
                     s.gps_lat_deg, s.gps_lon_deg}) {
      Put(file_, v);
    }
    std::fprintf(file_, ",%d", s.gps_fresh ? 1 : 0);
    for (double v : {s.v_ref_m_s, roadside, t.x_m, t.y_m, t.heading_rad, t.yaw_rate_rad_s,
                     t.u_command_m_s2, t.u_applied_m_s2}) {
      Put(file_, v);
    }
    std::fputc('\n', file_);
    ++rows_;
  }
}

void RunCsvWriter::Close() {
  if (!file_) return;
  const bool failed = std::ferror(file_) != 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed || close_failed) throw std::runtime_error("writing " + path_ + " failed");
}

}  // namespace fdi::io
