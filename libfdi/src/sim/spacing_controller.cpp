#include "fdi/sim/spacing_controller.hpp"

#include <cmath>

namespace fdi::sim {

SpacingController::SpacingController(double gain_ahead, double gain, bool has_front, bool has_rear,
                                     double wheel_radius_m)
    : gain_ahead_(gain_ahead),
      gain_(gain),
      has_front_(has_front),
      has_rear_(has_rear),
      wheel_radius_m_(wheel_radius_m) {}

double SpacingController::Hold(double reading, double* last) const {
  if (std::isfinite(reading)) *last = reading;
  return *last;
}

double SpacingController::Command(const SensorSample& s, double d_star) {
  if (!initialised_) {
    // Until a first finite reading arrives, assume the platoon is where it should be.
    last_front_ = last_rear_ = d_star;
    last_left_ = last_right_ = s.v_ref_m_s / wheel_radius_m_;
    initialised_ = true;
  }
  const double v_hat =
      wheel_radius_m_ *
      (Hold(s.wheel_left_rad_s, &last_left_) + Hold(s.wheel_right_rad_s, &last_right_)) / 2.0;
  double u = -gain_ * (v_hat - s.v_ref_m_s);
  if (has_front_) u += gain_ahead_ * (Hold(s.ir_front_m, &last_front_) - d_star);
  if (has_rear_) u -= gain_ * (Hold(s.ir_rear_m, &last_rear_) - d_star);
  return u;
}

}  // namespace fdi::sim
