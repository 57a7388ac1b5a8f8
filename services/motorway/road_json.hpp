#pragma once

#include <nlohmann/json.hpp>

#include "motorway_file.hpp"

namespace fdi::motorway {

/// The road as the web console draws it (GET /api/motorway, services/host_console/web/API.md):
/// its name and length, the RSUs (name, position_m, range_m) and the platoons (platoon,
/// vehicles, start_m, gap_m, speed: [{until_s, speed_m_s}], the last until_s null), from which
/// vehicle i is at start_m + ∫ speed − i · gap_m at time t (MotorwayPlatoon::PositionAt).
nlohmann::json RoadJson(const Motorway& m);

}  // namespace fdi::motorway
