#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace fdi::model {

/// Where the platoon starts on the globe; GPS readings are produced relative to it.
struct GeoOrigin {
  double lat_deg = 45.75;    ///< λ0 of DESIGN §7, degrees north, in [-89, 89].
  double lon_deg = 21.23;    ///< Degrees east, in [-180, 180].
  double heading_deg = 0.0;  ///< Initial heading θ0 from the east (x) axis, counter-clockwise.
};

/// Physical and control parameters of a platoon (DESIGN §3.1, §7). Vehicle 0 is the leader,
/// indices grow upstream. Per-vehicle vectors have one entry per vehicle.
///
/// Defaults (DESIGN §7): 3 vehicles, L_i = 0.25 m, k_i = 1, τ_i = 0.20 s, t_h = 2.0 s,
/// Δd = 0.10 m, v_c = 0.20 m/s, wheel radius 0.033 m, wheelbase 0.16 m, origin 45.75° N.
struct PlatoonParams {
  std::vector<double> length_m{0.25, 0.25, 0.25};   ///< L_i [m], > 0.
  std::vector<double> gains{1.0, 1.0, 1.0};         ///< k_i [1/s], > 0.
  std::vector<double> engine_tau_s{0.2, 0.2, 0.2};  ///< τ_i [s], > 0.
  double headway_s = 2.0;                           ///< t_h [s], ≥ 0.
  double min_gap_m = 0.10;                          ///< Δd [m], > 0.
  double cruise_speed_m_s = 0.20;                   ///< v_c [m/s], ≥ 0.
  double wheel_radius_m = 0.033;                    ///< r [m], > 0.
  double wheelbase_m = 0.16;                        ///< d [m], > 0.
  GeoOrigin origin;

  /// Parameters of DESIGN §7 for `n` vehicles (every per-vehicle entry equal).
  /// @throws fdi::InvalidArgument if n < 2.
  static PlatoonParams Uniform(int n);

  /// Number of vehicles n (the size of the per-vehicle vectors).
  int vehicles() const { return static_cast<int>(gains.size()); }

  /// Desired spacing d* = t_h·v_ref + Δd of the constant-time-headway policy (eq. 13).
  double DesiredGap(double v_ref_m_s) const { return headway_s * v_ref_m_s + min_gap_m; }

  /// Checks every field.
  /// @throws fdi::InvalidArgument naming the first bad field, e.g. "platoon.gains[2] must be
  ///         positive (got -1)".
  void Validate() const;
};

/// Unequal controller gains (a campaign's `gain_spreads`): each k_i multiplied by 1 + s·u_i,
/// u_i uniform in [−1, 1), drawn from `seed` and i alone (splitmix64, the same on every
/// platform and for any number of jobs). s = 0 leaves the gains as they are.
/// @throws fdi::InvalidArgument unless 0 ≤ spread < 1 (every gain stays positive).
void SpreadGains(double spread, std::uint64_t seed, PlatoonParams* platoon);

}  // namespace fdi::model
