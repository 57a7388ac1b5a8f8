#pragma once

#include <array>
#include <vector>

#include "fdi/decision/block_cusum.hpp"
#include "fdi/residual/component_table.hpp"

namespace fdi::decision {

/// What the component level knows of one vehicle's control loop (DESIGN §3.1–3.2, §5).
struct VehicleLoop {
  double front_gain_ratio = 1.0;  ///< m_{i−1} = k_{i−1}/k_i (followers).
  double gain = 1.0;              ///< k_i [1/s].
  double wheel_radius_m = 0.033;
  bool has_front = true;  ///< A front IR (not the leader).
  bool has_rear = true;   ///< A rear IR (not the last vehicle).
};

/// The component residuals' response to a monitored sensor's fault of the size that violates
/// vehicle i's control law by f (m/s) — the f_i through which the system level sees it.
struct PredictedResponse {
  /// The sensor's fault can produce f at all: the controller or the monitor's bank uses it.
  bool enters_loop = false;
  /// The steady shift of each residual (0 where it does not respond, or only transiently).
  std::array<double, residual::kComponentResidualCount> shift{};
};

/// DESIGN §3.2's table turned round: the sensor fault a system residual's level f implies,
/// and what that fault does to the residuals of §5.
///   front IR bias b = f / m_{i−1}: R1 = b.      rear IR bias b = −f: R6 = b.
///   encoder speed error Δv = −f (v̂ = r(ω_L + ω_R)/2, so Δω = 2Δv/r on the faulty wheel):
///     right: R2 = −2Δv/r, R5 = −Δv;  left: R2 = +2Δv/r, R5 = −Δv  (R3/R4 only for W).
///   accelerometer bias b = k_i f (the bank is fed O_i + b through B = −diag(1/k)):
///     R3 = R4 = −b·W.
///   gyro, GPS: neither the controller nor the bank uses them — no f (enters_loop false).
PredictedResponse PredictResponse(sim::Component sensor, double f, const VehicleLoop& loop,
                                  double increment_window_s);

/// The blocks n after which a CUSUM (reference k, threshold h) on standardised block means of
/// mean `shift` has risen but with probability Φ(−z) at most: g_n ≥ Σ_{b≤n}(y_b − k) ~
/// N(n(shift − k), n), so the smallest n with n(shift − k) − z√n ≥ h. 0 when none up to
/// max_blocks.
int BlocksToDetect(double shift, double reference, double threshold, double z = 3.09,
                   int max_blocks = 20);

/// Positive evidence for "actuator or unmonitored" (DESIGN §6): a monitored sensor of the
/// vehicle a system alarm names is excluded when the fault of it that the alarm implies would
/// have moved one of its steady residuals by a shift the sequential test (BlockCusum) detects,
/// and that residual has been watched, quiet, for long enough.
class SensorExclusion {
 public:
  /// @param sigma_block σ_B of each residual's block means (BlockCusum), indexed like
  ///        ComponentResidual; `cusum` each residual's test.
  /// @param size_margin the shift is taken as this fraction of the predicted one: the system
  ///        residual's level gives f only roughly (still rising at the decision, gains known
  ///        to the model's accuracy).
  SensorExclusion(std::vector<VehicleLoop> vehicles,
                  const std::array<double, residual::kComponentResidualCount>& sigma_block,
                  const std::array<BlockCusumOptions, residual::kComponentResidualCount>& cusum,
                  double increment_window_s, double size_margin = 0.5);
  SensorExclusion() = default;

  /// How long residual r must have been watched and quiet to exclude `sensor` of `vehicle`
  /// at level f [s]: block_s × (n + 1), n the blocks after which a shift of that size would
  /// have raised the CUSUM but with probability 10⁻³ (BlocksToDetect), one more for the block
  /// under way; +∞ when n exceeds 20 blocks (the shift too small for this test) or r is not
  /// the sensor's.
  double QuietTimeToExclude(int vehicle, sim::Component sensor, double f, int r) const;
  /// The sensor's fault cannot produce a system alarm of this vehicle at all.
  bool CannotEnterLoop(int vehicle, sim::Component sensor) const;
  int vehicles() const { return static_cast<int>(vehicles_.size()); }

 private:
  std::vector<VehicleLoop> vehicles_;
  std::array<double, residual::kComponentResidualCount> sigma_{};
  std::array<BlockCusumOptions, residual::kComponentResidualCount> cusum_{};
  double window_s_ = 2.0;
  double margin_ = 0.5;
};

}  // namespace fdi::decision
