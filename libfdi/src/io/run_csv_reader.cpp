#include "fdi/io/run_csv_reader.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "fdi/common/error.hpp"

namespace fdi::io {
namespace {

// The fields the monitor needs, in the order they are stored in row_.
enum Field {
  kTick,
  kTime,
  kVehicle,
  kIrFront,
  kIrRear,
  kWheelLeft,
  kWheelRight,
  kGyro,
  kAccel,
  kGpsLat,
  kGpsLon,
  kGpsFresh,
  kVRef,
  kRoadside,
  kFieldCount
};
constexpr const char* kFieldNames[kFieldCount] = {"tick",
                                                  "t_s",
                                                  "vehicle",
                                                  "ir_front_m",
                                                  "ir_rear_m",
                                                  "wheel_left_rad_s",
                                                  "wheel_right_rad_s",
                                                  "gyro_rad_s",
                                                  "accel_meas_m_s2",
                                                  "gps_lat_deg",
                                                  "gps_lon_deg",
                                                  "gps_fresh",
                                                  "v_ref_m_s",
                                                  "roadside_gap_front_m"};

// The largest tick (2^53: every whole number up to it is a double) and vehicle count a row may
// name (the scenario files' bound on vehicles).
constexpr double kMaxTick = 9007199254740992.0;
constexpr int kMaxVehicles = 10000;

bool ReadLine(std::FILE* f, std::string* line) {
  line->clear();
  int c;
  while ((c = std::fgetc(f)) != EOF && c != '\n') line->push_back(static_cast<char>(c));
  if (!line->empty() && line->back() == '\r') line->pop_back();
  return c != EOF || !line->empty();
}

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> out(1);
  for (char ch : line) {
    if (ch == ',')
      out.emplace_back();
    else
      out.back().push_back(ch);
  }
  return out;
}

}  // namespace

RunCsvReader::RunCsvReader(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "r");
  if (!file_) throw InputError("cannot read " + path + ": " + std::strerror(errno));
  std::string header;
  if (!ReadLine(file_, &header)) Fail("the file is empty (no CSV header)");
  ++line_number_;
  const std::vector<std::string> names = SplitFields(header);
  column_.assign(kFieldCount, -1);
  for (int f = 0; f < kFieldCount; ++f) {
    for (size_t c = 0; c < names.size(); ++c) {
      if (names[c] == kFieldNames[f]) column_[f] = static_cast<int>(c);
    }
    if (column_[f] < 0) Fail(std::string("the header has no column '") + kFieldNames[f] + "'");
  }
  row_.resize(kFieldCount);
  have_pending_ = ReadRow();
}

RunCsvReader::~RunCsvReader() {
  if (file_) std::fclose(file_);
}

void RunCsvReader::Fail(const std::string& problem) const {
  throw InputError(path_ + ":" + std::to_string(line_number_) + ": " + problem);
}

bool RunCsvReader::ReadRow() {
  if (!ReadLine(file_, &line_)) return false;
  ++line_number_;
  const std::vector<std::string> fields = SplitFields(line_);
  for (int f = 0; f < kFieldCount; ++f) {
    const size_t c = static_cast<size_t>(column_[f]);
    if (c >= fields.size()) Fail("the row has " + std::to_string(fields.size()) + " fields");
    const std::string& text = fields[c];
    if (text.empty()) {
      row_[f] = std::nan("");
      continue;
    }
    char* end = nullptr;
    row_[f] = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0') {
      Fail(std::string("column '") + kFieldNames[f] + "' holds '" + text + "', not a number");
    }
  }
  if (!std::isfinite(row_[kTick]) || !std::isfinite(row_[kVehicle]) ||
      !std::isfinite(row_[kTime])) {
    Fail("tick, t_s and vehicle must be present");
  }
  // Next() converts them to integers: a value beyond the integer's range made that conversion
  // undefined behaviour (tick 1e300, vehicle 1e10; found with tests/fuzz/run_csv_fuzzer).
  // RunCsvWriter writes whole ticks from 0 and vehicle indices below the scenario's 10000.
  const double tick = row_[kTick], vehicle = row_[kVehicle];
  if (tick < 0 || tick > kMaxTick || tick != std::floor(tick)) {
    Fail("column 'tick' holds '" + fields[static_cast<size_t>(column_[kTick])] +
         "', not a whole number in [0, 2^53]");
  }
  if (vehicle < 0 || vehicle >= kMaxVehicles || vehicle != std::floor(vehicle)) {
    Fail("column 'vehicle' holds '" + fields[static_cast<size_t>(column_[kVehicle])] +
         "', not a whole number in [0, " + std::to_string(kMaxVehicles) + ")");
  }
  return true;
}

bool RunCsvReader::Next(pipeline::MonitorFrame* frame) {
  if (!have_pending_) return false;
  const auto tick = static_cast<std::int64_t>(row_[kTick]);
  if (vehicles_ > 0 && tick <= last_tick_) {
    Fail("tick " + std::to_string(tick) + " does not follow tick " + std::to_string(last_tick_));
  }
  last_tick_ = tick;
  frame->tick = tick;
  frame->t_s = row_[kTime];
  frame->samples.clear();
  frame->roadside_gap_m.clear();
  while (have_pending_ && static_cast<std::int64_t>(row_[kTick]) == tick) {
    const int vehicle = static_cast<int>(row_[kVehicle]);
    if (vehicle != static_cast<int>(frame->samples.size())) {
      Fail("vehicle " + std::to_string(vehicle) + " out of order (expected " +
           std::to_string(frame->samples.size()) + ")");
    }
    sim::SensorSample s;
    s.vehicle = vehicle;
    s.tick = tick;
    s.t_s = row_[kTime];
    s.ir_front_m = row_[kIrFront];
    s.ir_rear_m = row_[kIrRear];
    s.wheel_left_rad_s = row_[kWheelLeft];
    s.wheel_right_rad_s = row_[kWheelRight];
    s.gyro_rad_s = row_[kGyro];
    s.accel_m_s2 = row_[kAccel];
    s.gps_lat_deg = row_[kGpsLat];
    s.gps_lon_deg = row_[kGpsLon];
    s.gps_fresh = row_[kGpsFresh] == 1.0;
    s.v_ref_m_s = row_[kVRef];
    frame->samples.push_back(s);
    if (vehicle > 0) frame->roadside_gap_m.push_back(row_[kRoadside]);
    have_pending_ = ReadRow();
  }
  const int n = static_cast<int>(frame->samples.size());
  if (vehicles_ == 0) vehicles_ = n;
  if (n != vehicles_) {
    Fail("tick " + std::to_string(tick) + " has " + std::to_string(n) + " vehicles, the log has " +
         std::to_string(vehicles_));
  }
  return true;
}

}  // namespace fdi::io
