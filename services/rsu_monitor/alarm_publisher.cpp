#include "alarm_publisher.hpp"

#include <spdlog/spdlog.h>

#include "fdi/services/alarm_id.hpp"
#include "fdi/services/conversions.hpp"

namespace fdi::services {

AlarmPublisher::AlarmPublisher(int platoon, std::string monitor_run, Sink sink)
    : platoon_(platoon), run_(std::move(monitor_run)), sink_(std::move(sink)) {}

bool AlarmPublisher::Absent(const decision::FdiEvent& e, const std::function<bool(int)>& absent) {
  return absent(e.vehicle) || (e.spacing >= 0 && (absent(e.spacing) || absent(e.spacing + 1)));
}

bool AlarmPublisher::PublishEvent(const decision::FdiEvent& e,
                                  const std::function<bool(int)>& absent,
                                  std::int64_t source_stamp_ns) {
  const bool away = Absent(e, absent);
  if (away && decision::IsDiagnosis(e.type)) {
    deferred_.push_back(e);
    ++deferred_total_;
    spdlog::info("diagnosis of vehicle {} ({}) deferred: its data is absent from this frame",
                 e.vehicle, e.component);
    return false;
  }
  if (away || (!decision::Raises(e.type) && !active(AlarmIdOf(platoon_, e)))) {
    ++suppressed_;
    return false;
  }
  Publish(e, source_stamp_ns);
  return true;
}

void AlarmPublisher::PublishDeferred(const std::function<bool(int)>& absent,
                                     std::int64_t source_stamp_ns) {
  for (std::size_t k = 0; k < deferred_.size();) {
    if (Absent(deferred_[k], absent)) {
      ++k;
      continue;
    }
    Publish(deferred_[k], source_stamp_ns);
    deferred_.erase(deferred_.begin() + static_cast<long>(k));
  }
}

void AlarmPublisher::PublishCommunication(const decision::FdiEvent& e) { Publish(e, 0); }

void AlarmPublisher::PublishHandover(const std::string& from_rsu, double t_s,
                                     const std::string& message) {
  decision::FdiEvent e;
  e.t_s = t_s;
  e.type = decision::EventType::kHandover;
  e.level = decision::EventLevel::kCommunication;
  e.reason = "handover";
  e.message = message;
  Publish(e, 0, from_rsu);
}

void AlarmPublisher::ImportState(State state, std::string monitor_run) {
  seq_ = std::move(state.seq);
  active_ = std::move(state.active);
  deferred_ = std::move(state.deferred);
  run_ = std::move(monitor_run);
}

void AlarmPublisher::Restart(std::string monitor_run) { ImportState({}, std::move(monitor_run)); }

void AlarmPublisher::Publish(const decision::FdiEvent& e, std::int64_t source_stamp_ns,
                             const std::string& from_rsu) {
  const std::string id = AlarmIdOf(platoon_, e);
  if (decision::IsDiagnosis(e.type)) {
    // Latched: nothing clears it.
  } else if (decision::Raises(e.type)) {
    active_.insert(id);
  } else {
    active_.erase(id);
  }
  FillAlarm(e, static_cast<std::uint32_t>(platoon_), &alarm_);
  alarm_.alarm_id(id);
  alarm_.monitor_run(run_);
  alarm_.seq(++seq_[id]);
  alarm_.source_stamp_ns(source_stamp_ns);
  alarm_.rsu(rsu_);
  alarm_.from_rsu(from_rsu);
  sink_(alarm_);
  ++published_;
  spdlog::info("alarm {} #{} {} {}: {}", id, alarm_.seq(), EventName(alarm_.event()),
               StateName(alarm_.state()), alarm_.message());
}

}  // namespace fdi::services
