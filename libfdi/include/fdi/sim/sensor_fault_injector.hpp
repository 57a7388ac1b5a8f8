#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "fdi/sim/fault.hpp"
#include "fdi/sim/gaussian_noise.hpp"
#include "fdi/sim/sensor_sample.hpp"

namespace fdi::sim {

/// The reading of component `c` in a sample (ir_front → ir_front_m, ...), nullptr for the
/// components without one scalar reading (GPS, actuator).
double* ScalarReading(SensorSample* s, Component c);

/// The injected faults of one vehicle's scalar components (every sensor but the GPS, and the
/// actuator's command), with one seeded fault-noise stream per component (GaussianNoise: the
/// same draws on every platform). Every component's stream is drawn once per Apply(), used or
/// not, so that adding a fault never shifts another draw. Used by SimulatedVehicle for its
/// sensors and actuator, and by a replaying vehicle agent for the recorded readings.
class SensorFaultInjector {
 public:
  /// The fault-noise streams of (seed, vehicle), numbered after the sensor-noise streams.
  SensorFaultInjector(std::uint64_t seed, int vehicle);

  /// Adds a fault of a scalar component (not the GPS: see PlanarFaultChain).
  void Add(const FaultSpec& f);
  /// Removes the faults of one component (every component when empty).
  void Clear(std::optional<Component> component = std::nullopt);
  bool empty() const;

  /// The output of `c` at t_s given its healthy output; draws c's fault noise.
  /// @param dropout_value what a dropout produces (NaN for sensors, 0 for the actuator).
  double Apply(Component c, double healthy, double t_s, double dropout_value);
  /// Every scalar sensor reading of `s` through Apply (a recorded sample being replayed).
  void ApplyTo(SensorSample* s, double t_s);
  /// One draw of c's fault-noise stream (for the GPS: its east axis; its faults are planar,
  /// PlanarFaultChain).
  double Draw(Component c);
  /// One draw of the GPS's north-axis fault-noise stream.
  double DrawGpsNorth();

 private:
  std::vector<GaussianNoise> noise_;      // indexed by Component, then the GPS north axis
  std::vector<ScalarFaultChain> chains_;  // indexed by Component (GPS unused)
};

}  // namespace fdi::sim
