#pragma once

#include <cstdint>
#include <string>

#include "alarm_board.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {

/// The AlarmEntry object of the web API (web/API.md): one alarm as the board shows it.
std::string AlarmEntryJson(const BoardEntry& e);

/// The StatusPoint object of the web API: one FleetStatus, NaN as null.
std::string StatusPointJson(const msg::FleetStatus& s, std::int64_t received_unix_ms);

/// {"error": message, "status": status}.
std::string ErrorJson(int status, const std::string& message);

}  // namespace fdi::services
