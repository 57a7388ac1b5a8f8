#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "alarm_publisher.hpp"
#include "fdi/pipeline/fdi_pipeline.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/services/dds_node.hpp"
#include "fdi/services/listeners.hpp"
#include "fdi/services/metrics.hpp"
#include "fdi/services/platoon_schedule.hpp"
#include "fdi/services/runtime.hpp"
#include "fdi/services/writer_ownership.hpp"
#include "fdiPubSubTypes.h"
#include "fleet_status_builder.hpp"
#include "frame_assembler.hpp"
#include "gap_bridge.hpp"
#include "monitor_counters.hpp"
#include "monitor_metrics.hpp"
#include "network_stats.hpp"
#include "roadside_source.hpp"
#include "vehicle_liveness.hpp"

namespace fdi::services {

/// Everything `rsu_monitor` takes. Defaults:
///   run (RunSelection: the scenario is required, it gives the roster, parameters and roadside
///   sensor noise; platoon 0; seed, vehicles and duration: the scenario's);
///   frame_wait_s 0.1 (least wall-clock wait for the rest of a frame once its first piece
///   arrived); max_frame_wait_s 1 (the most it adapts to, FrameAssembler);
///   gap_hold_s 0.2 (simulated time a vehicle's missing samples are bridged, GapBridge);
///   liveness: LivenessOptions (silence 0.3 s, startup grace 5 s); status_period_s 0.1
///   (FleetStatus, ~10 Hz); replay none (roadside spacings from the vehicle truth; with a log:
///   its recorded roadside column); roadside_scan false (true: the spacings from a roadside
///   sensor's fdi/roadside_scan instead of the vehicles' truth); exit_at_end true (stop after the
///   last tick of the run); linger_s 2 (time left to deliver the last alarms); network_window_s 10
///   (the wall-clock window of each vehicle's loss and latency, NetworkStats); metrics:
///   MetricsOptions (off; loopback when on).
struct RsuMonitorConfig {
  NodeConfig node;
  RunSelection run;
  double frame_wait_s = 0.1;
  double max_frame_wait_s = 1.0;
  double gap_hold_s = 0.2;
  LivenessOptions liveness;
  double status_period_s = 0.1;
  std::optional<std::string> replay;
  bool roadside_scan = false;
  bool exit_at_end = true;
  double linger_s = 2.0;
  double network_window_s = 10.0;
  MetricsOptions metrics;
};

/// The roadside unit (DESIGN §1), the DDS glue around its parts: samples and truth are taken
/// from their readers, checked (roster, owner writer, tick and time), and given to the
/// FrameAssembler and the VehicleLiveness; each released frame gets its roadside spacings
/// (RoadsideSource) and goes through the libfdi pipeline; the events go out through the
/// AlarmPublisher, the status through the FleetStatusBuilder. Every sample of a roster vehicle
/// from its owner writer is measured (NetworkStats: loss from its sequence numbers, one-way
/// latency by kLatencyMethod); the counts are Prometheus metrics (MonitorMetrics) when
/// --metrics-port is given.
class RsuMonitorApp {
 public:
  /// @throws scenario::ScenarioError, fdi::InvalidArgument for bad input; DdsError.
  explicit RsuMonitorApp(RsuMonitorConfig config);
  ~RsuMonitorApp();
  int Run();
  const MonitorCounters& counters() const { return counters_; }

 private:
  using Clock = std::chrono::steady_clock;

  /// Follows the first announced tick 0 of the platoon (fdi/platoon_start); says so of others.
  void DrainStarts();
  /// Whether a piece of vehicle `v` for `tick` from `writer` may be used by the schedule: not
  /// before one is known (counted in `*unscheduled`, if given), not ahead of it (counted in
  /// `*ahead`, if given; the writer is disqualified from `owner`; `what` names the stream in
  /// the log line).
  bool OnSchedule(int v, std::int64_t tick, const WriterOwnership::Handle& writer,
                  WriterOwnership* owner, const char* what, std::uint64_t* unscheduled,
                  std::uint64_t* ahead);
  void DrainSamples(Clock::time_point now);
  void DrainTruth(Clock::time_point now);
  void DrainScans(Clock::time_point now);
  /// Publishes communication changes, stamped with the time of the last frame processed.
  void PublishCommunication();
  void ProcessFrame(const PendingFrame& p, Clock::time_point now);
  void PublishStatus();
  /// Brings the counters, each vehicle's network figures and the metrics up to `now`.
  void UpdateCounts(Clock::time_point now);

  RsuMonitorConfig config_;
  scenario::Scenario scenario_;
  int n_ = 0;
  double period_s_ = 0.01;
  std::int64_t ticks_ = 0;
  std::unique_ptr<pipeline::FdiPipeline> pipeline_;
  std::unique_ptr<RoadsideSource> roadside_;
  std::unique_ptr<FrameAssembler> assembler_;
  std::unique_ptr<GapBridge> bridge_;
  std::unique_ptr<VehicleLiveness> liveness_;
  std::unique_ptr<AlarmPublisher> publisher_;
  std::unique_ptr<FleetStatusBuilder> status_;
  std::unique_ptr<NetworkStats> network_;
  std::unique_ptr<MetricsEndpoint> metrics_endpoint_;
  std::unique_ptr<MonitorMetrics> metrics_;
  std::vector<LinkStats> links_;
  std::vector<WriterOwnership> sample_owner_, truth_owner_;
  WriterOwnership scan_owner_;
  std::string roadside_partition_;
  bool scan_size_logged_ = false;
  // The platoon's tick clock (fdi/platoon_start): no vehicle's piece ahead of it is used.
  std::unique_ptr<PlatoonSchedule> schedule_;
  std::int64_t now_unix_ms_ = 0;  // this host's clock at the loop's wake-up
  int schedule_warnings_ = 0;     // announcements not followed, logged so far
  // Each vehicle's partition (VehiclePartition): only a writer in it may speak for the vehicle.
  std::vector<std::string> vehicle_partition_;

  std::unique_ptr<DdsNode> node_;
  Waker waker_;
  LivelinessWaker sample_events_{&waker_};
  DataWaker truth_events_{&waker_};
  DataWaker scan_events_{&waker_};
  DataWaker start_events_{&waker_};
  eprosima::fastdds::dds::DataReader* sample_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* truth_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* scan_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* start_reader_ = nullptr;
  eprosima::fastdds::dds::DataWriter* alarm_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* status_writer_ = nullptr;

  std::int64_t last_processed_tick_ = -1;
  // The first tick of the current run of frames of which nothing arrived (−1: none).
  std::int64_t empty_since_tick_ = -1;
  double logged_frame_wait_s_ = 0.0;
  std::vector<decision::FdiEvent> events_, changes_;
  pipeline::MonitorFrame frame_;
  PendingFrame released_;
  MonitorCounters counters_;
};

}  // namespace fdi::services
