#include "console_metrics.hpp"

#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/registry.h>

namespace fdi::services {

ConsoleMetrics::ConsoleMetrics(prometheus::Registry& r)
    : received_(r, "fdi_console_alarms_received_total",
                "Alarm changes received on fdi/alarm (redeliveries included), by level and event") {
  stored_ = &prometheus::BuildCounter()
                 .Name("fdi_console_alarms_stored_total")
                 .Help("Alarm changes new to the SQLite history")
                 .Register(r)
                 .Add({});
  statuses_ = &prometheus::BuildCounter()
                   .Name("fdi_console_fleet_status_received_total")
                   .Help("FleetStatus samples received from the monitor")
                   .Register(r)
                   .Add({});
  auto& writers = prometheus::BuildGauge()
                      .Name("fdi_console_dds_matched_writers")
                      .Help("DDS writers matched to the console's readers, by topic")
                      .Register(r);
  auto& readers = prometheus::BuildGauge()
                      .Name("fdi_console_dds_matched_readers")
                      .Help("DDS readers matched to the console's writers, by topic")
                      .Register(r);
  alarm_writers_ = &writers.Add({{"topic", "fdi/alarm"}});
  status_writers_ = &writers.Add({{"topic", "fdi/fleet_status"}});
  ack_writers_ = &writers.Add({{"topic", "fdi/alarm_ack"}});
  ack_readers_ = &readers.Add({{"topic", "fdi/alarm_ack"}});
}

void ConsoleMetrics::AlarmReceived(const msg::Alarm& a, bool stored) {
  received_.Count(a);
  if (stored) stored_->Increment();
}

void ConsoleMetrics::AlarmStored() { stored_->Increment(); }

void ConsoleMetrics::StatusReceived() { statuses_->Increment(); }

void ConsoleMetrics::Matches(const ConsoleMatches& m) {
  alarm_writers_->Set(m.alarm_writers);
  status_writers_->Set(m.status_writers);
  ack_writers_->Set(m.ack_writers);
  ack_readers_->Set(m.ack_readers);
}

}  // namespace fdi::services
