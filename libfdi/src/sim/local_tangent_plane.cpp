#include "fdi/sim/local_tangent_plane.hpp"

#include <cmath>

namespace fdi::sim {
namespace {
constexpr double kDegToRad = M_PI / 180.0;
}

LocalTangentPlane::LocalTangentPlane(double lat0_deg, double lon0_deg)
    : lat0_deg_(lat0_deg), lon0_deg_(lon0_deg) {
  const double s = std::sin(lat0_deg * kDegToRad);
  const double w = 1.0 - kEccentricitySquared * s * s;
  r_phi_ = kSemiMajorAxis_m / std::sqrt(w);
  r_lambda_ = kSemiMajorAxis_m * (1.0 - kEccentricitySquared) / std::pow(w, 1.5);
  cos_lat0_ = std::cos(lat0_deg * kDegToRad);
}

void LocalTangentPlane::ToLatLon(double east_m, double north_m, double* lat_deg,
                                 double* lon_deg) const {
  *lat_deg = lat0_deg_ + north_m / r_lambda_ / kDegToRad;
  *lon_deg = lon0_deg_ + east_m / (r_phi_ * cos_lat0_) / kDegToRad;
}

void LocalTangentPlane::ToEastNorth(double lat_deg, double lon_deg, double* east_m,
                                    double* north_m) const {
  *north_m = (lat_deg - lat0_deg_) * kDegToRad * r_lambda_;
  *east_m = (lon_deg - lon0_deg_) * kDegToRad * r_phi_ * cos_lat0_;
}

}  // namespace fdi::sim
