#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "alarm_board.hpp"
#include "alarm_store.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {

/// The AlarmEntry object of the web API (web/API.md): one alarm as the board shows it.
std::string AlarmEntryJson(const BoardEntry& e);

/// What a StatusPoint carries: everything (the live status: each vehicle's `net`, the
/// `network` object), or only what the plots draw (trend points: the network figures are the
/// latest only, which keeps a 300 s trend of 20 vehicles at 5 Hz near 4 MB instead of 7).
enum class StatusDetail { kFull, kPlotted };

/// The console's own host clock against a platoon's clock (NaN: not known).
struct ConsoleClock {
  double offset_ms = std::numeric_limits<double>::quiet_NaN();
  double uncertainty_ms = std::numeric_limits<double>::quiet_NaN();
};

/// The StatusPoint object of the web API: one FleetStatus, NaN as null; with the full detail
/// the console's own clock (network.console_clock_offset_ms, _uncertainty_ms).
std::string StatusPointJson(const msg::FleetStatus& s, std::int64_t received_unix_ms,
                            StatusDetail detail = StatusDetail::kFull,
                            const ConsoleClock& console = {});

/// A platoon's FleetStatus in the terms of the fleet list (web/API.md, PlatoonSummary): its
/// time, monitor run, vehicles by state, the worst component ratio, frames.
std::string PlatoonSummaryJson(const msg::FleetStatus& s);

/// The JSON line of one stored change: the fields of `fdi diagnose --events`, then alarm_id,
/// state, seq, monitor_run, platoon, id, received_unix_ms, acknowledged, ack_operator (the rows
/// of GET /api/history and of `host_console history --json`).
std::string ChangeJsonLine(const StoredChange& c);

/// {"error": message, "status": status}.
std::string ErrorJson(int status, const std::string& message);

}  // namespace fdi::services
