#pragma once

#include <vector>

namespace fdi::sim {

/// One term of the leader's reference-speed profile; v_ref(t) = v_c + Σ terms(t).
struct SpeedProfileSegment {
  enum class Kind {
    kSpeedDip,  ///< −depth·(1 − cos(2π(t − start)/duration))/2 on [start, start + duration].
    kStep,      ///< +delta for t ≥ start.
    kSinusoid,  ///< amplitude·sin(2π(t − start)/period) on [start, start + duration].
  };
  Kind kind = Kind::kStep;
  double start_s = 0.0;
  double duration_s = 0.0;  ///< kSpeedDip, kSinusoid.
  double magnitude = 0.0;   ///< depth_m_s (dip), delta_m_s (step), amplitude_m_s (sinusoid).
  double period_s = 0.0;    ///< kSinusoid.
};

/// The broadcast reference speed v_ref(t) (constant when there are no segments).
class ReferenceProfile {
 public:
  ReferenceProfile() = default;
  ReferenceProfile(double cruise_speed_m_s, std::vector<SpeedProfileSegment> segments)
      : cruise_(cruise_speed_m_s), segments_(std::move(segments)) {}

  double SpeedAt(double t_s) const;
  double cruise_speed_m_s() const { return cruise_; }
  const std::vector<SpeedProfileSegment>& segments() const { return segments_; }

 private:
  double cruise_ = 0.0;
  std::vector<SpeedProfileSegment> segments_;
};

/// A stretch of road of constant curvature, by arc length along the road.
struct RoadArc {
  double start_m = 0.0;
  double length_m = 0.0;
  double curvature_1_m = 0.0;  ///< κ [1/m], positive turns left (counter-clockwise).
};

/// Curvature of the road as a function of arc length s (straight where no arc covers s).
/// A vehicle at arc length s moving at v turns at the heading rate ω = κ(s)·v, so every
/// vehicle follows the same path.
class RoadProfile {
 public:
  RoadProfile() = default;
  explicit RoadProfile(std::vector<RoadArc> arcs) : arcs_(std::move(arcs)) {}

  double CurvatureAt(double s_m) const;
  const std::vector<RoadArc>& arcs() const { return arcs_; }

 private:
  std::vector<RoadArc> arcs_;
};

}  // namespace fdi::sim
