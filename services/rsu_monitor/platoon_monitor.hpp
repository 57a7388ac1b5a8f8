#pragma once

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "alarm_publisher.hpp"
#include "clock_watch.hpp"
#include "fdi/pipeline/fdi_pipeline.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/services/discovered_writers.hpp"
#include "fdi/services/piece_gate.hpp"
#include "fdi/services/platoon_clock.hpp"
#include "fdi/services/platoon_schedule.hpp"
#include "fdi/services/runtime.hpp"
#include "fdi/services/writer_ownership.hpp"
#include "fdiPubSubTypes.h"
#include "fleet_status_builder.hpp"
#include "frame_assembler.hpp"
#include "gap_bridge.hpp"
#include "handover_state.hpp"
#include "monitor_counters.hpp"
#include "monitor_metrics.hpp"
#include "network_stats.hpp"
#include "radio_range.hpp"
#include "reception_window.hpp"
#include "roadside_source.hpp"
#include "vehicle_liveness.hpp"

namespace prometheus {
class Registry;
}

namespace fdi::services {

/// What every platoon of one monitor shares (RsuMonitorConfig's per-platoon part; the defaults
/// are documented there).
struct PlatoonMonitorOptions {
  double frame_wait_s = 0.1;
  double max_frame_wait_s = 1.0;
  double gap_hold_s = 0.2;
  LivenessOptions liveness;
  std::optional<std::string> replay;
  bool roadside_scan = false;
  bool exit_at_end = true;
  double network_window_s = 10.0;
  /// The spacing bank's residual evaluation (DESIGN §6; `--detector`).
  decision::DetectorKind detector = decision::DetectorKind::kAdaptive;
};

/// One platoon of the roadside unit (DESIGN §1; a monitor serves several, each with
/// its own roster, schedule, pipeline and alarms): the checks of each piece that arrives
/// (roster, owner writer, the platoon's schedule, tick and time), the FrameAssembler and the
/// VehicleLiveness, the roadside spacings of each released frame (RoadsideSource), the libfdi
/// pipeline, its events through the AlarmPublisher and its status through the
/// FleetStatusBuilder. Every sample of a roster vehicle from its owner writer is measured
/// (NetworkStats). No DDS entities of its own: RsuMonitorApp takes the pieces from its readers
/// and hands each to the monitor of its platoon, and writes what the sinks are given.
class PlatoonMonitor {
 public:
  using Clock = std::chrono::steady_clock;
  using SampleInfo = eprosima::fastdds::dds::SampleInfo;
  struct Sinks {
    std::function<void(msg::Alarm&)> alarm;
    std::function<void(msg::FleetStatus&)> status;
  };

  /// @param writers the partitions of the writers the participant discovered (a piece of
  ///        vehicle V is used only from a writer in V's partition).
  /// @param registry where the platoon's metrics go (labelled platoon="P").
  /// @param log_prefix before each of its log lines ("" for a monitor of one platoon).
  /// @throws scenario::ScenarioError, fdi::InvalidArgument for bad input.
  PlatoonMonitor(const PlatoonMonitorOptions& options, const RunSelection& run,
                 const std::string& monitor_run, const DiscoveredWriters& writers,
                 prometheus::Registry& registry, Sinks sinks, std::string log_prefix = "");

  int platoon() const { return platoon_; }
  int vehicles() const { return n_; }
  std::int64_t ticks() const { return ticks_; }
  double period_s() const { return period_s_; }
  decision::DetectorKind detector() const { return detector_; }
  RoadsidePiece roadside() const { return roadside_->piece(); }
  const MonitorCounters& counters() const { return counters_; }
  /// Every tick of the run released (and exit_at_end).
  /// Every tick of the run released — or, past the run's last tick due kEndGraceS ago, every
  /// vehicle silent for kEndGraceS (its last samples lost in a fade, its agents ended): what is
  /// missing of its end will not come.
  bool finished() const {
    return exit_at_end_ && (assembler_->last_released() >= ticks_ - 1 || end_lost_);
  }
  /// How long after the run's last tick was due, and how long every vehicle must have been
  /// silent, before a monitor stops waiting for the rest of the run [s of wall clock]. Both:
  /// agents starved by a loaded host run behind their schedule and go briefly silent together.
  static constexpr double kEndGraceS = 2.0;
  bool processed_any() const { return last_processed_tick_ >= 0; }

  /// This host's clock at the loop's wake-up, for the schedule checks of the pieces after it.
  void SetWallClock(std::int64_t now_unix_ms) { now_unix_ms_ = now_unix_ms; }
  /// The monitor's platoon clock of this platoon (outlives this object): the samples'
  /// latency is its time at take minus their source timestamps, which the agents write in it.
  /// Without one (or before it is known) the host's realtime clock.
  void SetPlatoonClock(const PlatoonClock* clock) { clock_ = clock; }
  /// The platoon's clocks as the monitor sees them now (FleetStatus, the metrics).
  void SetClocks(const ClockView& clocks);
  /// Follows the first announced tick 0 of the platoon (fdi/platoon_start); says so of others.
  void OnStart(const msg::PlatoonStart& m);
  /// A writer whose liveliness was lost (its agent died): its vehicles are free for another.
  void ReleaseLostWriter(const WriterOwnership::Handle& lost);
  void OnSample(const msg::SensorSample& m, const SampleInfo& info, Clock::time_point now);
  void OnTruth(const msg::VehicleTruth& t, const SampleInfo& info, Clock::time_point now);
  void OnScan(const msg::RoadsideScan& m, const SampleInfo& info, Clock::time_point now);
  /// After the pieces of a wake-up: who went silent, the communication alarms, the frames ready.
  void Step(Clock::time_point now);
  /// When Step next has something to do if no piece arrives first (a frame's wait ends, a
  /// vehicle's silence timeout): the monitor sleeps until then, or until a piece wakes it.
  std::optional<Clock::time_point> NextDeadline(Clock::time_point now) const;
  /// The FleetStatus (once a frame was processed) and the metrics, up to `now`; `run_ended`:
  /// the last status of the run (FleetStatus.run_ended).
  void PublishStatus(Clock::time_point now, const MonitorMatches& matches, bool run_ended = false);
  /// The summary and network lines at exit (after a last PublishStatus); `cpu_s`: the
  /// process's CPU time, over `samples` (all its platoons') for the CPU per sample.
  void LogSummary(double cpu_s, std::uint64_t samples) const;

  // A motorway (docs/MOTORWAY.md): several RSUs hear the platoon in turn; the one responsible
  // publishes its alarms and status (HandoverCoordinator decides, RsuMonitorApp carries it out).

  /// This monitor is RSU `rsu` of a motorway: it publishes nothing until it claims the platoon
  /// or adopts a handover, and keeps the frames it assembles meanwhile (the last
  /// kKeptFramesS) to run them then. With `range`, a vehicle's pieces are used only while the
  /// RSU's radio reaches it (counted out_of_range otherwise): the radio range emulated where no
  /// emulated radio is (one machine).
  void JoinMotorway(const std::string& rsu, std::optional<motorway::RadioRange> range);
  static constexpr double kKeptFramesS = 10.0;
  /// On a motorway the RSU hears a vehicle once its sample arrived in kHearingFraction of the
  /// frames of the last kHearingWindowS, until it arrives in fewer than kHearingLostFraction of
  /// them (ReceptionWindow): where a radio fades out, a vehicle is still heard now and then, and
  /// an RSU must neither take the platoon there nor lose and regain it with every fade.
  static constexpr double kHearingWindowS = 0.5;
  static constexpr double kHearingFraction = 0.9;
  static constexpr double kHearingLostFraction = 0.5;
  /// It publishes the platoon's alarms and status (always, but on a motorway).
  bool publishing() const { return publishing_; }
  /// Every vehicle of the platoon heard and none silent — on a motorway, each one received well
  /// too (kHearingFraction) — and since when (the platoon time of the newest tick heard when it
  /// began; NaN while not).
  bool HearsAll() const;
  double hearing_since_t_s() const { return hearing_since_t_s_; }
  /// The platoon time now, by the platoon's schedule and the monitor's wall clock (the tick due
  /// now; NaN before tick 0 is known).
  double platoon_t_s() const;
  std::int64_t last_processed_tick() const { return last_processed_tick_; }
  const std::string& monitor_run() const { return publisher_->monitor_run(); }
  /// When it last published the platoon's status (platoon clock, Unix ns; 0: never).
  std::int64_t last_status_unix_ns() const { return last_status_unix_ns_; }
  /// Takes the platoon on as a new monitoring run `monitor_run`: a fresh pipeline, warmed up
  /// on the frames kept, no alarm active.
  void Claim(const std::string& monitor_run);
  /// Stops publishing and gives its state after its last frame (the frames after it are kept:
  /// Resume).
  PlatoonHandoverState HandOver();
  /// Takes a handover back (not taken up): runs the frames kept since and publishes again.
  void Resume();
  /// Stops publishing (another RSU holds the platoon).
  void Yield();
  /// Continues `from_rsu`'s monitoring run `monitor_run` from its state: restores it, runs the
  /// frames kept after its tick (the ticks before the first of them as frames of which nothing
  /// arrived), records the handover, and clears the communication alarms of the vehicles it
  /// hears. @throws fdi::InvalidArgument for a state of another platoon or pipeline.
  void Adopt(const PlatoonHandoverState& state, const std::string& monitor_run,
             const std::string& from_rsu, std::int64_t sender_last_status_unix_ns);

 private:
  /// A frame ready for the pipeline, with which of its vehicles were absent.
  struct ReadyFrame {
    pipeline::MonitorFrame frame;
    std::int64_t newest_stamp_ns = 0;
    std::vector<char> absent;
  };
  /// Steps the pipeline on `f` and publishes what it says.
  void StepPipeline(const ReadyFrame& f);
  /// Runs the kept frames after last_processed_tick_ (filling missing ticks); returns how many.
  std::size_t RunKeptFrames();

  /// Publishes communication changes, stamped with the time of the last frame processed.
  void PublishCommunication();
  void ProcessFrame(const PendingFrame& p, Clock::time_point now);
  /// Brings the counters, each vehicle's network figures and the metrics up to `now`.
  void UpdateCounts(Clock::time_point now, const MonitorMatches& matches);
  template <class... Args>
  void Log(spdlog::level::level_enum level, fmt::format_string<Args...> format,
           Args&&... args) const {
    spdlog::log(level, "{}{}", prefix_, fmt::format(format, std::forward<Args>(args)...));
  }

  int platoon_;
  bool exit_at_end_;
  decision::DetectorKind detector_;
  const DiscoveredWriters& writers_;
  Sinks sinks_;
  std::string prefix_;
  scenario::Scenario scenario_;
  int n_ = 0;
  double period_s_ = 0.01;
  std::int64_t ticks_ = 0;
  std::unique_ptr<pipeline::FdiPipeline> pipeline_;
  std::unique_ptr<RoadsideSource> roadside_;
  std::unique_ptr<FrameAssembler> assembler_;
  std::unique_ptr<GapBridge> bridge_;
  std::unique_ptr<VehicleLiveness> liveness_;
  std::unique_ptr<ClockWatch> clock_watch_;
  std::unique_ptr<AlarmPublisher> publisher_;
  std::unique_ptr<FleetStatusBuilder> status_;
  std::unique_ptr<NetworkStats> network_;
  std::unique_ptr<MonitorMetrics> metrics_;
  std::vector<LinkStats> links_;
  // Each vehicle's samples and truth, and the roadside's scans, pass their gate (partition,
  // the platoon's schedule, owner writer) before they are used.
  std::vector<PieceGate> sample_gate_, truth_gate_;
  std::unique_ptr<PieceGate> scan_gate_;
  bool scan_size_logged_ = false;
  // The platoon's tick clock (fdi/platoon_start): no vehicle's piece ahead of it is used.
  std::unique_ptr<PlatoonSchedule> schedule_;
  /// The run's last tick was due kEndGraceS ago and every vehicle is silent.
  bool LastTicksLost() const;
  std::optional<Clock::time_point> all_silent_since_;  // while LastTicksLost()
  bool end_lost_ = false;                              // latched: finished() without them
  std::int64_t now_unix_ms_ = 0;
  const PlatoonClock* clock_ = nullptr;
  ClockView clocks_;           // as last set
  int clock_faults_ = 0;       // clock_fault alarms raised
  int schedule_warnings_ = 0;  // announcements not followed, logged so far

  std::int64_t last_processed_tick_ = -1;
  // The first tick of the current run of frames of which nothing arrived (−1: none).
  std::int64_t empty_since_tick_ = -1;
  double logged_frame_wait_s_ = 0.0;
  std::vector<decision::FdiEvent> events_, changes_;
  pipeline::MonitorFrame frame_;
  ReadyFrame ready_;
  // A motorway's.
  pipeline::PipelineOptions pipeline_options_;
  std::optional<motorway::RadioRange> range_;
  std::optional<ReceptionWindow> reception_;
  std::string rsu_;
  bool publishing_ = true;
  std::deque<ReadyFrame> kept_;
  double hearing_since_t_s_ = std::nan("");
  std::int64_t last_status_unix_ns_ = 0;
  std::int64_t handover_status_unix_ns_ = 0;  // the sender's last status, until ours
  std::string handover_from_;
  PendingFrame released_;
  MonitorCounters counters_;
};

}  // namespace fdi::services
