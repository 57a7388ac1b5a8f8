#include "monitor_metrics.hpp"

#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <cmath>
#include <limits>
#include <string>

namespace fdi::services {

namespace {

prometheus::Family<prometheus::Counter>& Counters(prometheus::Registry& r, const char* name,
                                                  const char* help) {
  return prometheus::BuildCounter().Name(name).Help(help).Register(r);
}

}  // namespace

const std::vector<double>& MonitorMetrics::LatencyBuckets() {
  static const std::vector<double> b{0.0005, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05,
                                     0.1,    0.2,   0.5,   1.0,   2.0,  5.0};
  return b;
}

MonitorMetrics::MonitorMetrics(prometheus::Registry& r, int vehicles, int platoon)
    : alarms_(r, "fdi_monitor_alarms_published_total",
              "Alarm changes published on fdi/alarm, by level and event") {
  auto& accepted =
      Counters(r, "fdi_monitor_samples_total", "Samples accepted into a frame, per vehicle");
  auto& late = Counters(r, "fdi_monitor_samples_late_total",
                        "Samples refused because their frame was already assembled, per vehicle");
  auto& duplicate = Counters(r, "fdi_monitor_samples_duplicate_total",
                             "A second sample of one vehicle and tick, refused, per vehicle");
  auto& lost = Counters(r, "fdi_monitor_samples_lost_total",
                        "Sample sequence numbers never received (gaps of SensorSample.seq)");
  auto& restarts = Counters(r, "fdi_monitor_sequence_restarts_total",
                            "Times a vehicle's sample numbering started again (agent restart)");
  auto& latency = prometheus::BuildHistogram()
                      .Name("fdi_monitor_sample_latency_seconds")
                      .Help(
                          "One-way sample latency: the monitor's platoon clock at take minus the "
                          "writer's DDS source_timestamp, which agents write in the platoon "
                          "clock, per vehicle")
                      .Register(r);
  const auto gauges = [&r](const char* name,
                           const char* help) -> prometheus::Family<prometheus::Gauge>& {
    return prometheus::BuildGauge().Name(name).Help(help).Register(r);
  };
  auto& clock_offset = gauges("fdi_monitor_clock_host_offset_seconds",
                              "A host's CLOCK_REALTIME minus the platoon clock (> 0: ahead), per "
                              "vehicle's agent and the monitor's (NaN: not known)");
  auto& clock_uncertainty = gauges("fdi_monitor_clock_uncertainty_seconds",
                                   "± of a process's platoon clock (0: it keeps the clock)");
  auto& clock_round_trip = gauges("fdi_monitor_clock_round_trip_seconds",
                                  "Least round trip of the monitor's last clock exchanges with a "
                                  "vehicle's agent");
  const std::string p = std::to_string(platoon);
  monitor_clock_offset_ = &clock_offset.Add({{"platoon", p}, {"vehicle", "monitor"}});
  monitor_clock_uncertainty_ = &clock_uncertainty.Add({{"platoon", p}, {"vehicle", "monitor"}});
  vehicles_.resize(static_cast<std::size_t>(vehicles));
  for (int v = 0; v < vehicles; ++v) {
    const prometheus::Labels l{{"platoon", p}, {"vehicle", std::to_string(v)}};
    Vehicle& x = vehicles_[static_cast<std::size_t>(v)];
    x.accepted = CounterMirror(&accepted.Add(l));
    x.late = CounterMirror(&late.Add(l));
    x.duplicate = CounterMirror(&duplicate.Add(l));
    x.lost = CounterMirror(&lost.Add(l));
    x.restarts = CounterMirror(&restarts.Add(l));
    x.latency = &latency.Add(l, LatencyBuckets());
    x.clock_offset = &clock_offset.Add(l);
    x.clock_uncertainty = &clock_uncertainty.Add(l);
    x.clock_round_trip = &clock_round_trip.Add(l);
  }
  ObserveClocks(ClockView());
  frames_ = CounterMirror(
      &Counters(r, "fdi_monitor_frames_total", "Frames assembled and given to the FDI")
           .Add({{"platoon", p}}));
  incomplete_ = CounterMirror(&Counters(r, "fdi_monitor_frames_incomplete_total",
                                        "Frames assembled with some vehicle's sample missing")
                                   .Add({{"platoon", p}}));
  bridged_ = CounterMirror(&Counters(r, "fdi_monitor_samples_bridged_total",
                                     "Missing samples bridged with the vehicle's last one "
                                     "(GapBridge)")
                                .Add({{"platoon", p}}));
  suppressed_ = CounterMirror(&Counters(r, "fdi_monitor_events_suppressed_total",
                                        "FDI events not published: a vehicle beside them absent")
                                   .Add({{"platoon", p}}));
  auto& rejected = Counters(r, "fdi_monitor_samples_rejected_total",
                            "Samples refused before assembly, by reason");
  unknown_ = CounterMirror(&rejected.Add({{"platoon", p}, {"reason", "unknown_vehicle"}}));
  foreign_ = CounterMirror(&rejected.Add({{"platoon", p}, {"reason", "foreign_writer"}}));
  invalid_ = CounterMirror(&rejected.Add({{"platoon", p}, {"reason", "invalid"}}));
  ahead_ = CounterMirror(&rejected.Add({{"platoon", p}, {"reason", "ahead_of_schedule"}}));
  unscheduled_ = CounterMirror(&rejected.Add({{"platoon", p}, {"reason", "unscheduled"}}));
  auto& writers = prometheus::BuildGauge()
                      .Name("fdi_monitor_dds_matched_writers")
                      .Help("DDS writers matched to the monitor's readers, by topic")
                      .Register(r);
  auto& readers = prometheus::BuildGauge()
                      .Name("fdi_monitor_dds_matched_readers")
                      .Help("DDS readers matched to the monitor's writers, by topic")
                      .Register(r);
  sample_writers_ = &writers.Add({{"topic", "fdi/sensor_sample"}});
  truth_writers_ = &writers.Add({{"topic", "fdi/vehicle_truth"}});
  alarm_readers_ = &readers.Add({{"topic", "fdi/alarm"}});
  status_readers_ = &readers.Add({{"topic", "fdi/fleet_status"}});
  frame_wait_ = &prometheus::BuildGauge()
                     .Name("fdi_monitor_frame_wait_seconds")
                     .Help("The frame wait now (adapts to late pieces, FrameAssembler)")
                     .Register(r)
                     .Add({{"platoon", p}});
}

void MonitorMetrics::ObserveLatency(int v, double latency_s) {
  if (v < 0 || static_cast<std::size_t>(v) >= vehicles_.size() || !std::isfinite(latency_s)) {
    return;
  }
  vehicles_[static_cast<std::size_t>(v)].latency->Observe(latency_s);
}

void MonitorMetrics::ObserveClocks(const ClockView& clocks) {
  constexpr double kS = 1e-9;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  monitor_clock_offset_->Set(kS * clocks.host_offset_ns);
  monitor_clock_uncertainty_->Set(kS * clocks.uncertainty_ns);
  for (Vehicle& x : vehicles_) {
    x.clock_offset->Set(nan);
    x.clock_uncertainty->Set(nan);
    x.clock_round_trip->Set(nan);
  }
  for (const PeerClock& c : clocks.peers) {
    if (c.vehicle < 0 || static_cast<std::size_t>(c.vehicle) >= vehicles_.size()) continue;
    Vehicle& x = vehicles_[static_cast<std::size_t>(c.vehicle)];
    x.clock_offset->Set(kS * c.host_offset_ns);
    x.clock_uncertainty->Set(kS * c.uncertainty_ns);
    x.clock_round_trip->Set(kS * c.round_trip_ns);
  }
}

void MonitorMetrics::Update(const MonitorCounters& c, const std::vector<LinkStats>& links,
                            const MonitorMatches& m, double frame_wait_s) {
  for (std::size_t v = 0; v < vehicles_.size() && v < links.size(); ++v) {
    const LinkStats& s = links[v];
    Vehicle& x = vehicles_[v];
    x.accepted.Set(s.accepted);
    x.late.Set(s.late);
    x.duplicate.Set(s.duplicate);
    x.lost.Set(s.lost);
    x.restarts.Set(s.restarts);
  }
  frames_.Set(c.frames);
  incomplete_.Set(c.incomplete_frames);
  bridged_.Set(c.bridged_samples);
  suppressed_.Set(c.suppressed_events);
  unknown_.Set(c.unknown);
  foreign_.Set(c.foreign_writer);
  invalid_.Set(c.invalid);
  ahead_.Set(c.ahead);
  unscheduled_.Set(c.unscheduled);
  sample_writers_->Set(m.sample_writers);
  truth_writers_->Set(m.truth_writers);
  alarm_readers_->Set(m.alarm_readers);
  status_readers_->Set(m.status_readers);
  frame_wait_->Set(frame_wait_s);
}

}  // namespace fdi::services
