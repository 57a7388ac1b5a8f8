#pragma once

namespace fdi::services {

/// A platoon's monitor is called silent after this long without a FleetStatus of that platoon:
/// by the terminal's status line and its log (once), and by the web console
/// (WebHubOptions::monitor_timeout_s, its default).
inline constexpr double kMonitorSilentAfter_s = 2.0;

}  // namespace fdi::services
