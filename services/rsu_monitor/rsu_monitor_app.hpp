#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fdi/services/clock_service.hpp"
#include "fdi/services/dds_node.hpp"
#include "fdi/services/listeners.hpp"
#include "fdi/services/metrics.hpp"
#include "fdi/services/runtime.hpp"
#include "fdiPubSubTypes.h"
#include "handover_coordinator.hpp"
#include "monitor_metrics.hpp"
#include "platoon_monitor.hpp"

namespace fdi::services {

/// Everything `rsu_monitor` takes. Defaults:
///   run (RunSelection: the scenario is required, it gives the roster, parameters and roadside
///   sensor noise; platoon 0; seed, vehicles and duration: the scenario's), or fleet (the
///   platoons of a fleet file, LoadFleetFile: one monitor for all of them, each its own roster,
///   pipeline and alarms; empty: the one platoon of `run`);
///   options (PlatoonMonitorOptions, shared by the platoons): frame_wait_s 0.1 (least
///   wall-clock wait for the rest of a frame once its first piece arrived); max_frame_wait_s 1
///   (the most it adapts to, FrameAssembler); gap_hold_s 0.2 (simulated time a vehicle's
///   missing samples are bridged, GapBridge); liveness: LivenessOptions (silence 0.3 s,
///   startup grace 5 s); replay none (roadside spacings from the vehicle truth; with a log: its
///   recorded roadside column); roadside_scan false (true: the spacings from a roadside sensor's
///   fdi/roadside_scan instead of the vehicles' truth); exit_at_end true (stop after the last
///   tick of the run; of every platoon's run); network_window_s 10 (the wall-clock window of
///   each vehicle's loss and latency, NetworkStats);
///   status_period_s 0.1 (FleetStatus, ~10 Hz); linger_s 2 (time left to deliver the last
///   alarms); metrics: MetricsOptions (off; loopback when on).
/// One RSU of a motorway file (`--motorway FILE --rsu NAME`, docs/MOTORWAY.md): its monitor
/// serves every platoon of the file, each for as long as it is responsible for it.
/// emulate_range: drop the pieces of vehicles its radio does not reach (no emulated radio: one
/// machine); false under the lab's radio channel, which drops them itself.
struct MotorwaySelection {
  std::string file;
  std::string rsu;
  bool emulate_range = true;
};

struct RsuMonitorConfig {
  NodeConfig node;
  RunSelection run;
  std::vector<RunSelection> fleet;
  std::optional<MotorwaySelection> motorway;
  PlatoonMonitorOptions options;
  double status_period_s = 0.1;
  double linger_s = 2.0;
  MetricsOptions metrics;
};

/// The roadside unit (DESIGN §1), the DDS glue around its platoons: one participant whose
/// readers take every platoon's samples, truth or roadside scans and tick-0 announcements, and
/// hand each to the PlatoonMonitor of its platoon (a piece of a platoon not served is ignored);
/// one alarm and one FleetStatus writer for all. The process's CPU time per sample is in the
/// summary at exit; the Prometheus metrics (MonitorMetrics, labelled by platoon) are served when
/// --metrics-port is given.
class RsuMonitorApp {
 public:
  /// @throws scenario::ScenarioError, fdi::InvalidArgument for bad input (a platoon twice in
  ///         the fleet included); DdsError.
  explicit RsuMonitorApp(RsuMonitorConfig config);
  int Run();

 private:
  using Clock = std::chrono::steady_clock;

  /// The monitor of platoon `platoon_id`, or nullptr if this monitor does not serve it.
  PlatoonMonitor* Of(std::uint32_t platoon_id);
  /// Takes every sample of `reader` (none if it is nullptr) and hands each valid one of a
  /// platoon this monitor serves to `on(platoon_monitor, message, info, now)`, with the clocks
  /// read as it is taken: a drain that lasts (a starved process catching up on a backlog while
  /// the publishers go on) judges its last samples by the time they are taken, not by the
  /// loop's wake-up — against a stale clock an honest writer's newest ticks looked more than
  /// kScheduleSkewS ahead of the schedule and the writer was disqualified for good (seen: 10
  /// platoons beside a browser on 2 cores, every vehicle lost at once).
  template <class Message, class On>
  void Drain(eprosima::fastdds::dds::DataReader* reader, On on) {
    if (reader == nullptr) return;
    Message m;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&m, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (PlatoonMonitor* p = Of(m.platoon_id())) {
        p->SetWallClock(clocks_.at(p->platoon())->NowMsOrRealtime());
        on(*p, m, info, Clock::now());
      }
    }
  }
  MonitorMatches Matches() const;
  /// A motorway's coordination after the platoons' steps: what the peers say, the handovers
  /// to this RSU, each platoon's decision (HandoverCoordinator), this RSU's coverage messages.
  void StepMotorway(Clock::time_point now);
  void PublishCoverage(PlatoonMonitor& p);

  RsuMonitorConfig config_;
  std::unique_ptr<MetricsEndpoint> metrics_endpoint_;
  // Each platoon's clock as the monitor follows it (outlive the clock service).
  std::map<int, std::unique_ptr<PlatoonClock>> clocks_;
  // The readers' listeners before the node: the node (and its readers, which call them) is
  // destroyed first.
  ClockService::Listeners clock_listeners_;
  Waker waker_;
  LivelinessWaker sample_events_{&waker_};
  DataWaker truth_events_{&waker_};
  DataWaker scan_events_{&waker_};
  DataWaker start_events_{&waker_};
  DataWaker coverage_events_{&waker_};  // a motorway's
  DataWaker handover_events_{&waker_};
  std::unique_ptr<DdsNode> node_;
  std::vector<std::unique_ptr<PlatoonMonitor>> platoons_;
  std::map<std::uint32_t, PlatoonMonitor*> by_id_;
  std::string monitor_run_;
  std::unique_ptr<ClockService> clock_service_;

  eprosima::fastdds::dds::DataReader* sample_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* truth_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* scan_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* start_reader_ = nullptr;
  eprosima::fastdds::dds::DataWriter* alarm_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* status_writer_ = nullptr;

  // A motorway's (config_.motorway).
  std::map<int, std::unique_ptr<HandoverCoordinator>> coordinators_;
  /// A handover to this RSU, until its sender's coverage confirms it is still handing the
  /// platoon over with that term (the two topics arrive in either order).
  struct PendingHandover {
    msg::MonitorHandover message;
    Clock::time_point received;
  };
  std::map<int, PendingHandover> pending_;
  /// Adopts a confirmed handover (or refuses it); true if it changed who holds the platoon.
  bool Adopt(const msg::MonitorHandover& m);
  eprosima::fastdds::dds::DataReader* coverage_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* handover_reader_ = nullptr;
  eprosima::fastdds::dds::DataWriter* coverage_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* handover_writer_ = nullptr;
  Clock::time_point next_coverage_{};
};

}  // namespace fdi::services
