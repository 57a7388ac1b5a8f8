#pragma once

#include <cstdint>
#include <vector>

#include "fdi/services/metrics.hpp"
#include "fdi/services/platoon_clock.hpp"
#include "fdiPubSubTypes.h"
#include "monitor_counters.hpp"
#include "network_stats.hpp"

namespace prometheus {
class Gauge;
class Histogram;
}  // namespace prometheus

namespace fdi::services {

/// The DDS matches of the monitor's endpoints at one moment.
struct MonitorMatches {
  int sample_writers = 0;  ///< Writers matched to the fdi/sensor_sample reader.
  int truth_writers = 0;   ///< Writers matched to the fdi/vehicle_truth reader (simulation).
  int alarm_readers = 0;   ///< Readers matched to the fdi/alarm writer.
  int status_readers = 0;  ///< Readers matched to the fdi/fleet_status writer.
};

/// The monitor's Prometheus metrics (services/README.md lists them). The counts live in
/// MonitorCounters and NetworkStats; Update() mirrors them (each FleetStatus, so scrapes see
/// what the status says), the latency histogram and the alarms are observed as they happen.
/// No DDS: the matches are given.
class MonitorMetrics {
 public:
  /// Latency buckets [s]: 0.5 ms … 5 s.
  static const std::vector<double>& LatencyBuckets();

  /// Every series of the platoon's is labelled platoon="P" (several platoons share the
  /// registry); the DDS matches are the process's (no label).
  MonitorMetrics(prometheus::Registry& registry, int vehicles, int platoon = 0);

  /// One sample of vehicle v judged (accepted, late or duplicate), `latency_s` after it was
  /// written (NaN: not observed).
  void ObserveLatency(int v, double latency_s);
  /// An alarm change published.
  void AlarmPublished(const msg::Alarm& a) { alarms_.Count(a); }
  /// The platoon clocks: each vehicle's host offset, uncertainty and round trip, and the
  /// monitor's own (vehicle="monitor"); NaN where not known.
  void ObserveClocks(const ClockView& clocks);
  /// Mirrors the counts; `links[v]` are vehicle v's NetworkStats figures.
  void Update(const MonitorCounters& c, const std::vector<LinkStats>& links,
              const MonitorMatches& m, double frame_wait_s);

 private:
  struct Vehicle {
    CounterMirror accepted, late, duplicate, lost, restarts;
    prometheus::Histogram* latency = nullptr;
    prometheus::Gauge *clock_offset = nullptr, *clock_uncertainty = nullptr,
                      *clock_round_trip = nullptr;
  };
  prometheus::Gauge *monitor_clock_offset_ = nullptr, *monitor_clock_uncertainty_ = nullptr;
  std::vector<Vehicle> vehicles_;
  CounterMirror frames_, incomplete_, bridged_, suppressed_, unknown_, foreign_, invalid_, ahead_,
      unscheduled_;
  AlarmChangeCounter alarms_;
  prometheus::Gauge *sample_writers_, *truth_writers_, *alarm_readers_, *status_readers_;
  prometheus::Gauge* frame_wait_;
};

}  // namespace fdi::services
