#pragma once

#include <cstdint>
#include <limits>
#include <string>

namespace fdi::services {

/// What the first sample of a vehicle heard again after a silence says of that silence.
/// The communication alarm is raised at the silence timeout, before anything is known; a
/// starved or stalled agent, a stream stuck between writer and reader and a dead agent look
/// the same then. The sample that ends the silence tells them apart (communication
/// alarms under heavy CPU load with no fault):
/// - its tick was *written* late against the platoon's schedule: the agent was behind (stalled,
///   starved of CPU, or waiting for a neighbour), nothing was on the network to lose;
/// - its writer's sequence numbers skipped: samples were written meanwhile and never arrived;
/// - it was written on time and *arrived* late: delivery was delayed;
/// - ticks were skipped with no number skipped: the agent did not write them (an agent more
///   than 2 s behind its schedule simulates ticks without publishing them);
/// - a new writer took the vehicle over: its agent was restarted.
/// What each sample says of its delivery (VehicleLiveness reads it only at a silence's end):
struct SampleDelivery {
  static constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  /// When the sample was written (its DDS source timestamp) minus when its tick was due on the
  /// platoon's schedule [s]; NaN: unknown (no schedule or no timestamp). Across hosts it holds
  /// the clocks' offset too (NTP leaves milliseconds).
  double written_late_s = kUnknown;
  double latency_s = kUnknown;  ///< Arrival minus writing, one way [s]; NaN: unknown.
  std::uint64_t lost = 0;       ///< Sequence numbers written meanwhile that never arrived.
  bool new_writer = false;      ///< The first sample of a writer that took the vehicle over.
};
/// The sample that ends a silence, what its delivery says and where the silence lies.
struct ReturnEvidence : SampleDelivery {
  std::int64_t last_tick = -1;  ///< The newest tick heard before the silence.
  std::int64_t tick = -1;       ///< The tick of the sample that ends it.
  double silent_s = kUnknown;   ///< The silence on this monitor's clock [s].
};

enum class SilenceCause {
  kAgentBehind,      ///< Its tick written late: the agent, not the network.
  kAgentSkipped,     ///< Ticks with no sequence number: the agent did not publish them.
  kLostInDelivery,   ///< Written meanwhile, never arrived.
  kDelayedDelivery,  ///< Written on time, arrived late.
  kAgentRestarted,   ///< A new writer took the vehicle over.
  kUnexplained,      ///< None of the above shows (e.g. no schedule known yet).
};
inline constexpr int kSilenceCauses = 6;

/// The cause of a silence from the sample that ends it. `late_s` is how late a tick may be
/// written, or arrive, and still count as on time (the RSU monitor: half its silence timeout;
/// an agent writes a tick up to its neighbour wait, 0.1 s, after it is due).
SilenceCause ClassifySilence(const ReturnEvidence& e, double late_s);
/// The cause's short name for logs and metrics: agent_behind, agent_skipped, lost_in_delivery,
/// delayed_delivery, agent_restarted, unexplained.
const char* SilenceCauseName(SilenceCause c);
/// For the restoration's message: why vehicle was silent, with the evidence's figures, e.g.
/// "its agent was behind its schedule: tick 1235 was written 0.512 s after it was due (the
/// agent stalled or was starved of CPU; not the network)".
std::string DescribeSilence(SilenceCause c, const ReturnEvidence& e);

}  // namespace fdi::services
