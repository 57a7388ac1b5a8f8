#include "clock_watch.hpp"

#include <spdlog/fmt/fmt.h>

#include <cmath>

namespace fdi::services {

ClockWatch::ClockWatch(int vehicles)
    : hosts_(static_cast<std::size_t>(vehicles > 0 ? vehicles : 0)) {}

bool ClockWatch::faulty(int vehicle) const {
  return vehicle >= 0 && static_cast<std::size_t>(vehicle) < hosts_.size() &&
         hosts_[static_cast<std::size_t>(vehicle)].raised;
}

void ClockWatch::Observe(const std::vector<PeerClock>& peers, double t_s, Clock::time_point now,
                         std::vector<decision::FdiEvent>* changes) {
  using decision::EventType;
  const auto seconds = [](double ns) { return 1e-9 * ns; };
  for (const PeerClock& p : peers) {
    if (p.vehicle < 0 || static_cast<std::size_t>(p.vehicle) >= hosts_.size() ||
        !std::isfinite(p.host_offset_ns)) {
      continue;
    }
    Host& h = hosts_[static_cast<std::size_t>(p.vehicle)];
    if (h.known && p.heard == h.heard) continue;  // the same answer again
    std::string why;
    const double uncertainty_ns = std::isfinite(p.uncertainty_ns) ? p.uncertainty_ns : 0.0;
    const double allowed_s = kStepS + seconds(uncertainty_ns + h.uncertainty_ns);
    if (h.known && h.answers >= kWarmUpAnswers &&
        std::abs(seconds(p.host_offset_ns - h.offset_ns)) > allowed_s) {
      h.stepped = true;
      h.last_step = now;
      why = fmt::format(
          "vehicle {}'s host clock stepped by {:+.3f} s (now {:+.3f} s off the platoon clock); "
          "the platoon's ticks do not follow it, that host's timestamps do",
          p.vehicle, seconds(p.host_offset_ns - h.offset_ns), seconds(p.host_offset_ns));
    }
    const bool beyond = std::abs(seconds(p.host_offset_ns)) > kMaxHostOffsetS;
    if (beyond && !h.beyond) {
      why = fmt::format(
          "vehicle {}'s host clock is {:+.3f} s off the platoon clock, beyond ±{} s: synchronise "
          "that host (chrony or NTP)",
          p.vehicle, seconds(p.host_offset_ns), kMaxHostOffsetS);
    }
    h.beyond = beyond;
    h.known = true;
    ++h.answers;
    h.offset_ns = p.host_offset_ns;
    h.uncertainty_ns = uncertainty_ns;
    h.heard = p.heard;
    if (!why.empty()) {
      h.raised = true;
      changes->push_back(
          decision::CommunicationChange(t_s, EventType::kClockFault, p.vehicle, why));
    }
  }
  for (std::size_t v = 0; v < hosts_.size(); ++v) {
    Host& h = hosts_[v];
    if (h.stepped && now - h.last_step >= std::chrono::duration<double>(kSettleS)) {
      h.stepped = false;
    }
    if (h.raised && !h.stepped && !h.beyond) {
      h.raised = false;
      changes->push_back(decision::CommunicationChange(
          t_s, EventType::kClockRestored, static_cast<int>(v),
          fmt::format("vehicle {}'s host clock is steady again, {:+.3f} s off the platoon clock", v,
                      1e-9 * h.offset_ns)));
    }
  }
}

}  // namespace fdi::services
