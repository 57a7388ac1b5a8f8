#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "fdi/decision/fdi_event.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {

/// Turns events into alarm changes on fdi/alarm (DESIGN §2, §6): the alarm id (AlarmIdOf),
/// the monitor run, a sequence number per alarm id, and the suppression rules:
///  - an event about a vehicle whose data is absent from its frame (silent, its sample missing,
///    or in simulation its truth missing so that the emulated roadside spacings beside it are
///    absent) is not published: its readings are absent, not wrong, and a silent vehicle is its
///    own communication alarm; a system event is suppressed when either vehicle of its spacing
///    is absent;
///  - a clearing change whose raise was not published is not published either.
/// Diagnoses are latched: published once, never cleared. A diagnosis is never dropped: one
/// concluded while a vehicle it names is absent (concluded on evidence from before, e.g. while
/// the vehicle is silent between two lost samples) waits, and is published at the first frame
/// where they are present (PublishDeferred). Communication changes are never
/// suppressed. No DDS: the changes go to a sink (the monitor's alarm writer).
class AlarmPublisher {
 public:
  using Sink = std::function<void(msg::Alarm&)>;
  AlarmPublisher(int platoon, std::string monitor_run, Sink sink);

  /// A pipeline event of one frame. `absent(v)`: vehicle v's data is absent from the frame.
  /// `source_stamp_ns`: publication stamp of the frame's newest sample (latency).
  /// @return whether it was published.
  bool PublishEvent(const decision::FdiEvent& e, const std::function<bool(int)>& absent,
                    std::int64_t source_stamp_ns);
  /// The diagnoses deferred by PublishEvent whose vehicles are present now; once each.
  void PublishDeferred(const std::function<bool(int)>& absent, std::int64_t source_stamp_ns);
  std::uint64_t deferred() const { return deferred_total_; }
  /// A communication change (VehicleLiveness): always published.
  void PublishCommunication(const decision::FdiEvent& e);

  /// A motorway's handover (docs/MOTORWAY.md) records itself: the platoon's monitoring moved
  /// from `from_rsu` to this RSU at t_s (EventType::kHandover, alarm id p<P>/handover).
  void PublishHandover(const std::string& from_rsu, double t_s, const std::string& message);

  /// What the next RSU of a motorway continues: each alarm's numbering, the active alarms and
  /// the deferred diagnoses.
  struct State {
    std::map<std::string, std::uint64_t> seq;
    std::set<std::string> active;
    std::vector<decision::FdiEvent> deferred;
  };
  State ExportState() const { return {seq_, active_, deferred_}; }
  /// Continues `monitor_run` from `state` (a handover adopted).
  void ImportState(State state, std::string monitor_run);
  /// A new monitoring run of the platoon from nothing (a claim): no alarm active.
  void Restart(std::string monitor_run);
  /// The roadside unit that publishes (Alarm.rsu; "" for a monitor of no motorway).
  void SetRsu(std::string rsu) { rsu_ = std::move(rsu); }
  const std::set<std::string>& active_ids() const { return active_; }

  /// Whether `alarm_id` is raised and published, not yet cleared.
  bool active(const std::string& alarm_id) const { return active_.count(alarm_id) != 0; }
  std::uint64_t published() const { return published_; }
  std::uint64_t suppressed() const { return suppressed_; }
  const std::string& monitor_run() const { return run_; }

 private:
  void Publish(const decision::FdiEvent& e, std::int64_t source_stamp_ns,
               const std::string& from_rsu = "");

  int platoon_;
  std::string run_;
  std::string rsu_;
  Sink sink_;
  std::map<std::string, std::uint64_t> seq_;
  std::set<std::string> active_;
  /// Whether an event names a vehicle that is absent.
  static bool Absent(const decision::FdiEvent& e, const std::function<bool(int)>& absent);

  std::uint64_t published_ = 0, suppressed_ = 0, deferred_total_ = 0;
  std::vector<decision::FdiEvent> deferred_;
  msg::Alarm alarm_;
};

}  // namespace fdi::services
