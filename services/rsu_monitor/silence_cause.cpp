#include "silence_cause.hpp"

#include <spdlog/fmt/fmt.h>

namespace fdi::services {

SilenceCause ClassifySilence(const ReturnEvidence& e, double late_s) {
  if (e.new_writer) return SilenceCause::kAgentRestarted;
  // NaN compares false: an unknown figure shows nothing.
  if (e.written_late_s > late_s) return SilenceCause::kAgentBehind;
  if (e.lost > 0) return SilenceCause::kLostInDelivery;
  if (e.latency_s > late_s) return SilenceCause::kDelayedDelivery;
  if (e.last_tick >= 0 && e.tick - e.last_tick > 1) return SilenceCause::kAgentSkipped;
  return SilenceCause::kUnexplained;
}

const char* SilenceCauseName(SilenceCause c) {
  switch (c) {
    case SilenceCause::kAgentBehind:
      return "agent_behind";
    case SilenceCause::kAgentSkipped:
      return "agent_skipped";
    case SilenceCause::kLostInDelivery:
      return "lost_in_delivery";
    case SilenceCause::kDelayedDelivery:
      return "delayed_delivery";
    case SilenceCause::kAgentRestarted:
      return "agent_restarted";
    case SilenceCause::kUnexplained:
      break;
  }
  return "unexplained";
}

std::string DescribeSilence(SilenceCause c, const ReturnEvidence& e) {
  switch (c) {
    case SilenceCause::kAgentBehind:
      return fmt::format(
          "its agent was behind its schedule: tick {} was written {:.3f} s after it was due (the "
          "agent stalled, was starved of CPU or waited for a neighbour; not the network)",
          e.tick, e.written_late_s);
    case SilenceCause::kAgentSkipped:
      return fmt::format(
          "its agent published nothing for ticks {}..{} (no sequence number is missing: an agent "
          "far behind its schedule simulates ticks without publishing them; not the network)",
          e.last_tick + 1, e.tick - 1);
    case SilenceCause::kLostInDelivery:
      return fmt::format(
          "{} sample(s) its agent wrote meanwhile never arrived (lost between its writer and this "
          "monitor: the network, or a reader that fell behind the writer's history)",
          e.lost);
    case SilenceCause::kDelayedDelivery:
      return fmt::format(
          "tick {} was written on time and arrived {:.3f} s later (delayed between its writer and "
          "this monitor: the network, or this monitor's reception)",
          e.tick, e.latency_s);
    case SilenceCause::kAgentRestarted:
      return "a new writer took the vehicle over (its agent was restarted)";
    case SilenceCause::kUnexplained:
      break;
  }
  return "no cause shows in its first sample back";
}

}  // namespace fdi::services
