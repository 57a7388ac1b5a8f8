#pragma once

namespace fdi::scenario {

/// Detector parameters of a scenario's optional `fdi:` section (DESIGN §6–§7 defaults).
struct FdiParams {
  // System level (spacing residual bank).
  double pole_s = -2.0;             ///< λ of every residual generator [1/s], < 0.
  double residual_filter_s = 0.5;   ///< Time constant of the residual low-pass [s].
  double epsilon = 0.6;             ///< Adaptive-threshold gain ε, ≥ 0.
  double theta_m_s = 0.012;         ///< Fixed part θ of the threshold [m/s], > 0.
  double window_s = 3.0;            ///< Max-hold window N_W·T of the threshold [s].
  int confirm_samples = 20;         ///< N_c consecutive samples above threshold.
  double warmup_s = 5.0;            ///< No decision before this time [s].
  double isolation_window_s = 5.0;  ///< ± window matching component flags [s].
  // Component level (DESIGN §5).
  double component_filter_s = 0.5;          ///< Low-pass τ of R1–R4, R6 [s].
  double gps_filter_s = 1.0;                ///< Low-pass τ of R5, in fix time [s].
  double ir_threshold_m = 0.03;             ///< R1, R6.
  double wheel_gyro_threshold_rad_s = 0.3;  ///< R2.
  double increment_threshold_m_s = 0.02;    ///< R3, R4.
  double increment_window_s = 2.0;          ///< W of R3, R4 [s].
  double gps_threshold_m_s = 0.03;          ///< R5.
};

}  // namespace fdi::scenario
