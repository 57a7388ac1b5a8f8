#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "fdi/sim/fault.hpp"
#include "fdi/sim/gaussian_noise.hpp"
#include "fdi/sim/local_tangent_plane.hpp"
#include "fdi/sim/longitudinal_dynamics.hpp"
#include "fdi/sim/sensor_fault_injector.hpp"
#include "fdi/sim/sensor_sample.hpp"
#include "fdi/sim/simulation_config.hpp"
#include "fdi/sim/spacing_controller.hpp"

namespace fdi::sim {

/// One vehicle of the platoon: its dynamics (eq. 14, exact ZOH at a ≤ 1 ms substep), planar
/// kinematics (eq. 3–7, θ from east), sensors with seeded noise and injected faults, and its
/// controller. It needs only the true gaps to its neighbours from outside, so the same class
/// runs inside PlatoonSimulator and inside a distributed vehicle agent.
///
/// Per tick: Sense() → Control() → Advance(). None of them allocates.
class SimulatedVehicle {
 public:
  /// @param config the whole scenario (the vehicle takes its own entries and faults).
  /// @param index the vehicle's position in the platoon, 0 = leader.
  /// @throws fdi::InvalidArgument if config fails Validate() or index is out of range.
  SimulatedVehicle(const SimulationConfig& config, int index, const LongitudinalState& initial);

  /// Samples every sensor at tick k from the current truth.
  /// @param gap_front_m true spacing to the vehicle ahead (ignored for the leader).
  /// @param gap_rear_m true spacing to the vehicle behind (ignored for the last vehicle).
  const SensorSample& Sense(std::int64_t tick, double t_s, double v_ref_m_s, double gap_front_m,
                            double gap_rear_m);

  /// Runs the controller on the last sample and applies actuator faults.
  /// @return the command that reaches the engine.
  double Control(double desired_gap_m);

  /// Integrates over one period T with the last applied command.
  void Advance(const RoadProfile& road);

  /// Injects a fault at run time (a FaultCommand): from its start_s on, the readings and the
  /// controller see it exactly as a fault of the scenario would.
  /// @throws fdi::InvalidArgument if the fault names another vehicle or a sensor this vehicle
  ///         lacks, or its value is missing or not finite.
  void AddFault(const FaultSpec& fault);
  /// Removes the faults of one component (every component when `component` is empty).
  void ClearFaults(std::optional<Component> component = std::nullopt);

  const VehicleTruth& truth() const { return truth_; }
  const SensorSample& sample() const { return sample_; }
  int index() const { return index_; }

 private:
  enum Stream : std::uint32_t {
    kIrFrontNoise,
    kIrRearNoise,
    kWheelLeftNoise,
    kWheelRightNoise,
    kGyroNoise,
    kAccelNoise,
    kGpsEastNoise,
    kGpsNorthNoise,
    kStreamCount
  };

  double Measure(Component c, double truth, double sigma, Stream stream, double t_s);
  void UpdateKinematicTruth(const RoadProfile& road);

  int index_;
  bool has_front_, has_rear_;
  double length_m_, wheel_radius_m_, wheelbase_m_;
  int substeps_;
  std::int64_t gps_every_ticks_;
  double gps_sigma_m_;
  NoiseParams noise_;
  LongitudinalDynamics dynamics_;
  LongitudinalState state_;
  SpacingController controller_;
  LocalTangentPlane plane_;
  std::vector<GaussianNoise> noise_streams_;  // indexed by Stream
  SensorFaultInjector faults_;                // the scalar sensors and the actuator
  PlanarFaultChain gps_faults_;
  VehicleTruth truth_;
  SensorSample sample_;
};

}  // namespace fdi::sim
