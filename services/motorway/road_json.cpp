#include "road_json.hpp"

#include <cmath>

namespace fdi::motorway {

nlohmann::json RoadJson(const Motorway& m) {
  nlohmann::json j{
      {"name", m.name}, {"road_length_m", m.road_length_m}, {"duration_s", m.duration_s}};
  j["rsus"] = nlohmann::json::array();
  for (const Rsu& r : m.rsus) {
    j["rsus"].push_back({{"name", r.name}, {"position_m", r.position_m}, {"range_m", r.range_m}});
  }
  j["platoons"] = nlohmann::json::array();
  for (const MotorwayPlatoon& p : m.platoons) {
    nlohmann::json speed = nlohmann::json::array();
    for (const SpeedSegment& s : p.speed) {
      speed.push_back({{"until_s", std::isfinite(s.until_s) ? nlohmann::json(s.until_s) : nullptr},
                       {"speed_m_s", s.speed_m_s}});
    }
    j["platoons"].push_back({{"platoon", p.platoon},
                             {"vehicles", p.vehicles},
                             {"start_m", p.start_m},
                             {"gap_m", p.gap_m},
                             {"speed", speed}});
  }
  return j;
}

}  // namespace fdi::motorway
