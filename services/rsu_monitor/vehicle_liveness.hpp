#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <set>
#include <vector>

#include "fdi/decision/fdi_event.hpp"
#include "silence_cause.hpp"

namespace fdi::services {

/// Options of VehicleLiveness. Defaults: silence_timeout_s 0.3 (a vehicle heard before and
/// silent this long while the others go on is lost); startup_grace_s 5 (a vehicle never heard
/// is lost this long after the first traffic); duplicate_clear_s 1 (a second writer of a
/// vehicle unheard this long: the duplicate-source alarm clears).
struct LivenessOptions {
  double silence_timeout_s = 0.3;
  double startup_grace_s = 5.0;
  double duplicate_clear_s = 1.0;
};

/// The communication level of the RSU monitor (DESIGN §6): which roster vehicles are heard,
/// which went silent (STALE, a communication alarm that suppresses the vehicle's other
/// alarms), which are claimed by two writers, and whether samples of vehicles outside the
/// roster arrive. Every change is returned as a communication event (decision::
/// CommunicationChange; its t_s is left 0 for the caller to stamp). No DDS: time is given.
/// A vehicle heard again after a silence is restored with the silence's cause, read from the
/// sample that ends it (ClassifySilence: its agent behind, samples lost or delayed on the way,
/// its agent restarted), counted per cause.
///
/// A vehicle is lost only if the others went on meanwhile (the platoon's tick rate is
/// measured) or it was silent for four timeouts: a machine-wide stall is not a vehicle loss.
class VehicleLiveness {
 public:
  using Clock = std::chrono::steady_clock;
  VehicleLiveness(int vehicles, const LivenessOptions& options);

  /// A valid sample of vehicle `v` (in the roster) for `tick` arrived at `now`.
  void Heard(int v, std::int64_t tick, Clock::time_point now,
             std::vector<decision::FdiEvent>* changes, const SampleDelivery& delivery = {});
  /// A sample of vehicle `v` from a writer that is not its owner arrived. It is a duplicate
  /// source once the owner is heard after it (within duplicate_clear_s): two writers talking at
  /// once. A restarted agent speaks while its dead predecessor still owns the vehicle; that
  /// owner is never heard again, so no duplicate source is raised (the vehicle is lost, then
  /// heard from the new writer). Nothing while `v` is silent (lost) either.
  /// @return true when this starts a new claim by another writer (to be logged).
  bool ForeignWriter(int v, Clock::time_point now);
  /// A sample of a vehicle id outside the roster arrived. Returns true the first time for
  /// this id (to be logged); the alarm is raised once per run.
  bool UnknownVehicle(std::int64_t id, std::vector<decision::FdiEvent>* changes);
  /// Who went silent, and which duplicate sources ended, by `now`.
  void Check(Clock::time_point now, std::vector<decision::FdiEvent>* changes);

  /// The earliest time at which Check may find something new without another piece arriving
  /// (a heard vehicle's silence timeout, or its 4 × timeout when the others have not gone on
  /// since; the startup grace of one never heard; the end of a claim by another writer); none
  /// before any traffic.
  std::optional<Clock::time_point> NextDeadline(Clock::time_point now) const;

  bool stale(int v) const { return vehicles_[static_cast<std::size_t>(v)].stale; }
  bool heard(int v) const { return vehicles_[static_cast<std::size_t>(v)].heard; }
  /// The newest tick heard from any vehicle (−1 before any).
  std::int64_t max_tick_seen() const { return max_tick_seen_; }
  /// The platoon's measured pace [ticks per wall-clock second] (0 until measured).
  double tick_rate() const { return tick_rate_; }
  /// The silences ended so far with cause `c`.
  std::uint64_t silences(SilenceCause c) const { return silences_[static_cast<std::size_t>(c)]; }

 private:
  struct Vehicle {
    bool heard = false;
    Clock::time_point last_heard{};
    std::int64_t last_tick = -1;
    bool stale = false;
    bool duplicate = false;
    bool foreign_pending = false;  // another writer claims it; the owner not heard since
    Clock::time_point foreign_last{};
  };
  void MeasureTickRate(Clock::time_point now);
  void RaiseDuplicate(int v, std::vector<decision::FdiEvent>* changes);

  LivenessOptions o_;
  std::vector<Vehicle> vehicles_;
  bool traffic_ = false;
  Clock::time_point first_traffic_{};
  std::int64_t max_tick_seen_ = -1;
  double tick_rate_ = 0.0;
  std::int64_t rate_tick_ = -1;
  Clock::time_point rate_time_{};
  std::set<std::int64_t> unknown_ids_;
  std::array<std::uint64_t, kSilenceCauses> silences_{};
};

}  // namespace fdi::services
