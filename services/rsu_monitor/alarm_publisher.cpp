#include "alarm_publisher.hpp"

#include <spdlog/spdlog.h>

#include "fdi/services/alarm_id.hpp"
#include "fdi/services/conversions.hpp"

namespace fdi::services {

AlarmPublisher::AlarmPublisher(int platoon, std::string monitor_run, Sink sink)
    : platoon_(platoon), run_(std::move(monitor_run)), sink_(std::move(sink)) {}

bool AlarmPublisher::PublishEvent(const decision::FdiEvent& e,
                                  const std::function<bool(int)>& absent,
                                  std::int64_t source_stamp_ns) {
  bool suppress = absent(e.vehicle);
  if (e.spacing >= 0 && (absent(e.spacing) || absent(e.spacing + 1))) suppress = true;
  if (!decision::Raises(e.type) && !active(AlarmIdOf(platoon_, e))) suppress = true;
  if (suppress) {
    ++suppressed_;
    return false;
  }
  Publish(e, source_stamp_ns);
  return true;
}

void AlarmPublisher::PublishCommunication(const decision::FdiEvent& e) { Publish(e, 0); }

void AlarmPublisher::Publish(const decision::FdiEvent& e, std::int64_t source_stamp_ns) {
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
  sink_(alarm_);
  ++published_;
  spdlog::info("alarm {} #{} {} {}: {}", id, alarm_.seq(), EventName(alarm_.event()),
               StateName(alarm_.state()), alarm_.message());
}

}  // namespace fdi::services
