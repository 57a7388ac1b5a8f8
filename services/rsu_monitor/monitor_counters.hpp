#pragma once

#include <cstdint>

namespace fdi::services {

/// What the RSU monitor counted (published in FleetStatus and logged at exit).
struct MonitorCounters {
  std::uint64_t samples = 0;            ///< Accepted samples.
  std::uint64_t frames = 0;             ///< Frames given to the pipeline.
  std::uint64_t incomplete_frames = 0;  ///< Of which some vehicle was missing.
  std::uint64_t late = 0;               ///< Samples for a tick already assembled.
  std::uint64_t duplicate = 0;          ///< A second sample of one vehicle and tick.
  std::uint64_t unknown = 0;            ///< Samples of a vehicle id outside the roster.
  std::uint64_t foreign_writer = 0;     ///< Samples of a second writer claiming a vehicle.
  std::uint64_t invalid = 0;            ///< Samples with an impossible tick or time.
  std::uint64_t ahead = 0;              ///< Samples of a tick ahead of the platoon's schedule.
  std::uint64_t unscheduled = 0;        ///< Samples before any tick 0 was announced.
  std::uint64_t suppressed_events = 0;  ///< Events of a silent vehicle not published.
  std::uint64_t bridged_samples = 0;    ///< Missing samples bridged by GapBridge.
  std::uint64_t alarms_published = 0;
  /// Pieces of a vehicle its RSU's radio does not reach (a motorway's emulated range).
  std::uint64_t out_of_range = 0;
};

}  // namespace fdi::services
