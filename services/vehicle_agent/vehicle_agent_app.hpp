#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fault_log.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/services/dds_node.hpp"
#include "fdi/services/listeners.hpp"
#include "fdi/services/runtime.hpp"
#include "fdi/services/writer_ownership.hpp"
#include "fdi/sim/fault.hpp"
#include "fdi/sim/sensor_fault_injector.hpp"
#include "fdi/sim/sensor_sample.hpp"
#include "fdi/sim/simulated_vehicle.hpp"
#include "fdiPubSubTypes.h"
#include "neighbour_replay.hpp"
#include "tick_zero.hpp"

namespace fdi::services {

/// Everything `vehicle_agent` takes. Defaults:
///   run (RunSelection: scenario required; platoon 0; seed, vehicles, duration: the
///   scenario's); vehicle 0; time_scale 1 (simulated seconds per wall
///   second); replay none (simulate); epoch_unix_ms none (tick 0 agreed over
///   fdi/platoon_start, tick_zero.hpp); start_lead_s 1 (vehicle 0 announces tick 0 this far
///   ahead of its decision, 0..kMaxStartLeadS);
///   neighbour_wait_s 0.1 (wall-clock wait past the tick's scheduled start for a neighbour's
///   truth of this tick, after which
///   the neighbour is extrapolated until it catches up); discovery_timeout_s 10 (wait for the
///   monitor and the neighbours before the first tick); linger_s 1 (time left to deliver the
///   last samples).
struct VehicleAgentConfig {
  NodeConfig node;
  RunSelection run;
  int vehicle = 0;
  double time_scale = 1.0;
  std::optional<std::string> replay;
  std::optional<std::int64_t> epoch_unix_ms;
  double start_lead_s = 1.0;
  double neighbour_wait_s = 0.1;
  double discovery_timeout_s = 10.0;
  double linger_s = 1.0;
};

/// One vehicle of the platoon as its own process (DESIGN §1). Each tick k, in the order of
/// PlatoonSimulator::Step: publish its truth at t_k, read its neighbours' truth at t_k for the
/// true gaps, Sense → publish the SensorSample → Control → Advance. Neighbours thereby step in
/// lock (bounded wait), and the agents of one platoon are paced by a common epoch.
class VehicleAgentApp {
 public:
  /// @throws scenario::ScenarioError, fdi::InvalidArgument for bad input; DdsError.
  explicit VehicleAgentApp(VehicleAgentConfig config);
  ~VehicleAgentApp();
  /// Runs until the last tick or a shutdown request. Returns the exit status.
  int Run();

 private:
  static constexpr std::int64_t kRing = 2048;
  /// A tick this far [s of wall clock] behind its schedule is simulated but not published.
  static constexpr double kStaleTickS = 2.0;
  struct TruthEntry {
    std::int64_t tick = -1;
    double t_s = 0.0;
    double position_m = 0.0;
    double speed_m_s = 0.0;
  };
  struct Neighbour {
    int vehicle = -1;
    double length_m = 0.0;
    // The neighbour's recent truth by tick % kRing: an agent that fell behind (stopped,
    // overloaded) replays its ticks against the neighbour's real past, not an extrapolation.
    std::vector<TruthEntry> ring;
    TruthEntry latest;
    bool lagging = false;
    // The writer this neighbour's truth is taken from (another one claiming the vehicle is
    // ignored while it talks).
    WriterOwnership owner;
    // Its partition (VehiclePartition): only a writer in it may speak for the neighbour.
    std::string partition;
  };

  void DrainTruth();
  /// The fault commands for this vehicle, applied at `tick` (time t_s) and logged.
  void DrainFaultCommands(std::int64_t tick, double t_s);
  /// The other agents' announcements that arrived: their fault logs merged into this one.
  void DrainAnnouncements();
  void MergeFaults(const msg::PlatoonStart& m);
  /// This vehicle's faults applied by its agent before this one started (restarted), each at
  /// the tick it was applied then, before that tick's readings.
  void ApplyOwnPast(std::int64_t tick);
  void Apply(const FaultAction& a);
  /// Waits for the neighbours' truth of `tick` until `due` (the tick's scheduled start) plus
  /// neighbour_wait_s; a neighbour whose truth has not come by then is extrapolated.
  void WaitForNeighbours(std::int64_t tick, std::chrono::steady_clock::time_point due);
  double NeighbourPosition(const Neighbour& n, std::int64_t tick, double t_s) const;
  /// Until tick 0 at `epoch`: drains the neighbours' truth (PlatoonSchedule disqualifies a
  /// writer already publishing).
  void AwaitTickZero(std::chrono::steady_clock::time_point epoch);
  /// An agent that starts `late_ticks` after tick 0 (restarted, or started late): replays the
  /// platoon locally for the neighbours' past (NeighbourReplay), said in the log.
  void ReplayThePast(std::int64_t late_ticks, double wall_period_s);
  void PublishTruth(std::int64_t tick, double t_s);
  void PublishSample(const sim::SensorSample& s);
  int RunSimulation();
  int RunReplay();
  void WaitForDiscovery(int neighbours);
  /// The steady-clock time of tick 0 (tick_zero.hpp): --epoch, else vehicle 0's announcement,
  /// else this agent's own clock (with a warning). Throws InvalidArgument when an announcement
  /// cannot be a common schedule.
  std::chrono::steady_clock::time_point AgreeOnTickZero();
  /// The first acceptable announcement of another agent that arrives by `deadline`.
  std::optional<StartAnnouncement> AwaitAnnouncement(
      std::chrono::steady_clock::time_point deadline);
  /// Announces tick 0 with this agent's fault log (again whenever the log grows).
  void Announce(std::int64_t epoch_unix_ms);

  VehicleAgentConfig config_;
  scenario::Scenario scenario_;
  sim::SimulatedVehicle* simulated_ = nullptr;  // the running simulation, if not replaying
  int n_ = 0;
  std::int64_t ticks_ = 0;
  // The platoon's tick clock once tick 0 is agreed: a neighbour's truth ahead of it is refused.
  std::unique_ptr<PlatoonSchedule> schedule_;
  std::unique_ptr<DdsNode> node_;
  Waker waker_;
  // Also the neighbours' truth writers that lost their liveliness (their agent died).
  LivelinessWaker truth_reader_events_{&waker_};
  eprosima::fastdds::dds::DataWriter* sample_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* truth_writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* truth_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* fault_reader_ = nullptr;
  DataWaker start_reader_events_{&waker_};
  eprosima::fastdds::dds::Topic* start_topic_ = nullptr;
  eprosima::fastdds::dds::DataReader* start_reader_ = nullptr;
  // Vehicle 0's from the start (the others' readers match it before it decides); another
  // agent's once it has adopted a tick 0.
  eprosima::fastdds::dds::DataWriter* start_writer_ = nullptr;
  std::vector<Neighbour> neighbours_;  // front first, then rear
  // Joined late (tick 0 already past): the neighbours' past from a local run of the platoon.
  std::unique_ptr<NeighbourReplay> replay_;
  // Run-time faults of a replayed vehicle, applied to the recorded readings (a simulated
  // vehicle takes them itself: SimulatedVehicle::AddFault, so its controller sees them too).
  std::unique_ptr<sim::SensorFaultInjector> replay_faults_;
  // The platoon's run-time faults (every agent holds and announces the whole log), and this
  // vehicle's of them not applied yet by this agent (applied by the agent it replaces).
  FaultLog fault_log_;
  std::vector<LoggedFault> own_past_;
  int fault_log_warnings_ = 0;
  std::optional<std::int64_t> announced_epoch_ms_;
  std::uint64_t seq_ = 0;
  msg::SensorSample sample_msg_;
  msg::VehicleTruth truth_msg_;
  double own_length_m_ = 0.0;
  double own_position_m_ = 0.0;
};

}  // namespace fdi::services
