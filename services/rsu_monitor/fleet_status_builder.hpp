#pragma once

#include <cstdint>
#include <functional>

#include "fdi/pipeline/fdi_pipeline.hpp"
#include "fdi/services/platoon_clock.hpp"
#include "fdiPubSubTypes.h"
#include "monitor_counters.hpp"
#include "network_stats.hpp"

namespace fdi::services {

/// A vehicle whose worst component ratio |R̄|/threshold exceeds this is WARN: the margin
/// DESIGN §6 keeps fault-free residuals under.
inline constexpr double kWarnRatio = 0.7;

/// The monitor's FleetStatus (fdi/fleet_status, ~10 Hz) from the pipeline's snapshot: the
/// spacings with d* and its plot band, every r_j with TA_j and its name, every vehicle's
/// component ratios (named after libfdi's component table) and state, and the monitor's
/// counters, and the network figures: each vehicle's loss and latency (NetworkStats), the
/// frames of the window and how latency is measured (kLatencyMethod). Vehicle state: STALE if
/// silent, ERROR if a component flag is up, WARN above kWarnRatio, else OK. No DDS.
class FleetStatusBuilder {
 public:
  /// `monitor_run` and `started_unix_ms` name this run of the monitor in every status.
  FleetStatusBuilder(int platoon, const pipeline::FdiPipeline& pipeline,
                     const std::string& monitor_run, std::int64_t started_unix_ms);
  /// The status after frame `tick`. `stale(v)`: vehicle v is silent; `links[v]`: its network
  /// figures (missing ones: NaN, 0); `frames`: the frames of the window of `window_s`.
  msg::FleetStatus& Build(std::int64_t tick, const std::function<bool(int)>& stale,
                          const MonitorCounters& counters, const std::vector<LinkStats>& links,
                          const FrameWindow& frames, double window_s);
  /// The platoon clocks as the monitor sees them, for the statuses from now on: its own host's
  /// offset and uncertainty, and each answering agent's (VehicleStatus.host_clock_offset_ms …,
  /// NaN and stratum −1 for a vehicle that did not answer).
  void SetClocks(const ClockView& clocks);
  /// The monitoring run the statuses name from now on (a motorway's handover continues the
  /// sender's, a claim starts one).
  void SetRun(const std::string& monitor_run) { status_.monitor_run(monitor_run); }
  /// The roadside unit responsible (FleetStatus.rsu).
  void SetRsu(const std::string& rsu) { status_.rsu(rsu); }

 private:
  const pipeline::FdiPipeline& pipeline_;
  msg::FleetStatus status_;
};

}  // namespace fdi::services
