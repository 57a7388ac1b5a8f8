#include "vehicle_agent_app.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <map>

#include "fdi/common/error.hpp"
#include "fdi/io/position_file.hpp"
#include "fdi/io/run_csv_reader.hpp"
#include "fdi/services/conversions.hpp"
#include "fdi/services/runtime.hpp"
#include "fdi/services/steady_seconds.hpp"
#include "fdi/services/topics.hpp"
#include "fdi/sim/simulated_vehicle.hpp"
#include "past_replay.hpp"

namespace fdi::services {

using namespace eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

VehicleAgentApp::VehicleAgentApp(VehicleAgentConfig config) : config_(std::move(config)) {
  if (!(config_.time_scale > 0.0) || !std::isfinite(config_.time_scale)) {
    throw InvalidArgument("--time-scale must be a positive number");
  }
  if (config_.position_file && config_.replay) {
    throw InvalidArgument("--position-file is for a simulated vehicle, not with --replay");
  }
  SelectedRun run = LoadRun(config_.run);
  scenario_ = std::move(run.scenario);
  ticks_ = run.ticks;
  CheckWallClockLength(ticks_, scenario_.sim.period_s, config_.time_scale);
  n_ = scenario_.sim.platoon.vehicles();
  if (config_.vehicle < 0 || config_.vehicle >= n_) {
    throw InvalidArgument("--vehicle " + std::to_string(config_.vehicle) + " is not in 0.." +
                          std::to_string(n_ - 1) + " (scenario " + config_.run.scenario + ")");
  }
  const LocalRun local{config_.time_scale, ticks_, scenario_.sim.period_s};
  if (config_.epoch_unix_ms) {
    const StartVerdict v = CheckEpochOption(*config_.epoch_unix_ms, local, UnixMs());
    if (v.kind == StartVerdict::Kind::kRefuse) throw InvalidArgument(v.message);
    if (v.kind == StartVerdict::Kind::kAdoptWithWarning) spdlog::warn("{}", v.message);
  }
  if (!(config_.start_lead_s >= 0.0 && config_.start_lead_s <= kMaxStartLeadS)) {
    throw InvalidArgument("--start-lead must be within 0.." + std::to_string(kMaxStartLeadS) +
                          " s");
  }
  own_length_m_ = scenario_.sim.platoon.length_m[config_.vehicle];
  schedule_ = std::make_unique<PlatoonSchedule>(scenario_.sim.period_s);
  faults_ = std::make_unique<FaultCommands>(config_.run.platoon, config_.vehicle, n_);
  replay_faults_ = std::make_unique<sim::SensorFaultInjector>(scenario_.sim.seed, config_.vehicle);

  config_.node.name = "vehicle_agent_" + std::to_string(config_.run.platoon) + "_" +
                      std::to_string(config_.vehicle);
  if (config_.node.identity.empty()) {
    config_.node.identity =
        "p" + std::to_string(config_.run.platoon) + "_vehicle_" + std::to_string(config_.vehicle);
  }
  node_ = std::make_unique<DdsNode>(config_.node);
  // This vehicle's samples and truth go to its own partition (granted to it alone when secure).
  const std::string own = VehiclePartition(config_.run.platoon, config_.vehicle);
  sample_writer_ =
      node_->CreateWriter(node_->topic<msg::SensorSamplePubSubType>(kSensorSampleTopic),
                          SensorSampleWriterQos(), nullptr, own);
  fault_reader_ = node_->CreateReader(node_->topic<msg::FaultCommandPubSubType>(kFaultCommandTopic),
                                      FaultCommandReaderQos());
  ClockService::Options clock_options;
  clock_options.requester = config_.node.identity + "." + std::to_string(getpid());
  clock_options.vehicle = config_.vehicle;
  clocks_ =
      std::make_unique<ClockService>(*node_, clock_listeners_, clock_options,
                                     std::map<int, PlatoonClock*>{{config_.run.platoon, &clock_}});
  StartAgreement::Options start;
  start.platoon = config_.run.platoon;
  start.vehicle = config_.vehicle;
  start.vehicles = n_;
  start.run = local;
  start.epoch_unix_ms = config_.epoch_unix_ms;
  start.start_lead_s = config_.start_lead_s;
  start.discovery_timeout_s = config_.discovery_timeout_s;
  start_ = std::make_unique<StartAgreement>(*node_, start_reader_events_, waker_, start, *faults_,
                                            *schedule_, clock_, *clocks_);
  if (config_.replay) return;

  auto* truth_topic = node_->topic<msg::VehicleTruthPubSubType>(kVehicleTruthTopic);
  truth_writer_ = node_->CreateWriter(truth_topic, VehicleTruthWriterQos(), nullptr, own);
  neighbours_ =
      std::make_unique<NeighbourTruth>(scenario_.sim, config_.run.platoon, config_.vehicle, ticks_,
                                       node_->discovered_writers(), *schedule_);
  // Only the neighbours' truth arrives: their partitions (a ContentFilteredTopic would do it
  // too, but writer-side filtering crashes intermittently in Fast DDS 2.9).
  if (!neighbours_->empty()) {
    truth_reader_ = node_->CreateReader(truth_topic, VehicleTruthReaderQos(), &truth_reader_events_,
                                        neighbours_->partitions());
  }
}

void VehicleAgentApp::WaitForDiscovery(int neighbours) {
  const auto timeout = SteadySeconds(config_.discovery_timeout_s);
  const auto start = Clock::now();
  if (!WaitForMatch(sample_writer_, 1, timeout)) {
    spdlog::warn("no monitor matched within {} s; starting anyway", config_.discovery_timeout_s);
  }
  if (truth_reader_ != nullptr && neighbours > 0) {
    if (!WaitForMatch(truth_reader_, neighbours, timeout) ||
        !WaitForMatch(truth_writer_, neighbours, timeout)) {
      spdlog::warn("not every neighbour matched within {} s; starting anyway",
                   config_.discovery_timeout_s);
    }
  }
  spdlog::info("discovery took {:.2f} s",
               std::chrono::duration<double>(Clock::now() - start).count());
}

Clock::time_point VehicleAgentApp::Due(std::int64_t tick) const {
  const double since_epoch_ns =
      static_cast<double>(tick) * scenario_.sim.period_s / config_.time_scale * 1e9;
  return clock_.ToSteady(schedule_->epoch_unix_ms() * 1000000 +
                         static_cast<std::int64_t>(std::llround(since_epoch_ns)));
}

int VehicleAgentApp::Run() { return config_.replay ? RunReplay() : RunSimulation(); }

void VehicleAgentApp::DrainTruth() {
  if (truth_reader_ == nullptr) return;
  for (const auto& lost : truth_reader_events_.TakeLostWriters()) neighbours_->WriterLost(lost);
  msg::VehicleTruth t;
  SampleInfo info;
  const std::int64_t now_unix_ms = clock_.NowMsOrRealtime();
  while (truth_reader_->take_next_sample(&t, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) neighbours_->Take(t, info.publication_handle, now_unix_ms, Clock::now());
  }
}

void VehicleAgentApp::AwaitTickZero(Clock::time_point epoch) {
  // The neighbours' truth is judged before tick 0 too: a writer publishing already is ahead of
  // the schedule (a rogue publisher started before the agents) and is disqualified before it
  // could own a neighbour at tick 0 with a tick that happens to lie within the allowance.
  while (Clock::now() < epoch && !ShutdownRequested()) {
    DrainTruth();
    waker_.WaitUntil(epoch);
  }
}

FaultTarget VehicleAgentApp::Target() const {
  FaultTarget target;
  if (simulated_ != nullptr) {
    target.simulated = simulated_;
  } else {
    target.replayed = replay_faults_.get();
  }
  return target;
}

void VehicleAgentApp::DrainFaultCommands(std::int64_t tick, double t_s) {
  msg::FaultCommand c;
  SampleInfo info;
  while (fault_reader_->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
    // Logged and announced: an agent restarted later replays it at this tick.
    if (info.valid_data && faults_->Take(c, tick, t_s, Target())) start_->FaultLogGrew();
  }
}

void VehicleAgentApp::PublishTruth(std::int64_t tick, double t_s) {
  truth_msg_.platoon_id(static_cast<std::uint32_t>(config_.run.platoon));
  truth_msg_.vehicle_id(static_cast<std::uint32_t>(config_.vehicle));
  truth_msg_.tick(tick);
  truth_msg_.t_s(t_s);
  truth_msg_.length_m(own_length_m_);
  WriteInPlatoonTime(truth_writer_, &truth_msg_, clock_);
}

void VehicleAgentApp::WritePosition(double t_s, const sim::VehicleTruth& truth) {
  if (!config_.position_file || position_failed_) return;
  try {
    io::WritePositionFile(*config_.position_file, {t_s, truth.position_m, truth.x_m, truth.y_m});
  } catch (const InvalidArgument& e) {
    position_failed_ = true;
    spdlog::error("{} (no more position updates in this run)", e.what());
  }
}

void VehicleAgentApp::PublishSample(const sim::SensorSample& s) {
  ToMessage(s, static_cast<std::uint32_t>(config_.run.platoon), seq_++, MonotonicNs(),
            &sample_msg_);
  WriteInPlatoonTime(sample_writer_, &sample_msg_, clock_);
}

int VehicleAgentApp::RunSimulation() {
  const sim::SimulationConfig& sc = scenario_.sim;
  sim::SimulatedVehicle vehicle(sc, config_.vehicle, sim::InitialStates(sc)[config_.vehicle]);
  simulated_ = &vehicle;
  const sim::ReferenceProfile reference = sc.Reference();
  const sim::RoadProfile road(sc.road);
  // Where the vehicle starts, before the network is needed: the lab's radio channel knows it
  // before the first datagram. A file that cannot be written is bad input (it throws).
  if (config_.position_file) {
    const sim::VehicleTruth& start = vehicle.truth();
    io::WritePositionFile(*config_.position_file, {0.0, start.position_m, start.x_m, start.y_m});
  }
  const std::int64_t position_every =
      std::max<std::int64_t>(1, std::llround(kPositionEveryS / sc.period_s));
  WaitForDiscovery(static_cast<int>(neighbours_->size()));
  if (!start_->AgreeOnTickZero()) return kExitOk;
  const Clock::time_point epoch = Due(0);
  const double wall_period_s = sc.period_s / config_.time_scale;
  spdlog::info("vehicle {} of platoon {} ({} vehicles): {} ticks of {} s at time-scale {}",
               config_.vehicle, config_.run.platoon, n_, ticks_, sc.period_s, config_.time_scale);
  const auto late = std::chrono::duration<double>(Clock::now() - epoch).count();
  const bool joined_late = late > wall_period_s;
  start_->DrainAnnouncements();
  if (joined_late) {
    neighbours_->UseReplay(ReplayThePast(sc, neighbours_->vehicles(),
                                         static_cast<std::int64_t>(late / wall_period_s),
                                         wall_period_s, *faults_));
  }
  AwaitTickZero(epoch);
  bool behind = joined_late;
  std::int64_t unpublished = 0;
  for (std::int64_t k = 0; k < ticks_; ++k) {
    // Through the platoon clock at every tick: its drift against this host's is followed.
    const Clock::time_point due = Due(k);
    const auto now = Clock::now();
    if (behind && due >= now) {
      behind = false;
      spdlog::info(
          "caught up with the platoon at tick {}: position {:.9f} m, speed {:.9f} m/s ({} ticks "
          "more than {} s behind their schedule simulated, not published)",
          k, vehicle.truth().position_m, vehicle.truth().speed_m_s, unpublished, kStaleTickS);
    }
    // A tick far behind its schedule (this agent joined late, or was stopped) is simulated but
    // not published: the monitor released its frame long ago (it waits at most
    // --max-frame-wait, 1 s) and the neighbours are past it. Catching up is then simulation
    // alone, not a burst of thousands of late samples on the network.
    const bool stale = now - due > SteadySeconds(kStaleTickS);
    if (!SleepUntil(due)) break;
    const double t = static_cast<double>(k) * sc.period_s;
    const sim::VehicleTruth& truth = vehicle.truth();
    FillTruthState(truth, &truth_msg_);
    if (k % position_every == 0) WritePosition(t, truth);
    if (stale) {
      ++unpublished;
      DrainTruth();  // the neighbours' live truth, into the ring
    } else {
      PublishTruth(k, t);
      // The wait is anchored to the tick's schedule, not to now: waiting for a neighbour never
      // puts an agent more than neighbour_wait behind its schedule. (Anchored to now, a network
      // delay longer than the tick period made every agent wait at every tick: the agents
      // drifted apart by seconds and the monitor's frames lost whole vehicles.)
      neighbours_->WaitFor(
          k, due + SteadySeconds(config_.neighbour_wait_s), config_.neighbour_wait_s,
          [this] { DrainTruth(); }, [this](Clock::time_point until) { waker_.WaitUntil(until); });
    }
    start_->DrainAnnouncements();
    faults_->ApplyOwnPast(k, Target());
    // A command that arrives while this agent catches up is applied once it is live, "now"
    // being the platoon's current tick.
    if (!stale) DrainFaultCommands(k, t);

    const NeighbourTruth::Gaps gaps = neighbours_->GapsAt(k, t, truth.position_m, own_length_m_);
    const double v_ref = reference.SpeedAt(t);
    sim::SensorSample s = vehicle.Sense(k, t, v_ref, gaps.front_m, gaps.rear_m);
    if (!stale) PublishSample(s);
    vehicle.Control(sc.platoon.DesiredGap(v_ref));
    vehicle.Advance(road);
  }
  simulated_ = nullptr;
  const bool interrupted = ShutdownRequested();
  // Let reliable readers receive the last samples before the entities go.
  sample_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(config_.linger_s));
  truth_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(config_.linger_s));
  std::string lagged;
  for (int v : neighbours_->vehicles()) {
    if (const std::int64_t n = neighbours_->lagged_ticks(v)) {
      lagged += fmt::format("{}vehicle {} {} ticks", lagged.empty() ? "" : ", ", v, n);
    }
  }
  spdlog::info(
      "vehicle {} {} after {} samples{}", config_.vehicle, interrupted ? "stopped" : "finished",
      seq_, lagged.empty() ? std::string() : " (neighbours' truth extrapolated: " + lagged + ")");
  return kExitOk;
}

int VehicleAgentApp::RunReplay() {
  io::RunCsvReader reader(*config_.replay);
  pipeline::MonitorFrame frame;
  WaitForDiscovery(0);
  if (!start_->AgreeOnTickZero()) return kExitOk;
  start_->DrainAnnouncements();
  while (reader.Next(&frame)) {
    if (frame.tick >= ticks_) break;
    if (reader.vehicles() != n_) {
      throw InvalidArgument(*config_.replay + " has " + std::to_string(reader.vehicles()) +
                            " vehicles, the scenario " + std::to_string(n_));
    }
    if (!SleepUntil(Due(frame.tick))) break;
    start_->DrainAnnouncements();
    faults_->ApplyOwnPast(frame.tick, Target());
    DrainFaultCommands(frame.tick, frame.t_s);
    sim::SensorSample s = frame.samples[static_cast<std::size_t>(config_.vehicle)];
    s.vehicle = config_.vehicle;
    replay_faults_->ApplyTo(&s, frame.t_s);
    PublishSample(s);
  }
  sample_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(config_.linger_s));
  spdlog::info("vehicle {} replayed {} samples", config_.vehicle, seq_);
  return kExitOk;
}

}  // namespace fdi::services
