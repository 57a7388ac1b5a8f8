#pragma once

#include "fdi/sim/sensor_sample.hpp"

namespace fdi::sim {

/// The corrected virtual-force law of eq. 21–31 (DESIGN §3.1), from the vehicle's own sensors:
///
///   u_i = k_{i−1}(d̂^F_i − d*) − k_i(d̂^R_i − d*) − k_i(v̂_i − v_ref)
///
/// with v̂_i = r(ω̂_L + ω̂_R)/2 from the wheel encoders. The front term is absent for the
/// leader and the rear term for the last vehicle. A missing (NaN) reading is replaced by the
/// last finite one, as a real controller would hold its input.
class SpacingController {
 public:
  /// @param gain_ahead k_{i−1} (ignored without a front sensor).  @param gain k_i.
  SpacingController(double gain_ahead, double gain, bool has_front, bool has_rear,
                    double wheel_radius_m);

  /// Acceleration command u_i [m/s²] for the sample's readings.
  double Command(const SensorSample& sample, double desired_gap_m);

 private:
  double Hold(double reading, double* last) const;

  double gain_ahead_, gain_;
  bool has_front_, has_rear_;
  double wheel_radius_m_;
  double last_front_, last_rear_, last_left_, last_right_;
  bool initialised_ = false;
};

}  // namespace fdi::sim
