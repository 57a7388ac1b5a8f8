#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace fdi::services {

/// The span of a plausible tick 0: Unix ms from 2000-01-01 to 3000-01-01 UTC (a value below is
/// most likely seconds, or a typo; beyond, clock arithmetic against now would overflow).
inline constexpr std::int64_t kMinEpochUnixMs = 946'684'800'000;
inline constexpr std::int64_t kMaxEpochUnixMs = 32'503'680'000'000;
/// Whether `unix_ms` lies in [kMinEpochUnixMs, kMaxEpochUnixMs].
bool IsPlausibleEpoch(std::int64_t unix_ms);

/// How far a writer's host clock may run ahead of the reader's before its ticks count as
/// early. The agents' common tick 0 already needs clocks synchronised to well under a tick
/// period (tick_zero.hpp); 1 s is far beyond what NTP leaves, and far below the lead of a
/// stream that does not follow the schedule at all.
inline constexpr double kScheduleSkewS = 1.0;

/// The platoon's tick clock as announced on fdi/platoon_start (tick_zero.hpp): tick k is
/// written at epoch + k · period_s / time_scale of wall-clock time. A vehicle's stream may run
/// late (the network, an agent catching up after a restart), never early: a tick more than
/// kScheduleSkewS ahead of the schedule was not written by an agent of this run — a rogue or
/// misconfigured publisher, or garbage — and its writer may not own a vehicle (WriterOwnership::
/// Disqualify). Plain data: times are given in Unix ms.
class PlatoonSchedule {
 public:
  /// @param period_s the scenario's tick period [simulated s], > 0.
  explicit PlatoonSchedule(double period_s);

  /// Why an announced schedule cannot be followed (a tick 0 outside the plausible span, a time
  /// scale that is not finite and positive), or nothing.
  static std::optional<std::string> WhyNotFollowable(std::int64_t epoch_unix_ms, double time_scale);
  /// Follows the schedule of tick 0 at `epoch_unix_ms` at `time_scale` simulated seconds per
  /// wall-clock second. @throws fdi::InvalidArgument where WhyNotFollowable says why not.
  void Follow(std::int64_t epoch_unix_ms, double time_scale);
  bool known() const { return known_; }
  std::int64_t epoch_unix_ms() const { return epoch_unix_ms_; }
  double time_scale() const { return time_scale_; }

  /// The tick due at `now_unix_ms` (negative before tick 0). Requires known().
  std::int64_t DueTick(std::int64_t now_unix_ms) const;
  /// How long after it was due tick `tick` was written at `written_unix_ns` (a writer's DDS
  /// source timestamp) [s]; negative: early. Across hosts it holds the clocks' offset too.
  /// Requires known().
  double WrittenLateS(std::int64_t tick, std::int64_t written_unix_ns) const;
  /// The newest tick a vehicle may have written by `now_unix_ms`: the tick due
  /// kScheduleSkewS later. Requires known().
  std::int64_t LatestPossibleTick(std::int64_t now_unix_ms) const;
  /// Whether `tick` is ahead of the schedule at `now_unix_ms` (no agent of this run wrote it).
  bool Ahead(std::int64_t tick, std::int64_t now_unix_ms) const {
    return tick > LatestPossibleTick(now_unix_ms);
  }
  /// The log line for a writer of vehicle `vehicle`'s `stream` (samples, truth; vehicle −1: the
  /// roadside's scans) that wrote `tick` ahead of the schedule at `now_unix_ms`.
  std::string AheadMessage(int vehicle, const std::string& stream, std::int64_t tick,
                           std::int64_t now_unix_ms) const;

 private:
  double period_s_;
  bool known_ = false;
  std::int64_t epoch_unix_ms_ = 0;
  double time_scale_ = 1.0;
};

}  // namespace fdi::services
