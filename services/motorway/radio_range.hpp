#pragma once

#include "motorway_file.hpp"

namespace fdi::motorway {

/// Which vehicles of a motorway platoon one RSU's radio reaches at a time of the run: vehicle i
/// while |its road position − the RSU's| ≤ the RSU's range (the plan's rule, PlanMotorway).
/// Outside the lab (one machine, no emulated radio) the RSU monitor drops the pieces of a
/// vehicle it does not reach, as the radio would not carry them.
class RadioRange {
 public:
  RadioRange(const MotorwayPlatoon& platoon, const Rsu& rsu) : platoon_(platoon), rsu_(rsu) {}
  bool Reaches(int vehicle, double t_s) const;
  /// Every vehicle of the platoon.
  bool ReachesAll(double t_s) const;

 private:
  MotorwayPlatoon platoon_;
  Rsu rsu_;
};

}  // namespace fdi::motorway
