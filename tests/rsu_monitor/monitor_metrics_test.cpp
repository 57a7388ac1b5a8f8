// MonitorMetrics: the names and labels of services/README.md, the counts mirrored from
// MonitorCounters and NetworkStats (never counted twice), the latency histogram, alarms by
// level and event, the DDS matches.
#include "monitor_metrics.hpp"

#include <gtest/gtest.h>
#include <prometheus/registry.h>

#include <chrono>
#include <cmath>
#include <regex>
#include <string>

#include "fdi/services/conversions.hpp"

namespace fdi::services {
namespace {

/// The value of the series `series` (name{labels} exactly as exposed) in the text format; NaN
/// if it is not there.
double Value(const std::string& text, const std::string& series) {
  const std::string::size_type at = text.find("\n" + series + " ");
  if (at == std::string::npos) return std::nan("");
  return std::stod(text.substr(at + series.size() + 2));
}

TEST(MonitorMetrics, MirrorsTheCountsOnce) {
  prometheus::Registry r;
  MonitorMetrics m(r, 3);
  NetworkStats net(3);
  NetworkStats::Clock::time_point t{};
  for (std::uint64_t seq = 0; seq < 10; ++seq) {
    if (seq == 4) continue;  // one lost
    t += std::chrono::milliseconds(10);
    net.Received(1, seq, 0.003, false, t);
    net.Accepted(1);
    m.ObserveLatency(1, 0.003);
  }
  net.Received(1, 10, 0.2, false, t);
  net.Late(1);
  m.ObserveLatency(1, 0.2);
  MonitorCounters c;
  c.frames = 12;
  c.incomplete_frames = 2;
  c.bridged_samples = 3;
  c.invalid = 1;
  std::vector<LinkStats> links;
  for (int v = 0; v < 3; ++v) links.push_back(net.Link(v, t));
  MonitorMatches matches{3, 3, 1, 2};
  m.Update(c, links, matches, 0.15);
  // Updating again with the same counts adds nothing.
  m.Update(c, links, matches, 0.15);
  const std::string text = SerializeMetrics(r);
  EXPECT_EQ(Value(text, "fdi_monitor_samples_total{platoon=\"0\",vehicle=\"1\"}"), 9.0) << text;
  EXPECT_EQ(Value(text, "fdi_monitor_samples_total{platoon=\"0\",vehicle=\"0\"}"), 0.0);
  EXPECT_EQ(Value(text, "fdi_monitor_samples_late_total{platoon=\"0\",vehicle=\"1\"}"), 1.0);
  EXPECT_EQ(Value(text, "fdi_monitor_samples_duplicate_total{platoon=\"0\",vehicle=\"1\"}"), 0.0);
  EXPECT_EQ(Value(text, "fdi_monitor_samples_lost_total{platoon=\"0\",vehicle=\"1\"}"), 1.0);
  EXPECT_EQ(Value(text, "fdi_monitor_frames_total{platoon=\"0\"}"), 12.0);
  EXPECT_EQ(Value(text, "fdi_monitor_frames_incomplete_total{platoon=\"0\"}"), 2.0);
  EXPECT_EQ(Value(text, "fdi_monitor_samples_bridged_total{platoon=\"0\"}"), 3.0);
  EXPECT_EQ(Value(text, "fdi_monitor_samples_rejected_total{platoon=\"0\",reason=\"invalid\"}"),
            1.0);
  EXPECT_EQ(Value(text, "fdi_monitor_dds_matched_writers{topic=\"fdi/sensor_sample\"}"), 3.0);
  EXPECT_EQ(Value(text, "fdi_monitor_dds_matched_readers{topic=\"fdi/fleet_status\"}"), 2.0);
  EXPECT_EQ(Value(text, "fdi_monitor_frame_wait_seconds{platoon=\"0\"}"), 0.15);
  // The histogram: 9 samples at 3 ms, 1 at 200 ms.
  EXPECT_EQ(Value(text, "fdi_monitor_sample_latency_seconds_count{platoon=\"0\",vehicle=\"1\"}"),
            10.0);
  EXPECT_EQ(
      Value(text,
            "fdi_monitor_sample_latency_seconds_bucket{platoon=\"0\",vehicle=\"1\",le=\"0.005\"}"),
      9.0);
  EXPECT_EQ(
      Value(text,
            "fdi_monitor_sample_latency_seconds_bucket{platoon=\"0\",vehicle=\"1\",le=\"0.2\"}"),
      10.0);
  EXPECT_NEAR(Value(text, "fdi_monitor_sample_latency_seconds_sum{platoon=\"0\",vehicle=\"1\"}"),
              0.227, 1e-9);
  // Counts grow by what they grew by.
  c.frames = 20;
  m.Update(c, links, matches, 0.15);
  EXPECT_EQ(Value(SerializeMetrics(r), "fdi_monitor_frames_total{platoon=\"0\"}"), 20.0);
}

// Several platoons of one monitor share the registry: each has its own series (platoon="P"),
// none adds to another's.
TEST(MonitorMetrics, TwoPlatoonsInOneRegistryKeepTheirOwnSeries) {
  prometheus::Registry r;
  MonitorMetrics p0(r, 2, 0), p7(r, 3, 7);
  MonitorCounters c0, c7;
  c0.frames = 5;
  c7.frames = 40;
  std::vector<LinkStats> l0(2), l7(3);
  l7[2].accepted = 11;
  MonitorMatches matches{5, 0, 1, 1};
  p0.Update(c0, l0, matches, 0.1);
  p7.Update(c7, l7, matches, 0.2);
  p7.Update(c7, l7, matches, 0.2);
  const std::string text = SerializeMetrics(r);
  EXPECT_EQ(Value(text, "fdi_monitor_frames_total{platoon=\"0\"}"), 5.0) << text;
  EXPECT_EQ(Value(text, "fdi_monitor_frames_total{platoon=\"7\"}"), 40.0);
  EXPECT_EQ(Value(text, "fdi_monitor_samples_total{platoon=\"7\",vehicle=\"2\"}"), 11.0);
  EXPECT_TRUE(std::isnan(Value(text, "fdi_monitor_samples_total{platoon=\"0\",vehicle=\"2\"}")))
      << "platoon 0 has 2 vehicles";
  EXPECT_EQ(Value(text, "fdi_monitor_frame_wait_seconds{platoon=\"7\"}"), 0.2);
  EXPECT_EQ(Value(text, "fdi_monitor_dds_matched_writers{topic=\"fdi/sensor_sample\"}"), 5.0);
}

TEST(MonitorMetrics, AlarmsByLevelAndEvent) {
  prometheus::Registry r;
  MonitorMetrics m(r, 2);
  msg::Alarm a;
  a.level(msg::LEVEL_SYSTEM);
  a.event(msg::EVENT_ALARM_RAISED);
  m.AlarmPublished(a);
  m.AlarmPublished(a);
  a.level(msg::LEVEL_COMPONENT);
  a.event(msg::EVENT_DIAGNOSIS);
  m.AlarmPublished(a);
  const std::string text = SerializeMetrics(r);
  EXPECT_EQ(
      Value(text, "fdi_monitor_alarms_published_total{event=\"alarm_raised\",level=\"system\"}"),
      2.0)
      << text;
  EXPECT_EQ(
      Value(text, "fdi_monitor_alarms_published_total{event=\"diagnosis\",level=\"component\"}"),
      1.0);
}

TEST(MonitorMetrics, NamesFollowPrometheusConventions) {
  prometheus::Registry r;
  MonitorMetrics m(r, 1);
  const std::string text = SerializeMetrics(r);
  // Every family: fdi_monitor_ prefix; counters end in _total, the histogram in _seconds.
  const std::regex type_line("# TYPE (\\S+) (\\S+)");
  int families = 0;
  for (std::sregex_iterator it(text.begin(), text.end(), type_line), end; it != end; ++it) {
    ++families;
    const std::string name = (*it)[1], type = (*it)[2];
    EXPECT_EQ(name.rfind("fdi_monitor_", 0), 0u) << name;
    if (type == "counter") {
      EXPECT_EQ(name.substr(name.size() - 6), "_total") << name;
    }
    if (type == "histogram") {
      EXPECT_EQ(name.substr(name.size() - 8), "_seconds") << name;
    }
  }
  EXPECT_GE(families, 13);
}

}  // namespace
}  // namespace fdi::services
