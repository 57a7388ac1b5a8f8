// ConsoleMetrics: alarm changes received by level and event, the stored ones, statuses, the
// DDS matches, under the names of services/README.md.
#include "console_metrics.hpp"

#include <gtest/gtest.h>
#include <prometheus/registry.h>

#include <cmath>
#include <string>

namespace fdi::services {
namespace {

double Value(const std::string& text, const std::string& series) {
  const std::string::size_type at = text.find("\n" + series + " ");
  if (at == std::string::npos) return std::nan("");
  return std::stod(text.substr(at + series.size() + 2));
}

TEST(ConsoleMetrics, CountsReceivedStoredAndMatches) {
  prometheus::Registry r;
  ConsoleMetrics m(r);
  msg::Alarm a;
  a.level(msg::LEVEL_COMMUNICATION);
  a.event(msg::EVENT_COMMUNICATION_LOST);
  m.AlarmReceived(a, true);
  m.AlarmReceived(a, false);  // a redelivery: received, not stored again
  m.StatusReceived();
  m.Matches({1, 1, 0, 2});
  const std::string text = SerializeMetrics(r);
  EXPECT_EQ(Value(text,
                  "fdi_console_alarms_received_total{event=\"communication_lost\",level="
                  "\"communication\"}"),
            2.0)
      << text;
  EXPECT_EQ(Value(text, "fdi_console_alarms_stored_total"), 1.0);
  EXPECT_EQ(Value(text, "fdi_console_fleet_status_received_total"), 1.0);
  EXPECT_EQ(Value(text, "fdi_console_dds_matched_writers{topic=\"fdi/alarm\"}"), 1.0);
  EXPECT_EQ(Value(text, "fdi_console_dds_matched_readers{topic=\"fdi/alarm_ack\"}"), 2.0);
}

}  // namespace
}  // namespace fdi::services
