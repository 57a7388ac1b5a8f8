#pragma once

#include <chrono>
#include <cstdint>
#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "fdi/io/run_csv_reader.hpp"
#include "fdi/pipeline/fdi_pipeline.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/services/dds_node.hpp"
#include "fdi/services/listeners.hpp"
#include "fdi/sim/simulated_vehicle.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {

/// Everything `rsu_monitor` takes. Defaults:
///   scenario (required: roster, parameters, roadside sensor noise); platoon 0;
///   seed and vehicles: the scenario's; duration_s: the scenario's;
///   frame_wait_s 0.1 (wall-clock wait for the rest of a frame once its first piece arrived);
///   silence_timeout_s 0.3 (a vehicle heard before and silent this long while the others go
///   on is lost: communication alarm); startup_grace_s 5 (a vehicle never heard is lost this
///   long after the first traffic); status_period_s 0.1 (FleetStatus, ~10 Hz);
///   replay none (roadside spacings from the vehicle truth; with a log: its recorded roadside
///   column); exit_at_end true (stop after the last tick of the run); linger_s 2 (time left to
///   deliver the last alarms).
struct RsuMonitorConfig {
  NodeConfig node;
  std::string scenario;
  int platoon = 0;
  std::optional<std::uint64_t> seed;
  std::optional<int> vehicles;
  std::optional<double> duration_s;
  double frame_wait_s = 0.1;
  double silence_timeout_s = 0.3;
  double startup_grace_s = 5.0;
  double status_period_s = 0.1;
  std::optional<std::string> replay;
  bool exit_at_end = true;
  double linger_s = 2.0;
};

/// What the monitor counted (also published in FleetStatus and logged at exit).
struct MonitorCounters {
  std::uint64_t samples = 0;            ///< Accepted samples.
  std::uint64_t frames = 0;             ///< Frames given to the pipeline.
  std::uint64_t incomplete_frames = 0;  ///< Of which some vehicle was missing.
  std::uint64_t late = 0;               ///< Samples for a tick already assembled.
  std::uint64_t duplicate = 0;          ///< A second sample of one vehicle and tick.
  std::uint64_t unknown = 0;            ///< Samples of a vehicle id outside the roster.
  std::uint64_t foreign_writer = 0;     ///< Samples of a second writer claiming a vehicle.
  std::uint64_t invalid = 0;            ///< Samples with an impossible tick or time.
  std::uint64_t suppressed_events = 0;  ///< Events of a silent vehicle not published.
  std::uint64_t alarms_published = 0;
};

/// The roadside unit (DESIGN §1): assembles one frame per tick from the roster's samples with
/// a bounded wait, emulates its roadside spacing sensor from the vehicles' truth (the only use
/// of truth), runs the libfdi pipeline and publishes Alarm changes and FleetStatus. It flags
/// and counts late, duplicated, out-of-order, invalid and foreign samples, and raises a
/// communication alarm for a vehicle that goes silent (suppressing its other alarms).
class RsuMonitorApp {
 public:
  /// @throws scenario::ScenarioError, fdi::InvalidArgument for bad input; DdsError.
  explicit RsuMonitorApp(RsuMonitorConfig config);
  ~RsuMonitorApp();
  int Run();
  const MonitorCounters& counters() const { return counters_; }

 private:
  using Clock = std::chrono::steady_clock;
  using Handle = eprosima::fastdds::dds::InstanceHandle_t;
  struct Slot {
    bool heard = false;
    Clock::time_point last_heard{};
    std::int64_t last_tick = -1;
    bool has_owner = false;
    Handle owner{};
    Clock::time_point owner_last{};
    bool has_truth_owner = false;
    Handle truth_owner{};
    Clock::time_point truth_owner_last{};
    bool stale = false;
    bool duplicate_alarm = false;
    Clock::time_point foreign_last{};
  };
  struct Pending {
    Clock::time_point first_arrival{};
    std::vector<sim::SensorSample> samples;
    std::vector<char> have;
    std::vector<double> position_m;
    std::vector<char> have_truth;
    std::int64_t newest_stamp_ns = 0;
  };

  void DrainSamples(Clock::time_point now);
  void DrainTruth(Clock::time_point now);
  bool AcceptWriter(Handle writer, bool* has_owner, Handle* owner, Clock::time_point* last,
                    Clock::time_point now) const;
  Pending& PendingFor(std::int64_t tick, Clock::time_point now);
  void CheckSilence(Clock::time_point now);
  void EmitReadyFrames(Clock::time_point now);
  void EmitFrame(std::int64_t tick, Pending& p);
  void HandleEvent(const decision::FdiEvent& e, const Pending& p);
  void Publish(const std::string& id, msg::Alarm* alarm);
  void PublishCommunication(int vehicle, const std::string& id, const std::string& event,
                            bool raised, const std::string& message);
  void PublishStatus();
  std::string AlarmId(const decision::FdiEvent& e) const;

  RsuMonitorConfig config_;
  scenario::Scenario scenario_;
  int n_ = 0;
  double period_s_ = 0.01;
  std::int64_t ticks_ = 0;
  std::unique_ptr<pipeline::FdiPipeline> pipeline_;
  std::unique_ptr<sim::RoadsideSensor> roadside_;
  std::unique_ptr<io::RunCsvReader> replay_;
  pipeline::MonitorFrame replay_frame_;
  bool replay_has_frame_ = false;
  std::unique_ptr<DdsNode> node_;
  Waker waker_;
  ReaderEvents sample_events_{&waker_}, truth_events_{&waker_};
  WriterEvents alarm_events_, status_events_;
  eprosima::fastdds::dds::DataReader* sample_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* truth_reader_ = nullptr;
  eprosima::fastdds::dds::DataWriter* alarm_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* status_writer_ = nullptr;

  std::string run_id_;
  std::vector<Slot> slots_;
  std::map<std::int64_t, Pending> pending_;
  std::int64_t last_emitted_ = -1;
  std::int64_t max_tick_seen_ = -1;
  std::int64_t last_processed_tick_ = -1;
  // Ticks per wall-clock second the platoon advances (measured): a vehicle is lost only if the
  // others went on by a good part of what the silence timeout allows, not in a global stall.
  double tick_rate_ = 0.0;
  std::int64_t rate_tick_ = -1;
  Clock::time_point rate_time_{};
  bool traffic_ = false;
  Clock::time_point first_traffic_{};
  std::set<std::int64_t> unknown_ids_;
  bool unknown_alarm_ = false;
  std::map<std::string, std::uint64_t> alarm_seq_;
  std::set<std::string> active_;  // alarm ids raised and published, not yet cleared
  std::vector<decision::FdiEvent> events_;
  pipeline::MonitorFrame frame_;
  std::vector<double> true_gap_m_;
  MonitorCounters counters_;
  msg::Alarm alarm_msg_;
  msg::FleetStatus status_msg_;
};

}  // namespace fdi::services
