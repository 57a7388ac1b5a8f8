#include "radio_range.hpp"

#include <cmath>

namespace fdi::motorway {

bool RadioRange::Reaches(int vehicle, double t_s) const {
  if (vehicle < 0 || vehicle >= platoon_.vehicles) return false;
  return std::abs(platoon_.PositionAt(vehicle, t_s) - rsu_.position_m) <= rsu_.range_m;
}

bool RadioRange::ReachesAll(double t_s) const {
  for (int v = 0; v < platoon_.vehicles; ++v) {
    if (!Reaches(v, t_s)) return false;
  }
  return true;
}

}  // namespace fdi::motorway
