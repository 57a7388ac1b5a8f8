#pragma once

namespace fdi::sim {

/// Latitude/longitude ↔ local east/north metres around an origin, with the WGS-84 radii of
/// eq. 8–9 as corrected in DESIGN §3.1: x = (φ − φ0)·R_φ0·cos λ0, y = (λ − λ0)·R_λ0, where
/// φ is longitude, λ latitude, R_φ0 = a/√(1 − e² sin² λ0) (prime vertical) and
/// R_λ0 = a(1 − e²)/(1 − e² sin² λ0)^{3/2} (meridian). Exact inverse of each other.
class LocalTangentPlane {
 public:
  static constexpr double kSemiMajorAxis_m = 6378137.0;
  static constexpr double kEccentricitySquared = 6.69437999014e-3;

  LocalTangentPlane(double lat0_deg, double lon0_deg);

  void ToLatLon(double east_m, double north_m, double* lat_deg, double* lon_deg) const;
  void ToEastNorth(double lat_deg, double lon_deg, double* east_m, double* north_m) const;

  double prime_vertical_radius_m() const { return r_phi_; }
  double meridian_radius_m() const { return r_lambda_; }

 private:
  double lat0_deg_, lon0_deg_;
  double r_phi_, r_lambda_, cos_lat0_;
};

}  // namespace fdi::sim
