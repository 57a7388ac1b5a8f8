#include "vehicle_agent_app.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "fdi/common/error.hpp"
#include "fdi/io/run_csv_reader.hpp"
#include "fdi/services/conversions.hpp"
#include "fdi/services/runtime.hpp"
#include "fdi/services/topics.hpp"
#include "fdi/sim/simulated_vehicle.hpp"

namespace fdi::services {

using namespace eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

namespace {

Clock::duration Seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

VehicleAgentApp::VehicleAgentApp(VehicleAgentConfig config) : config_(std::move(config)) {
  if (!(config_.time_scale > 0.0) || !std::isfinite(config_.time_scale)) {
    throw InvalidArgument("--time-scale must be a positive number");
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
  if (config_.epoch_unix_ms) {
    const StartVerdict v =
        CheckEpochOption(*config_.epoch_unix_ms,
                         LocalRun{config_.time_scale, ticks_, scenario_.sim.period_s}, UnixMs());
    if (v.kind == StartVerdict::Kind::kRefuse) throw InvalidArgument(v.message);
    if (v.kind == StartVerdict::Kind::kAdoptWithWarning) spdlog::warn("{}", v.message);
  }
  own_length_m_ = scenario_.sim.platoon.length_m[config_.vehicle];
  schedule_ = std::make_unique<PlatoonSchedule>(scenario_.sim.period_s);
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
  if (!(config_.start_lead_s >= 0.0 && config_.start_lead_s <= kMaxStartLeadS)) {
    throw InvalidArgument("--start-lead must be within 0.." + std::to_string(kMaxStartLeadS) +
                          " s");
  }
  start_topic_ = node_->topic<msg::PlatoonStartPubSubType>(kPlatoonStartTopic);
  start_reader_ = node_->CreateReader(start_topic_, PlatoonStartReaderQos(), &start_reader_events_);
  if (config_.vehicle == 0)
    start_writer_ = node_->CreateWriter(start_topic_, PlatoonStartWriterQos());
  if (config_.replay) return;

  auto* truth_topic = node_->topic<msg::VehicleTruthPubSubType>(kVehicleTruthTopic);
  truth_writer_ = node_->CreateWriter(truth_topic, VehicleTruthWriterQos(), nullptr, own);
  const std::vector<sim::LongitudinalState> initial = sim::InitialStates(scenario_.sim);
  for (int v : {config_.vehicle - 1, config_.vehicle + 1}) {
    if (v < 0 || v >= n_) continue;
    Neighbour nb;
    nb.vehicle = v;
    nb.length_m = scenario_.sim.platoon.length_m[v];
    // The state at t_0 is known to everybody: seed the ring with it.
    nb.latest = {0, 0.0, initial[v].position_m, initial[v].speed_m_s};
    nb.ring.assign(static_cast<std::size_t>(kRing), TruthEntry{});
    nb.ring[0] = nb.latest;
    nb.partition = VehiclePartition(config_.run.platoon, v);
    neighbours_.push_back(nb);
  }
  // Only the neighbours' truth arrives: their partitions (a ContentFilteredTopic would do it
  // too, but writer-side filtering crashes intermittently in Fast DDS 2.9).
  std::vector<std::string> partitions;
  for (const Neighbour& nb : neighbours_) partitions.push_back(nb.partition);
  if (!partitions.empty()) {
    truth_reader_ = node_->CreateReader(truth_topic, VehicleTruthReaderQos(), &truth_reader_events_,
                                        partitions);
  }
}

// The node goes first: its readers and writers still point at the listener members.
VehicleAgentApp::~VehicleAgentApp() { node_.reset(); }

void VehicleAgentApp::WaitForDiscovery(int neighbours) {
  const auto timeout = Seconds(config_.discovery_timeout_s);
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

void VehicleAgentApp::Announce(std::int64_t epoch_unix_ms) {
  if (start_writer_ == nullptr) {
    start_writer_ = node_->CreateWriter(start_topic_, PlatoonStartWriterQos());
  }
  msg::PlatoonStart m;
  m.platoon_id(static_cast<std::uint32_t>(config_.run.platoon));
  m.vehicle_id(static_cast<std::uint32_t>(config_.vehicle));
  m.epoch_unix_ms(epoch_unix_ms);
  m.time_scale(config_.time_scale);
  m.ticks(ticks_);
  ToMessage(fault_log_, &m);
  announced_epoch_ms_ = epoch_unix_ms;
  start_writer_->write(&m);
}

void VehicleAgentApp::MergeFaults(const msg::PlatoonStart& m) {
  // A flood of bad announcements is said a few times, not once each.
  const auto warn = [&](const std::string& line) {
    if (++fault_log_warnings_ <= 5) spdlog::warn("{}", line);
  };
  std::vector<std::string> problems;
  bool learned = false, own = false;
  for (const LoggedFault& e : FromMessage(m, n_, &problems)) {
    switch (fault_log_.Add(e)) {
      case FaultLog::Merge::kAdded:
        learned = true;
        if (e.vehicle == config_.vehicle) {
          own_past_.push_back(e);
          own = true;
        }
        break;
      case FaultLog::Merge::kKnown:
        break;
      case FaultLog::Merge::kConflict:
        warn(
            fmt::format("vehicle {} announces '{}' as vehicle {}'s run-time fault {}, unlike the "
                        "one known: ignored",
                        m.vehicle_id(), Describe(e), e.vehicle, e.index));
        break;
      case FaultLog::Merge::kFull:
        warn(fmt::format("the platoon's fault log holds {} entries already: '{}' not kept",
                         FaultLog::kCapacity, Describe(e)));
        break;
    }
  }
  for (const std::string& p : problems) {
    warn(fmt::format("vehicle {} announces {}: left out", m.vehicle_id(), p));
  }
  if (own) {
    std::stable_sort(own_past_.begin(), own_past_.end(),
                     [](const LoggedFault& a, const LoggedFault& b) { return a.tick < b.tick; });
  }
  // Every agent holds the whole log: it outlives the agent that applied a command.
  if (learned && announced_epoch_ms_) Announce(*announced_epoch_ms_);
}

void VehicleAgentApp::DrainAnnouncements() {
  msg::PlatoonStart m;
  SampleInfo info;
  while (start_reader_->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data || static_cast<int>(m.platoon_id()) != config_.run.platoon ||
        static_cast<int>(m.vehicle_id()) == config_.vehicle) {
      continue;
    }
    MergeFaults(m);
  }
}

std::optional<StartAnnouncement> VehicleAgentApp::AwaitAnnouncement(Clock::time_point deadline) {
  msg::PlatoonStart m;
  SampleInfo info;
  for (;;) {
    while (start_reader_->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || static_cast<int>(m.platoon_id()) != config_.run.platoon ||
          static_cast<int>(m.vehicle_id()) == config_.vehicle) {
        continue;
      }
      StartAnnouncement a;
      a.vehicle = static_cast<int>(m.vehicle_id());
      a.epoch_unix_ms = m.epoch_unix_ms();
      a.time_scale = m.time_scale();
      a.ticks = m.ticks();
      a.source_unix_ms = static_cast<std::int64_t>(info.source_timestamp.seconds()) * 1000 +
                         info.source_timestamp.nanosec() / 1000000;
      a.received_unix_ms = UnixMs();
      MergeFaults(m);
      return a;
    }
    if (Clock::now() >= deadline || ShutdownRequested()) return std::nullopt;
    waker_.WaitUntil(deadline);
  }
}

Clock::time_point VehicleAgentApp::AgreeOnTickZero() {
  // Tick 0 at `unix_ms` (this host's clock): the schedule this agent follows from now on.
  const auto to_steady = [this](std::int64_t unix_ms) {
    schedule_->Follow(unix_ms, config_.time_scale);
    return Clock::now() + std::chrono::milliseconds(unix_ms - UnixMs());
  };
  if (config_.epoch_unix_ms) {
    spdlog::info("tick 0 at {} (Unix ms, --epoch)", *config_.epoch_unix_ms);
    Announce(*config_.epoch_unix_ms);
    return to_steady(*config_.epoch_unix_ms);
  }
  const auto timeout = Seconds(config_.discovery_timeout_s);
  std::optional<StartAnnouncement> found;
  if (config_.vehicle == 0) {
    if (!WaitForMatch(start_writer_, n_ - 1, timeout)) {
      spdlog::warn(
          "only {} of the other {} agents matched within {} s: deciding tick 0 anyway "
          "(the others join late)",
          MatchedReaders(start_writer_), n_ - 1, config_.discovery_timeout_s);
    }
    // Agents already running (this agent restarted): their announcements arrive right after
    // their writers match; adopt their schedule instead of starting a new one.
    if (MatchedWriters(start_reader_) > 0) found = AwaitAnnouncement(Clock::now() + Seconds(1.0));
    if (!found) {
      const std::int64_t epoch =
          UnixMs() + static_cast<std::int64_t>(std::llround(config_.start_lead_s * 1000.0));
      spdlog::info("tick 0 at {} (Unix ms, decided by this leader, {} s ahead)", epoch,
                   config_.start_lead_s);
      Announce(epoch);
      return to_steady(epoch);
    }
  } else {
    found = AwaitAnnouncement(Clock::now() + timeout);
  }
  if (!found) {
    if (ShutdownRequested()) return Clock::now();
    const std::int64_t epoch = UnixMs();
    spdlog::warn(
        "no tick 0 announced on {} within {} s (is vehicle 0's agent running?): "
        "starting on this agent's own clock at {}; agents that start apart leave "
        "incomplete frames (pass one --epoch to all on synchronised clocks)",
        kPlatoonStartTopic, config_.discovery_timeout_s, epoch);
    Announce(epoch);
    return to_steady(epoch);
  }
  const LocalRun run{config_.time_scale, ticks_, scenario_.sim.period_s};
  const StartVerdict verdict = CheckStart(*found, run, UnixMs());
  if (verdict.kind == StartVerdict::Kind::kRefuse) throw InvalidArgument(verdict.message);
  if (verdict.kind == StartVerdict::Kind::kAdoptWithWarning) spdlog::warn("{}", verdict.message);
  spdlog::info("tick 0 at {} (Unix ms, announced by vehicle {})", found->epoch_unix_ms,
               found->vehicle);
  Announce(found->epoch_unix_ms);
  return to_steady(found->epoch_unix_ms);
}

int VehicleAgentApp::Run() { return config_.replay ? RunReplay() : RunSimulation(); }

void VehicleAgentApp::DrainTruth() {
  if (truth_reader_ == nullptr) return;
  // A neighbour whose truth writer lost its liveliness (its agent died): the writer of its
  // restarted agent takes it over at once, not after kOwnerTakeover of extrapolation.
  for (const auto& lost : truth_reader_events_.TakeLostWriters()) {
    for (Neighbour& nb : neighbours_) {
      if (nb.owner.ReleaseParticipantOf(lost)) {
        spdlog::info("vehicle {}'s truth writer lost its liveliness: a new writer may take it over",
                     nb.vehicle);
      }
    }
  }
  msg::VehicleTruth t;
  SampleInfo info;
  const std::int64_t now_unix_ms = UnixMs();
  while (truth_reader_->take_next_sample(&t, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data || static_cast<int>(t.platoon_id()) != config_.run.platoon) continue;
    for (Neighbour& nb : neighbours_) {
      if (static_cast<int>(t.vehicle_id()) != nb.vehicle) continue;
      // Written in the neighbour's partition (not another vehicle speaking for it).
      if (!nb.owner.Owns(info.publication_handle) &&
          !node_->discovered_writers().WritesOnlyIn(info.publication_handle, nb.partition)) {
        break;
      }
      // Before ownership: a writer ahead of the platoon's schedule never speaks for the vehicle
      // (a rogue publisher started before the agents).
      if (schedule_->known() && schedule_->Ahead(t.tick(), now_unix_ms)) {
        if (nb.owner.Disqualify(info.publication_handle)) {
          spdlog::warn("{}", schedule_->AheadMessage(nb.vehicle, "truth", t.tick(), now_unix_ms));
        }
        break;
      }
      const auto verdict = nb.owner.Accept(info.publication_handle, Clock::now());
      if (verdict == WriterOwnership::Verdict::kForeign) break;  // a second writer: ignored
      if (verdict == WriterOwnership::Verdict::kTakenOver) {
        spdlog::info("a new writer took over vehicle {}'s truth at tick {}", nb.vehicle, t.tick());
      }
      if (!std::isfinite(t.position_m()) || !std::isfinite(t.speed_m_s()) || t.tick() < 0 ||
          t.tick() > ticks_) {
        break;
      }
      TruthEntry e{t.tick(), t.t_s(), t.position_m(), t.speed_m_s()};
      nb.ring[static_cast<std::size_t>(t.tick() % kRing)] = e;
      if (e.tick >= nb.latest.tick) nb.latest = e;
      break;
    }
  }
}

void VehicleAgentApp::WaitForNeighbours(std::int64_t tick, Clock::time_point due) {
  // The wait is anchored to the tick's schedule, not to now: waiting for a neighbour never puts
  // an agent more than neighbour_wait behind its schedule. (Anchored to now, a network delay
  // longer than the tick period made every agent wait at every tick: the agents drifted apart
  // by seconds and the monitor's frames lost whole vehicles.)
  const auto deadline = due + Seconds(config_.neighbour_wait_s);
  for (;;) {
    DrainTruth();
    bool waiting = false;
    for (Neighbour& nb : neighbours_) {
      if (nb.latest.tick >= tick) {
        if (nb.lagging) spdlog::info("vehicle {} caught up at tick {}", nb.vehicle, tick);
        nb.lagging = false;
      } else if (!nb.lagging) {
        waiting = true;
      }
    }
    if (!waiting) return;
    if (Clock::now() >= deadline || ShutdownRequested()) {
      for (Neighbour& nb : neighbours_) {
        if (nb.latest.tick < tick && !nb.lagging) {
          nb.lagging = true;
          spdlog::warn("no truth of vehicle {} for tick {} within {} s: extrapolating it",
                       nb.vehicle, tick, config_.neighbour_wait_s);
        }
      }
      return;
    }
    waker_.WaitUntil(deadline);
  }
}

double VehicleAgentApp::NeighbourPosition(const Neighbour& nb, std::int64_t tick,
                                          double t_s) const {
  const TruthEntry& e = nb.ring[static_cast<std::size_t>(tick % kRing)];
  if (e.tick == tick) return e.position_m;
  // A tick before this agent joined, not received: the local replay of the platoon has it.
  if (replay_ != nullptr) {
    if (const auto p = replay_->Position(nb.vehicle, tick)) return *p;
  }
  // Missing: extrapolate the nearest earlier state at constant speed (the newest one if the
  // neighbour is behind), never backwards from a state far ahead.
  const TruthEntry* from = &nb.latest;
  if (nb.latest.tick > tick) {
    for (std::int64_t back = 1; back < kRing && tick - back >= 0; ++back) {
      const TruthEntry& b = nb.ring[static_cast<std::size_t>((tick - back) % kRing)];
      if (b.tick == tick - back) {
        from = &b;
        break;
      }
    }
  }
  return from->position_m + from->speed_m_s * (t_s - from->t_s);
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

void VehicleAgentApp::ReplayThePast(std::int64_t late_ticks, double wall_period_s) {
  if (late_ticks <= 0) return;
  std::string faults;
  for (const LoggedFault& e : fault_log_.entries()) {
    faults +=
        fmt::format("{}{} (applied at tick {})", faults.empty() ? "" : "; ", Describe(e), e.tick);
  }
  spdlog::info("run-time faults of the platoon before this join: {} ({} of this vehicle){}{}",
               fault_log_.entries().size(), own_past_.size(), faults.empty() ? "" : ": ", faults);
  if (neighbours_.empty()) return;
  // Beyond the ticks already past, those that pass until the neighbours' live truth arrives
  // (the replay itself, a discovery): 5 s of wall clock.
  const auto margin = static_cast<std::int64_t>(5.0 / wall_period_s);
  std::vector<int> ids;
  for (const Neighbour& nb : neighbours_) ids.push_back(nb.vehicle);
  const auto start = Clock::now();
  replay_ = std::make_unique<NeighbourReplay>(scenario_.sim, ids, late_ticks + margin,
                                              fault_log_.entries());
  spdlog::info(
      "joined {} ticks after tick 0: the neighbours' past from a local run of the scenario "
      "({} ticks in {:.2f} s, {} run-time faults replayed)",
      late_ticks, replay_->ticks(), std::chrono::duration<double>(Clock::now() - start).count(),
      replay_->faults_replayed());
  for (const std::string& p : replay_->problems()) {
    spdlog::warn("a run-time fault not replayed: {}", p);
  }
  if (late_ticks + margin > NeighbourReplay::kMaxTicks) {
    spdlog::warn(
        "ticks after {} are extrapolated at constant speed until the neighbours' truth "
        "arrives",
        NeighbourReplay::kMaxTicks);
  }
}

void VehicleAgentApp::Apply(const FaultAction& a) {
  if (simulated_ != nullptr) {
    services::Apply(a, simulated_);
  } else {
    services::Apply(a, replay_faults_.get());
  }
}

void VehicleAgentApp::ApplyOwnPast(std::int64_t tick) {
  std::size_t applied = 0;
  for (; applied < own_past_.size() && own_past_[applied].tick <= tick; ++applied) {
    const LoggedFault& e = own_past_[applied];
    try {
      Apply(e.action);
    } catch (const InvalidArgument& ex) {
      spdlog::warn("a run-time fault of this vehicle's past not applied: {}", ex.what());
      continue;
    }
    if (e.tick < tick) {
      spdlog::warn("{}: learned late, applied at tick {} instead of tick {}", Describe(e), tick,
                   e.tick);
    } else {
      spdlog::info("fault of this vehicle's past, applied again at tick {}: {}", tick, Describe(e));
    }
  }
  own_past_.erase(own_past_.begin(), own_past_.begin() + static_cast<std::ptrdiff_t>(applied));
}

void VehicleAgentApp::DrainFaultCommands(std::int64_t tick, double t_s) {
  msg::FaultCommand c;
  SampleInfo info;
  while (fault_reader_->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data || static_cast<int>(c.platoon_id()) != config_.run.platoon ||
        static_cast<int>(c.vehicle_id()) != config_.vehicle) {
      continue;
    }
    if (fault_log_.full()) {
      spdlog::warn(
          "fault command refused: the platoon has had {} run-time fault commands, the most "
          "its fault log keeps for an agent that restarts",
          FaultLog::kCapacity);
      continue;
    }
    FaultAction action;
    action.clear = c.clear();
    std::optional<sim::Component> comp;
    if (!c.component_name().empty()) comp = sim::ParseComponent(c.component_name());
    if (action.clear) {
      if (!c.component_name().empty() && !comp) {
        spdlog::warn("fault command refused: unknown component '{}' (components: {})",
                     c.component_name(), sim::ComponentNames());
        continue;
      }
      action.component = comp;
      Apply(action);
      spdlog::info("fault command: cleared the {}faults of {}",
                   simulated_ != nullptr ? "" : "run-time ",
                   comp ? std::string(sim::ComponentName(*comp)) : "every component");
    } else {
      const std::optional<sim::FaultKind> kind = sim::ParseFaultKind(c.kind());
      const bool replay_only_unsupported =
          !simulated_ && comp &&
          (*comp == sim::Component::kGps || *comp == sim::Component::kActuator);
      if (!comp || !kind || replay_only_unsupported) {
        spdlog::warn(
            "fault command refused: component '{}' kind '{}' (components: {}; a replayed vehicle "
            "takes no gps or actuator fault; kinds: {})",
            c.component_name(), c.kind(), sim::ComponentNames(), sim::FaultKindNames());
        continue;
      }
      sim::FaultSpec& f = action.fault;
      f.vehicle = config_.vehicle;
      f.component = *comp;
      f.kind = *kind;
      if (std::isfinite(c.value())) f.value = c.value();
      if ((f.kind != sim::FaultKind::kStuck && f.kind != sim::FaultKind::kDropout) && !f.value) {
        spdlog::warn("fault command refused: kind {} needs a value", c.kind());
        continue;
      }
      f.start_s = std::isfinite(c.start_s()) ? c.start_s() : t_s;
      f.end_s = std::isfinite(c.end_s()) ? c.end_s() : sim::kForever;
      try {
        Apply(action);
      } catch (const InvalidArgument& e) {
        spdlog::warn("fault command refused: {}", e.what());
        continue;
      }
      spdlog::info("fault command: {}", sim::Describe(f));
    }
    // Logged and announced: an agent restarted later replays it at this tick.
    fault_log_.Add(
        LoggedFault{config_.vehicle, fault_log_.NextIndex(config_.vehicle), tick, action});
    if (announced_epoch_ms_) Announce(*announced_epoch_ms_);
  }
}

void VehicleAgentApp::PublishTruth(std::int64_t tick, double t_s) {
  truth_msg_.platoon_id(static_cast<std::uint32_t>(config_.run.platoon));
  truth_msg_.vehicle_id(static_cast<std::uint32_t>(config_.vehicle));
  truth_msg_.tick(tick);
  truth_msg_.t_s(t_s);
  truth_msg_.length_m(own_length_m_);
  truth_writer_->write(&truth_msg_);
}

void VehicleAgentApp::PublishSample(const sim::SensorSample& s) {
  ToMessage(s, static_cast<std::uint32_t>(config_.run.platoon), seq_++, MonotonicNs(),
            &sample_msg_);
  sample_writer_->write(&sample_msg_);
}

int VehicleAgentApp::RunSimulation() {
  const sim::SimulationConfig& sc = scenario_.sim;
  sim::SimulatedVehicle vehicle(sc, config_.vehicle, sim::InitialStates(sc)[config_.vehicle]);
  simulated_ = &vehicle;
  const sim::ReferenceProfile reference = sc.Reference();
  const sim::RoadProfile road(sc.road);
  WaitForDiscovery(static_cast<int>(neighbours_.size()));
  const Clock::time_point epoch = AgreeOnTickZero();
  const double wall_period_s = sc.period_s / config_.time_scale;
  spdlog::info("vehicle {} of platoon {} ({} vehicles): {} ticks of {} s at time-scale {}",
               config_.vehicle, config_.run.platoon, n_, ticks_, sc.period_s, config_.time_scale);
  const auto late = std::chrono::duration<double>(Clock::now() - epoch).count();
  const bool joined_late = late > wall_period_s;
  DrainAnnouncements();
  if (joined_late) ReplayThePast(static_cast<std::int64_t>(late / wall_period_s), wall_period_s);
  AwaitTickZero(epoch);
  bool behind = joined_late;
  std::int64_t unpublished = 0;
  for (std::int64_t k = 0; k < ticks_; ++k) {
    const Clock::time_point due = epoch + Seconds(static_cast<double>(k) * wall_period_s);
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
    const bool stale = now - due > Seconds(kStaleTickS);
    if (!SleepUntil(due)) break;
    const double t = static_cast<double>(k) * sc.period_s;
    const sim::VehicleTruth& truth = vehicle.truth();
    own_position_m_ = truth.position_m;
    FillTruthState(truth, &truth_msg_);
    if (stale) {
      ++unpublished;
      DrainTruth();  // the neighbours' live truth, into the ring
    } else {
      PublishTruth(k, t);
      WaitForNeighbours(k, due);
    }
    DrainAnnouncements();
    ApplyOwnPast(k);
    // A command that arrives while this agent catches up is applied once it is live, "now"
    // being the platoon's current tick.
    if (!stale) DrainFaultCommands(k, t);

    double front = sim::kNoReading, rear = sim::kNoReading;
    for (const Neighbour& nb : neighbours_) {
      const double p = NeighbourPosition(nb, k, t);
      if (nb.vehicle < config_.vehicle) {
        front = p - own_position_m_ - own_length_m_;  // d_{i-1} = P_{i-1} − P_i − L_i
      } else {
        rear = own_position_m_ - p - nb.length_m;  // d_i = P_i − P_{i+1} − L_{i+1}
      }
    }
    const double v_ref = reference.SpeedAt(t);
    sim::SensorSample s = vehicle.Sense(k, t, v_ref, front, rear);
    if (!stale) PublishSample(s);
    vehicle.Control(sc.platoon.DesiredGap(v_ref));
    vehicle.Advance(road);
  }
  simulated_ = nullptr;
  const bool interrupted = ShutdownRequested();
  // Let reliable readers receive the last samples before the entities go.
  sample_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(config_.linger_s));
  truth_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(config_.linger_s));
  spdlog::info("vehicle {} {} after {} samples", config_.vehicle,
               interrupted ? "stopped" : "finished", seq_);
  return kExitOk;
}

int VehicleAgentApp::RunReplay() {
  io::RunCsvReader reader(*config_.replay);
  pipeline::MonitorFrame frame;
  WaitForDiscovery(0);
  const Clock::time_point epoch = AgreeOnTickZero();
  const double wall_period_s = scenario_.sim.period_s / config_.time_scale;
  DrainAnnouncements();
  while (reader.Next(&frame)) {
    if (frame.tick >= ticks_) break;
    if (reader.vehicles() != n_) {
      throw InvalidArgument(*config_.replay + " has " + std::to_string(reader.vehicles()) +
                            " vehicles, the scenario " + std::to_string(n_));
    }
    if (!SleepUntil(epoch + Seconds(static_cast<double>(frame.tick) * wall_period_s))) break;
    DrainAnnouncements();
    ApplyOwnPast(frame.tick);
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
