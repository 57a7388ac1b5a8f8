#pragma once

#include <array>
#include <string_view>
#include <vector>

#include "fdi/common/state_archive.hpp"
#include "fdi/residual/component_table.hpp"
#include "fdi/residual/low_pass_filter.hpp"
#include "fdi/residual/sensor_validator.hpp"
#include "fdi/sim/fault.hpp"
#include "fdi/sim/local_tangent_plane.hpp"
#include "fdi/sim/sensor_sample.hpp"

namespace fdi::residual {

/// Options of VehicleComponentResiduals. Defaults: DESIGN §5/§7 and a 3-vehicle platoon of §7.
struct ComponentResidualOptions {
  double period_s = 0.01;
  double wheel_radius_m = 0.033;
  double wheelbase_m = 0.16;
  double origin_lat_deg = 45.75, origin_lon_deg = 21.23;
  double filter_s = 0.5;               ///< Low-pass τ of R1–R4, R6 [s].
  double gps_filter_s = 1.0;           ///< Low-pass τ of R5, in fix time [s].
  double increment_window_s = 2.0;     ///< W of R3, R4 [s].
  double course_baseline_s = 1.0;      ///< Fixes this far apart give the course θ̂ of R5 [s].
  double min_course_speed_m_s = 0.05;  ///< Below it the course is undefined: R5 not updated.
  /// A reading bit-identical this many samples in a row is stuck (0: never). GPS: fixes.
  int stuck_samples = 50;
  int gps_stuck_fixes = 5;
  // Physical ranges: a reading outside is refused (DataStatus::kOutOfRange).
  double ir_max_m = 5.0;
  double wheel_max_rad_s = 300.0;
  double gyro_max_rad_s = 20.0;
  double accel_max_m_s2 = 30.0;
  double gps_max_distance_m = 50000.0;  ///< From the origin.
};

/// Computes R1–R6 of one vehicle every sample, filtered, from its own sensors and the RSU's
/// roadside spacings. A reading that fails its SensorValidator never enters a filter: the
/// residuals that use it hold their state and are marked not updated for that sample (R3/R4
/// until the window W no longer contains the bad sample). Step() allocates nothing.
class VehicleComponentResiduals {
 public:
  struct Residual {
    bool present = false;  ///< The vehicle has the sensors (R1: not on the leader, R6: not last).
    bool updated = false;  ///< A valid new value this sample.
    double value = 0.0;    ///< Filtered residual (meaningful once it has been updated).
    double raw = 0.0;      ///< Unfiltered value of this sample.
    /// What changes sample by sample (`present` comes from the constructor).
    template <class Archive>
    void SerializeState(Archive& ar) {
      ar(updated, value, raw);
    }
  };

  VehicleComponentResiduals(const ComponentResidualOptions& options, bool has_front, bool has_rear);

  /// @param z_front roadside spacing to the vehicle ahead (NaN if none or refused).
  /// @param z_rear roadside spacing to the vehicle behind (NaN if none or refused).
  void Step(const sim::SensorSample& s, double z_front, double z_rear);

  const std::array<Residual, kComponentResidualCount>& residuals() const { return residuals_; }
  /// The validity of the last reading of a monitored sensor (kValid for an absent one).
  DataStatus data_status(sim::Component c) const;

  /// The mutable state for pipeline::SavePipelineState (the options, which residuals the
  /// vehicle has, the validators' ranges, the local plane and the rings' lengths come from the
  /// constructor).
  template <class Archive>
  void SerializeState(Archive& ar) {
    const auto fixes = static_cast<long long>(fix_ring_.size());
    ar(residuals_, filters_, validators_, gps_lat_validator_, gps_lon_validator_, gps_status_,
       v_right_ring_, v_left_ring_, accel_ring_,
       state::InRange(ring_head_, 0, window_samples_, "increment ring head"),
       state::InRange(ring_filled_, 0, window_samples_ + 1, "increment ring fill"), accel_integral_,
       fix_ring_, state::InRange(fix_head_, 0, fixes - 1, "fix ring head"),
       state::InRange(fix_filled_, 0, fixes, "fix ring fill"), v_hat_sum_,
       state::Count(v_hat_count_, "encoder speed count"), v_hat_clean_);
  }

 private:
  void StepIncrements(double omega_left, double omega_right, double gyro, double accel,
                      bool inputs_valid);
  void StepGps(const sim::SensorSample& s, double v_hat, bool encoders_valid);

  ComponentResidualOptions o_;
  bool has_front_, has_rear_;
  std::array<Residual, kComponentResidualCount> residuals_;
  std::array<LowPassFilter, kComponentResidualCount> filters_;
  std::array<SensorValidator, kMonitoredSensorCount> validators_;  // as kMonitoredSensorTable
  SensorValidator gps_lat_validator_, gps_lon_validator_;
  DataStatus gps_status_ = DataStatus::kValid;
  sim::LocalTangentPlane plane_;

  // R3/R4: rings of the last W+1 samples of v̂_R, v̂_L and a.
  int window_samples_;
  std::vector<double> v_right_ring_, v_left_ring_, accel_ring_;
  int ring_head_ = 0, ring_filled_ = 0;
  double accel_integral_ = 0.0;  // trapezoid ∫ a over the window

  // R5: the fixes of the last course_baseline_s (east, north, t), encoder speed since the
  // previous fix.
  struct Fix {
    double east, north, t;
    template <class Archive>
    void SerializeState(Archive& ar) {
      ar(east, north, t);
    }
  };
  std::vector<Fix> fix_ring_;
  int fix_head_ = 0, fix_filled_ = 0;
  double v_hat_sum_ = 0.0;
  int v_hat_count_ = 0;
  bool v_hat_clean_ = true;
};

}  // namespace fdi::residual
