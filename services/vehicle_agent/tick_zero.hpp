#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "fdi/services/platoon_clock.hpp"
#include "fdi/services/platoon_schedule.hpp"

namespace fdi::services {

/// How the agents of one platoon agree on the wall-clock time of tick 0 (fdi/platoon_start).
///
/// Vehicle 0 decides: once every other agent's reader of fdi/platoon_start has matched (or the
/// discovery timeout passed), it announces tick 0 at its clock's now + the start lead. Every
/// other agent waits for an announcement and adopts it, then announces the same time under its
/// own key, so an agent started (or restarted) later finds the running schedule even when
/// vehicle 0 is gone; vehicle 0 itself adopts an announcement it finds before deciding. An
/// explicit --epoch overrides all of this (and is announced too).
///
/// The time is Unix ms of the platoon clock (PlatoonClock: kept by the agent that decides tick
/// 0, followed by the others over fdi/clock_request and fdi/clock_reply), so the hosts' own
/// clocks need not agree. CheckStart refuses what cannot be a common schedule and warns of what
/// looks like a slow network or an unsynchronised platoon clock.

/// A tick 0 announced by another agent, as received.
struct StartAnnouncement {
  int vehicle = 0;                    ///< the announcing agent
  std::int64_t epoch_unix_ms = 0;     ///< its tick 0
  double time_scale = 1.0;            ///< its run's time scale
  std::int64_t ticks = 0;             ///< its run's length
  std::int64_t source_unix_ms = 0;    ///< its clock when it wrote (DDS source timestamp)
  std::int64_t received_unix_ms = 0;  ///< this host's clock on reception
};

/// This agent's run.
struct LocalRun {
  double time_scale = 1.0;
  std::int64_t ticks = 0;
  double period_s = 0.01;  ///< simulated tick period
};

/// The outcome of CheckStart.
struct StartVerdict {
  enum class Kind {
    kAdopt,             ///< a common schedule: start on it
    kAdoptWithWarning,  ///< start on it, but `message` says what may be wrong
    kRefuse,            ///< no common schedule possible: `message` says why (exit 2)
  };
  Kind kind = Kind::kAdopt;
  std::string message;
};

/// Largest plausible distance of an announced tick 0 into the future (the start lead is at
/// most kMaxStartLeadS): beyond it the clocks disagree by that much.
inline constexpr double kMaxStartLeadS = 60.0;
/// Offset between the announcer's source timestamp and this host's reception time above which
/// the clocks (or a slow network) put the agents' ticks visibly apart.
inline constexpr std::int64_t kClockWarnMs = 50;

/// Checks `a` against this agent's run at `now_unix_ms`:
/// - refused: another time scale (the agents would drift apart at once); a tick 0 outside
///   [kMinEpochUnixMs, kMaxEpochUnixMs]; a tick 0 so far past
///   that the whole run is over; a tick 0 more than kMaxStartLeadS ahead (clocks apart).
/// - warning: another run length (the agents stop at different ticks); a reception more than
///   kClockWarnMs away from the source timestamp (clock offset + one-way delay; checked only
///   while tick 0 is ahead: a late joiner gets a stored announcement); a tick 0 already past (this
///   agent joins late and catches up, its early samples late).
StartVerdict CheckStart(const StartAnnouncement& a, const LocalRun& run, std::int64_t now_unix_ms);

/// Wall-clock length of a run [ms].
std::int64_t RunWallMs(const LocalRun& run);

/// The refusal of an agent whose host clock is `offset_ns` off the platoon clock as `server`'s
/// agent gives it (±`uncertainty_ns`), or nothing within kMaxHostOffsetS.
std::optional<std::string> WhyHostClockRefused(double offset_ns, double uncertainty_ns, int server);

/// How far ahead an --epoch may put tick 0: a day (the hosts of a site may be started by hand
/// minutes apart; a day more is a mistyped value, and the agent would wait for it silently).
inline constexpr double kMaxEpochLeadS = 86400.0;

/// Checks this agent's own --epoch at `now_unix_ms`: refused outside [kMinEpochUnixMs,
/// kMaxEpochUnixMs], for a run already over (every tick would be published at once, all of
/// them late), and more than kMaxEpochLeadS ahead; a warning more than kMaxStartLeadS ahead
/// (the agent waits) or once tick 0 is past (it catches up, its early samples late).
StartVerdict CheckEpochOption(std::int64_t epoch_unix_ms, const LocalRun& run,
                              std::int64_t now_unix_ms);

}  // namespace fdi::services
