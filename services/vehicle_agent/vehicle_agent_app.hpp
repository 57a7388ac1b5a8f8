#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "fault_commands.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/services/clock_service.hpp"
#include "fdi/services/dds_node.hpp"
#include "fdi/services/listeners.hpp"
#include "fdi/services/platoon_clock.hpp"
#include "fdi/services/platoon_schedule.hpp"
#include "fdi/services/runtime.hpp"
#include "fdi/sim/sensor_fault_injector.hpp"
#include "fdi/sim/sensor_sample.hpp"
#include "fdi/sim/simulated_vehicle.hpp"
#include "fdiPubSubTypes.h"
#include "neighbour_truth.hpp"
#include "start_agreement.hpp"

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
///   last samples); position_file none (where to write the vehicle's position every
///   kPositionEveryS of scenario time, fdi/io/position_file.hpp, for the lab's radio channel).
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
  std::optional<std::string> position_file;
};

/// One vehicle of the platoon as its own process (DESIGN §1). Each tick k, in the order of
/// PlatoonSimulator::Step: publish its truth at t_k, read its neighbours' truth at t_k for the
/// true gaps (NeighbourTruth), Sense → publish the SensorSample → Control → Advance. Neighbours
/// thereby step in lock (bounded wait), and the agents of one platoon are paced by a common epoch
/// (StartAgreement). Fault commands (FaultCommands) are taken before each tick's readings; an
/// agent that joins late replays the platoon's past (ReplayThePast). This class keeps the DDS
/// entities and the run loops.
class VehicleAgentApp {
 public:
  /// @throws scenario::ScenarioError, fdi::InvalidArgument for bad input; DdsError.
  explicit VehicleAgentApp(VehicleAgentConfig config);
  /// Runs until the last tick or a shutdown request. Returns the exit status.
  int Run();

 private:
  /// A tick this far [s of wall clock] behind its schedule is simulated but not published.
  static constexpr double kStaleTickS = 2.0;
  /// The position file is rewritten this often [s of scenario time]: 2 m at 20 m/s, well
  /// within the decorrelation distances of the radio presets (10 m, 25 m).
  static constexpr double kPositionEveryS = 0.1;

  /// The neighbours' truth that arrived (and their writers that lost their liveliness), into
  /// neighbours_.
  void DrainTruth();
  /// The fault commands that arrived, applied at `tick` (time t_s) and logged.
  void DrainFaultCommands(std::int64_t tick, double t_s);
  /// Where this vehicle's run-time faults go now: the running simulation, else the replay's.
  FaultTarget Target() const;
  /// Until tick 0 at `epoch`: drains the neighbours' truth (PieceGate disqualifies a writer
  /// already publishing).
  void AwaitTickZero(std::chrono::steady_clock::time_point epoch);
  /// When tick `tick` is due on the steady clock: its time on the platoon clock (tick 0 at
  /// the schedule's epoch), mapped through the platoon clock as it stands now.
  std::chrono::steady_clock::time_point Due(std::int64_t tick) const;
  void PublishTruth(std::int64_t tick, double t_s);
  void PublishSample(const sim::SensorSample& s);
  /// The position file's line for the truth at `t_s`, if there is a file; a failed write is
  /// logged once and the run goes on (the channel then keeps the last position).
  void WritePosition(double t_s, const sim::VehicleTruth& truth);
  int RunSimulation();
  int RunReplay();
  void WaitForDiscovery(int neighbours);

  VehicleAgentConfig config_;
  scenario::Scenario scenario_;
  int n_ = 0;
  std::int64_t ticks_ = 0;
  double own_length_m_ = 0.0;
  // The platoon's tick clock once tick 0 is agreed: a neighbour's truth ahead of it is refused.
  std::unique_ptr<PlatoonSchedule> schedule_;
  // The platoon's run-time faults (every agent holds and announces the whole log).
  std::unique_ptr<FaultCommands> faults_;
  // Run-time faults of a replayed vehicle, applied to the recorded readings (a simulated
  // vehicle takes them itself: SimulatedVehicle::AddFault, so its controller sees them too).
  std::unique_ptr<sim::SensorFaultInjector> replay_faults_;
  // The platoon clock this agent keeps or follows (outlives the clock service).
  PlatoonClock clock_;
  // The listeners before the node: the node's readers point at them until it is gone.
  ClockService::Listeners clock_listeners_;
  Waker waker_;
  // Also the neighbours' truth writers that lost their liveliness (their agent died).
  LivelinessWaker truth_reader_events_{&waker_};
  DataWaker start_reader_events_{&waker_};
  std::unique_ptr<DdsNode> node_;
  // What follows points into the node (its entities, its discovered writers): gone before it.
  eprosima::fastdds::dds::DataWriter* sample_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* truth_writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* truth_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* fault_reader_ = nullptr;
  std::unique_ptr<ClockService> clocks_;
  std::unique_ptr<StartAgreement> start_;
  std::unique_ptr<NeighbourTruth> neighbours_;  // simulating only
  sim::SimulatedVehicle* simulated_ = nullptr;  // the running simulation, if not replaying
  std::uint64_t seq_ = 0;
  bool position_failed_ = false;
  msg::SensorSample sample_msg_;
  msg::VehicleTruth truth_msg_;
};

}  // namespace fdi::services
