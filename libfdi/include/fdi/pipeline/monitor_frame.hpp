#pragma once

#include <cstdint>
#include <vector>

#include "fdi/sim/platoon_simulator.hpp"
#include "fdi/sim/sensor_sample.hpp"

namespace fdi::pipeline {

/// What the RSU sees at one tick: its own roadside spacings and every vehicle's sensor sample.
/// It carries no ground truth, so the FDI pipeline structurally cannot use any.
struct MonitorFrame {
  std::int64_t tick = 0;
  double t_s = 0.0;
  std::vector<double> roadside_gap_m;      ///< n−1, z_j (NaN where the sensor gave nothing).
  std::vector<sim::SensorSample> samples;  ///< n, in vehicle order.
};

/// The monitor's view of a simulation frame (drops the truth).
MonitorFrame ToMonitorFrame(const sim::Frame& frame);
void ToMonitorFrame(const sim::Frame& frame, MonitorFrame* out);  ///< Allocation-free reuse.

/// Whether the sample carries a reading (a vehicle absent from a frame has none).
bool HasReading(const sim::SensorSample& s);

/// Whether some vehicle's sample in `frame` has a reading: a frame of missing samples only
/// (a restarted monitor hears the platoon's truth, hence its roadside spacings, before its
/// samples) carries no data to warm the filters up on.
bool HasSampleData(const MonitorFrame& frame);

}  // namespace fdi::pipeline
