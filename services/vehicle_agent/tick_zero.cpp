#include "tick_zero.hpp"

#include <spdlog/fmt/fmt.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace fdi::services {

namespace {
// The ticks of `run` in `wall_ms` of wall clock (what a late joiner catches up).
std::int64_t TicksIn(std::int64_t wall_ms, const LocalRun& run) {
  const double period_ms = run.period_s / run.time_scale * 1000.0;
  return static_cast<std::int64_t>(static_cast<double>(wall_ms) / period_ms);
}
}  // namespace

std::int64_t RunWallMs(const LocalRun& run) {
  return static_cast<std::int64_t>(
      std::llround(static_cast<double>(run.ticks) * run.period_s / run.time_scale * 1000.0));
}

StartVerdict CheckStart(const StartAnnouncement& a, const LocalRun& run, std::int64_t now_unix_ms) {
  using Kind = StartVerdict::Kind;
  const std::string who = fmt::format("vehicle {}", a.vehicle);
  if (!(std::fabs(a.time_scale - run.time_scale) <= 1e-9 * run.time_scale)) {
    return {Kind::kRefuse, fmt::format("{} runs at time-scale {}, this agent at {}: the agents "
                                       "would drift apart (start every agent with one "
                                       "--time-scale)",
                                       who, a.time_scale, run.time_scale)};
  }
  if (!IsPlausibleEpoch(a.epoch_unix_ms)) {
    // Checked first: the differences below would overflow (cdr_fuzzer: an epoch near −2^63).
    return {Kind::kRefuse, fmt::format("{} announces tick 0 at {} Unix ms: not a time between "
                                       "2000 and 3000",
                                       who, a.epoch_unix_ms)};
  }
  const std::int64_t ahead_ms = a.epoch_unix_ms - now_unix_ms;
  if (static_cast<double>(ahead_ms) > kMaxStartLeadS * 1000.0) {
    return {Kind::kRefuse,
            fmt::format("{} puts tick 0 {:.1f} s ahead of this host's clock (at most {} s is "
                        "plausible): are the hosts' clocks synchronised?",
                        who, static_cast<double>(ahead_ms) / 1000.0, kMaxStartLeadS)};
  }
  const std::int64_t late_ms = -ahead_ms;
  if (late_ms > RunWallMs(run)) {
    return {Kind::kRefuse,
            fmt::format("{} started the run {:.1f} s ago and it lasts {:.1f} s: it is over "
                        "(or the hosts' clocks are apart)",
                        who, static_cast<double>(late_ms) / 1000.0,
                        static_cast<double>(RunWallMs(run)) / 1000.0)};
  }
  StartVerdict v;
  auto warn = [&v](const std::string& m) {
    v.kind = Kind::kAdoptWithWarning;
    v.message += (v.message.empty() ? "" : "; ") + m;
  };
  if (a.ticks != run.ticks) {
    warn(fmt::format("{} runs {} ticks, this agent {}: they stop apart", who, a.ticks, run.ticks));
  }
  // Only an announcement of a tick 0 still ahead was written just now; a late joiner gets a
  // stored one (TRANSIENT_LOCAL), stamped when it was first written.
  const std::int64_t offset_ms = a.received_unix_ms - a.source_unix_ms;
  if (late_ms <= 0 && std::llabs(offset_ms) > kClockWarnMs) {
    warn(
        fmt::format("{}'s announcement was stamped {} ms {} than this host received it: clock "
                    "offset plus network delay, by which the agents' ticks are apart "
                    "(synchronise the hosts' clocks)",
                    who, std::llabs(offset_ms), offset_ms > 0 ? "earlier" : "later"));
  }
  if (late_ms > 0) {
    warn(fmt::format("joining {:.2f} s after tick 0: catching up {} ticks (their samples late)",
                     static_cast<double>(late_ms) / 1000.0, TicksIn(late_ms, run)));
  }
  return v;
}

StartVerdict CheckEpochOption(std::int64_t epoch_unix_ms, const LocalRun& run,
                              std::int64_t now_unix_ms) {
  using Kind = StartVerdict::Kind;
  if (!IsPlausibleEpoch(epoch_unix_ms)) {
    return {Kind::kRefuse,
            fmt::format("--epoch {} is not a time between 2000 and 3000 in Unix milliseconds "
                        "(now is {}; seconds need three more digits)",
                        epoch_unix_ms, now_unix_ms)};
  }
  const std::int64_t ahead_ms = epoch_unix_ms - now_unix_ms;
  if (-ahead_ms > RunWallMs(run)) {
    return {Kind::kRefuse,
            fmt::format("--epoch {} started the run {:.1f} s ago and it lasts {:.1f} s: it is "
                        "over (or this host's clock is apart)",
                        epoch_unix_ms, static_cast<double>(-ahead_ms) / 1000.0,
                        static_cast<double>(RunWallMs(run)) / 1000.0)};
  }
  if (static_cast<double>(ahead_ms) > kMaxEpochLeadS * 1000.0) {
    return {
        Kind::kRefuse,
        fmt::format("--epoch {} is {:.1f} h ahead of this host's clock (at most {:.0f} h): a "
                    "mistyped value?",
                    epoch_unix_ms, static_cast<double>(ahead_ms) / 3.6e6, kMaxEpochLeadS / 3600.0)};
  }
  if (static_cast<double>(ahead_ms) > kMaxStartLeadS * 1000.0) {
    return {Kind::kAdoptWithWarning,
            fmt::format("--epoch {} is {:.1f} s ahead: waiting for tick 0", epoch_unix_ms,
                        static_cast<double>(ahead_ms) / 1000.0)};
  }
  if (ahead_ms < 0) {
    return {Kind::kAdoptWithWarning,
            fmt::format("--epoch {} was {:.2f} s ago: catching up {} ticks (their samples late)",
                        epoch_unix_ms, static_cast<double>(-ahead_ms) / 1000.0,
                        TicksIn(-ahead_ms, run))};
  }
  return {};
}

std::optional<std::string> WhyHostClockRefused(double offset_ns, double uncertainty_ns,
                                               int server) {
  const double offset_s = 1e-9 * offset_ns;
  if (std::abs(offset_s) <= kMaxHostOffsetS) return std::nullopt;
  char host[256] = "this host";
  if (gethostname(host, sizeof host) != 0) std::snprintf(host, sizeof host, "this host");
  host[sizeof host - 1] = '\0';
  return fmt::format(
      "the clock of host {} (CLOCK_REALTIME) is {:.3f} s {} the platoon clock (as vehicle {}'s "
      "agent gives it, ±{:.1f} ms): more than the ±{} s a host's clock may be off; synchronise the "
      "hosts' clocks (chrony or NTP, docs/NETWORK.md \"Clocks\") and start again",
      host, std::abs(offset_s), offset_s > 0 ? "ahead of" : "behind", server, 1e-6 * uncertainty_ns,
      kMaxHostOffsetS);
}

}  // namespace fdi::services
