#pragma once

#include <cstdint>
#include <vector>

#include "fdi/sim/reference_profile.hpp"
#include "fdi/sim/roadside_sensor.hpp"
#include "fdi/sim/sensor_sample.hpp"
#include "fdi/sim/simulated_vehicle.hpp"
#include "fdi/sim/simulation_config.hpp"

namespace fdi::sim {

/// Everything that happened at one tick: the truth and the readings at t_k = k·T.
struct Frame {
  std::int64_t tick = 0;
  double t_s = 0.0;
  double v_ref_m_s = 0.0;
  double desired_gap_m = 0.0;          ///< d* = t_h·v_ref + Δd.
  std::vector<VehicleTruth> truth;     ///< n
  std::vector<SensorSample> samples;   ///< n
  std::vector<double> true_gap_m;      ///< n−1, d_j = P_j − P_{j+1} − L_{j+1}.
  std::vector<double> roadside_gap_m;  ///< n−1, the RSU's measured spacings z_j.
};

/// The whole platoon in one process, deterministic for a given config (seed included):
/// the same config gives bit-identical frames.
class PlatoonSimulator {
 public:
  /// @throws fdi::InvalidArgument if config fails Validate().
  explicit PlatoonSimulator(SimulationConfig config);

  /// Samples, controls and advances every vehicle by one period; returns the frame of the
  /// tick just sampled (valid until the next call). Allocation-free.
  const Frame& Step();

  bool done() const { return tick_ >= config_.ticks(); }
  std::int64_t tick() const { return tick_; }
  const SimulationConfig& config() const { return config_; }
  /// Vehicle `index` (0 = leader), for a fault injected between steps (AddFault before the
  /// Step of the tick it is applied at, as a vehicle agent applies a fault command).
  SimulatedVehicle& vehicle(int index) { return vehicles_.at(static_cast<std::size_t>(index)); }

 private:
  SimulationConfig config_;
  ReferenceProfile reference_;
  RoadProfile road_;
  std::vector<SimulatedVehicle> vehicles_;
  RoadsideSensor roadside_;
  Frame frame_;
  std::int64_t tick_ = 0;
};

}  // namespace fdi::sim
