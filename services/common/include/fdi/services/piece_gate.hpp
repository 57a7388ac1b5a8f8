#pragma once

#include <cstdint>
#include <string>

#include "fdi/services/discovered_writers.hpp"
#include "fdi/services/platoon_schedule.hpp"
#include "fdi/services/writer_ownership.hpp"

namespace fdi::services {

/// The check every piece of one stream (one vehicle's samples or truth, the roadside's scans)
/// passes before it is used, in this order:
///  1. partition: the writer owns the stream already, or was announced in exactly the stream's
///     partition (DiscoveredWriters): one vehicle (identity) never speaks for another;
///  2. schedule: the platoon's tick 0 is known and the piece's tick is not ahead of it
///     (PlatoonSchedule); a writer that wrote ahead is disqualified from owning the stream (a
///     rogue publisher started before the agents) — before ownership, so it never takes it;
///  3. ownership: the writer owns the stream, or takes it (WriterOwnership); a second writer
///     is refused while the owner talks.
/// Used by the RSU monitor for each vehicle's samples and truth and for the roadside scans, and
/// by each vehicle agent for its neighbours' truth. The gate judges; its callers decide what they
/// count and how often they say it (Message words each verdict).
class PieceGate {
 public:
  using Clock = WriterOwnership::Clock;
  using Handle = WriterOwnership::Handle;
  enum class Verdict {
    kUse,               ///< From the owner (or the first writer heard, now the owner).
    kTakenOver,         ///< From a new owner, the old one silent or gone: use it.
    kOutsidePartition,  ///< The writer is not in the stream's partition: refused.
    kUnscheduled,       ///< No tick 0 is known yet: refused.
    kDisqualified,      ///< Ahead of the schedule: refused, the writer disqualified just now.
    kAhead,             ///< Ahead of the schedule again (the writer was disqualified before).
    kForeign,           ///< Another writer owns the stream, or this one is disqualified.
  };
  /// Whether a piece of that verdict is used.
  static bool Usable(Verdict v) { return v == Verdict::kUse || v == Verdict::kTakenOver; }

  /// @param vehicle the stream's vehicle; −1: the roadside's.
  /// @param stream what its pieces are called in messages ("samples", "truth", "roadside scans").
  /// @param partition the one partition its writers write in (VehiclePartition,
  ///        RoadsidePartition).
  /// @param writers, schedule what the participant discovered and the platoon's tick clock;
  ///        both outlive the gate.
  PieceGate(int vehicle, std::string stream, std::string partition,
            const DiscoveredWriters& writers, const PlatoonSchedule& schedule,
            Clock::duration takeover_after = kOwnerTakeover);

  /// Judges one piece of `tick` from `writer`, received at `now` (`now_unix_ms` on this host's
  /// wall clock, for the schedule).
  Verdict Admit(const Handle& writer, std::int64_t tick, std::int64_t now_unix_ms,
                Clock::time_point now);
  /// The log line of a verdict of Admit with the same arguments ("" for kUse), e.g. "a second
  /// writer claims vehicle 2: its samples are ignored".
  std::string Message(Verdict v, const Handle& writer, std::int64_t tick,
                      std::int64_t now_unix_ms) const;
  /// The participant of `lost` is gone (a writer of it lost its liveliness): if it owns the
  /// stream, the next writer heard takes it over at once (WriterOwnership::ReleaseParticipantOf).
  bool ReleaseParticipantOf(const Handle& lost) { return owner_.ReleaseParticipantOf(lost); }

  int vehicle() const { return vehicle_; }
  const std::string& partition() const { return partition_; }
  const WriterOwnership& ownership() const { return owner_; }

 private:
  /// "vehicle 2", or "the roadside".
  std::string Subject() const;

  int vehicle_;
  std::string stream_;
  std::string partition_;
  const DiscoveredWriters* writers_;
  const PlatoonSchedule* schedule_;
  WriterOwnership owner_;
};

}  // namespace fdi::services
