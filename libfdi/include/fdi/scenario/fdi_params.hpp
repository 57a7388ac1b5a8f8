#pragma once

#include <array>

namespace fdi::scenario {

/// Detector parameters of a scenario's optional `fdi:` section (DESIGN §6–§7 defaults).
struct FdiParams {
  // System level (spacing residual bank).
  double pole_s = -2.0;             ///< λ of every residual generator [1/s], < 0.
  double residual_filter_s = 0.5;   ///< Time constant of the residual low-pass [s].
  double epsilon = 0.6;             ///< Adaptive-threshold gain ε, ≥ 0.
  double theta_m_s = 0.012;         ///< Fixed part θ of the threshold [m/s], > 0.
  double window_s = 3.0;            ///< Max-hold window N_W·T of the threshold [s].
  int confirm_samples = 20;         ///< N_c consecutive samples above threshold, 1..100000.
  double warmup_s = 5.0;            ///< No decision in the first warmup_s of frames [s].
  double isolation_window_s = 5.0;  ///< ± window matching component flags [s].
  // Component level (DESIGN §5).
  double component_filter_s = 0.5;          ///< Low-pass τ of R1–R4, R6 [s].
  double gps_filter_s = 1.0;                ///< Low-pass τ of R5, in fix time [s].
  double ir_threshold_m = 0.03;             ///< R1, R6.
  double wheel_gyro_threshold_rad_s = 0.3;  ///< R2.
  double increment_threshold_m_s = 0.02;    ///< R3, R4.
  double increment_window_s = 2.0;          ///< W of R3, R4 [s].
  double gps_threshold_m_s = 0.03;          ///< R5.

  /// @throws fdi::FieldError naming the scenario key of the first value that breaks its rule
  ///         (kFdiKeys), e.g. "fdi.component.gps_filter_s must be positive (got 0)".
  void Validate() const;
};

/// The rule a numeric parameter obeys.
enum class ValueRule { kNegative, kPositive, kNonNegative };

/// One numeric key of the `fdi:` section: its path in the scenario file, its field and rule.
struct FdiKey {
  const char* section;  ///< "fdi" or "fdi.component".
  const char* name;     ///< The key within the section.
  double FdiParams::*field;
  ValueRule rule;
};

/// Every numeric key of `fdi:` and `fdi.component:` (docs/FORMATS.md, "Scenario files"); the
/// scenario loader reads exactly these, and Validate() checks them. `fdi.confirm_samples` is the
/// one integer key and is read and checked on its own.
inline constexpr std::array<FdiKey, 15> kFdiKeys = {{
    {"fdi", "pole_s", &FdiParams::pole_s, ValueRule::kNegative},
    {"fdi", "residual_filter_s", &FdiParams::residual_filter_s, ValueRule::kPositive},
    {"fdi", "epsilon", &FdiParams::epsilon, ValueRule::kNonNegative},
    {"fdi", "theta_m_s", &FdiParams::theta_m_s, ValueRule::kPositive},
    {"fdi", "window_s", &FdiParams::window_s, ValueRule::kPositive},
    {"fdi", "warmup_s", &FdiParams::warmup_s, ValueRule::kNonNegative},
    {"fdi", "isolation_window_s", &FdiParams::isolation_window_s, ValueRule::kPositive},
    {"fdi.component", "filter_s", &FdiParams::component_filter_s, ValueRule::kPositive},
    {"fdi.component", "gps_filter_s", &FdiParams::gps_filter_s, ValueRule::kPositive},
    {"fdi.component", "ir_m", &FdiParams::ir_threshold_m, ValueRule::kPositive},
    {"fdi.component", "wheel_gyro_rad_s", &FdiParams::wheel_gyro_threshold_rad_s,
     ValueRule::kPositive},
    {"fdi.component", "increment_m_s", &FdiParams::increment_threshold_m_s, ValueRule::kPositive},
    {"fdi.component", "increment_window_s", &FdiParams::increment_window_s, ValueRule::kPositive},
    {"fdi.component", "gps_m_s", &FdiParams::gps_threshold_m_s, ValueRule::kPositive},
    {"fdi", "confirm_samples", nullptr, ValueRule::kPositive},
}};

}  // namespace fdi::scenario
