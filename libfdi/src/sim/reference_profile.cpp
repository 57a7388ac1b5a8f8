#include "fdi/sim/reference_profile.hpp"

#include <cmath>

namespace fdi::sim {

double ReferenceProfile::SpeedAt(double t) const {
  double v = cruise_;
  for (const SpeedProfileSegment& s : segments_) {
    const double dt = t - s.start_s;
    if (dt < 0.0) continue;
    switch (s.kind) {
      case SpeedProfileSegment::Kind::kSpeedDip:
        if (dt <= s.duration_s) {
          v -= s.magnitude * 0.5 * (1.0 - std::cos(2.0 * M_PI * dt / s.duration_s));
        }
        break;
      case SpeedProfileSegment::Kind::kStep:
        v += s.magnitude;
        break;
      case SpeedProfileSegment::Kind::kSinusoid:
        if (dt <= s.duration_s) v += s.magnitude * std::sin(2.0 * M_PI * dt / s.period_s);
        break;
    }
  }
  return v;
}

double RoadProfile::CurvatureAt(double s) const {
  double kappa = 0.0;
  for (const RoadArc& a : arcs_) {
    if (s >= a.start_m && s < a.start_m + a.length_m) kappa += a.curvature_1_m;
  }
  return kappa;
}

}  // namespace fdi::sim
