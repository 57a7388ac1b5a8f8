// libFuzzer target: a sample of every wire type of idl/fdi.idl as it arrives from the network.
// The first byte picks the type (SensorSample, VehicleTruth, Alarm, FleetStatus, AlarmAck,
// FaultCommand, PlatoonStart, RoadsideScan); the rest is the serialized payload (encapsulation
// header, then CDR), decoded by the fastddsgen-generated PubSubType::deserialize as Fast DDS
// decodes a received sample (a payload it refuses is dropped: normal). Then what the services do
// with a decoded sample (services/common/src/conversions.cpp and the consumers):
//   SensorSample   the RSU monitor's checks (platoon_monitor.cpp OnSample: vehicle, tick and
//                  time), FromMessage, FrameAssembler::AddSample / PopReady / FillSamples;
//   VehicleTruth   the monitor's checks (PlatoonMonitor::OnTruth), FrameAssembler::AddTruth;
//                  a vehicle agent's intake of its neighbours' truth (NeighbourTruth::Take:
//                  the PieceGate, the ring) and the true gaps from it (GapsAt);
//   Alarm          the console: ToFdiEvent, the history's JSON line (ChangeJsonLine), the alarm
//                  board (AlarmBoard::Apply) and its web JSON (AlarmEntryJson), the names;
//   FleetStatus    the console's web hub (WebHub::UpdateStatus, StateJson), StatusPointJson;
//   AlarmAck       the console's board (AlarmBoard::Acknowledge), IsWellFormedAlarmId;
//   FaultCommand   the vehicle agent's intake (FaultCommands::Take, as the agent calls it):
//                  DecodeFault, the fault added to a simulated vehicle (or, replaying, to a
//                  SensorFaultInjector applied to a sample), its log line and log entry;
//   PlatoonStart   the agent's tick-0 check (tick_zero.hpp CheckStart); its fault log merged
//                  as the agent merges it (FaultCommands::Merge: fault_log.hpp FromMessage,
//                  FaultLog::Add) and replayed on a platoon (NeighbourReplay);
//   RoadsideScan   the monitor's checks (PlatoonMonitor::OnScan: tick, size),
//                  FrameAssembler::AddScan / PopReady, FillSamples and GapBridge::Bridge of its
//                  spacings.
// The vehicle agent's intake is its own code; the monitor's checks of a piece before the
// assembler are repeated here (marked "as in ..."): its gate needs a discovered writer per
// vehicle and a schedule that a fuzzed tick would disqualify at once.
// Log lines are formatted and dropped (a null sink): a format error is a finding too.
//
// A documented refusal (fdi::InvalidArgument) is a normal outcome; anything else that escapes,
// a crash, a sanitizer report, a hang are findings.
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "alarm_board.hpp"
#include "alarm_store.hpp"
#include "fault_commands.hpp"
#include "fault_log.hpp"
#include "fdi/common/error.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/services/alarm_id.hpp"
#include "fdi/services/checked_type.hpp"
#include "fdi/services/conversions.hpp"
#include "fdi/services/discovered_writers.hpp"
#include "fdi/services/platoon_schedule.hpp"
#include "fdi/services/runtime.hpp"
#include "fdi/services/topics.hpp"
#include "fdi/sim/fault.hpp"
#include "fdi/sim/sensor_fault_injector.hpp"
#include "fdi/sim/simulated_vehicle.hpp"
#include "fdiPubSubTypes.h"
#include "frame_assembler.hpp"
#include "gap_bridge.hpp"
#include "host_console_app.hpp"
#include "neighbour_replay.hpp"
#include "neighbour_truth.hpp"
#include "tick_zero.hpp"
#include "web_hub.hpp"
#include "web_json.hpp"

namespace {

using namespace fdi;
using namespace fdi::services;
using Clock = FrameAssembler::Clock;

constexpr int kVehicles = 4;           // the monitor's roster
constexpr std::int64_t kTicks = 6000;  // its run's length
constexpr double kPeriodS = 0.01;
constexpr std::int64_t kTickSlack = 1000000;  // as in rsu_monitor_app.cpp

// Decodes `payload` as Fast DDS does on reception with the services' type support (DdsNode
// registers CheckedPubSubType); false: dropped.
template <class PubSubType, class Message>
bool Decode(const std::uint8_t* data, std::size_t size, Message* out) {
  CheckedPubSubType<PubSubType> type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  return type.deserialize(&payload, out);
}

// The writer of vehicle `v`'s truth (a made-up GUID: no participant).
eprosima::fastrtps::rtps::GUID_t NeighbourWriter(int v) {
  eprosima::fastrtps::rtps::GUID_t g;
  g.guidPrefix.value[0] = static_cast<std::uint8_t>(v + 1);
  g.entityId.value[3] = 0x02;
  return g;
}

// What Fast DDS tells the participant listener of a writer announced in `partition`.
void Discover(DiscoveredWriters* writers, const eprosima::fastrtps::rtps::GUID_t& guid,
              const std::string& partition) {
  eprosima::fastrtps::rtps::WriterProxyData data(4, 4);
  data.guid(guid);
  data.m_qos.m_partition.push_back(partition.c_str());
  eprosima::fastrtps::rtps::WriterDiscoveryInfo info(data);
  info.status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER;
  writers->on_publisher_discovery(nullptr, std::move(info));
}

struct Consumers {
  scenario::Scenario scenario =
      scenario::LoadScenarioFile(FDI_SOURCE_DIR "/deploy/scenarios/paper_c.yaml");
  // The state a run accumulates, made again every kInputsPerState inputs so that a long
  // campaign's memory stays bounded (an input still meets what the ones before it left).
  std::unique_ptr<FrameAssembler> assembler;
  std::unique_ptr<FrameAssembler> scan_assembler;  // a monitor run with --roadside scan
  std::unique_ptr<GapBridge> bridge;
  std::unique_ptr<AlarmBoard> board;
  std::unique_ptr<WebHub> hub;
  // Vehicle 1's agent of platoon 0: its neighbours' writers discovered in their partitions, on
  // a schedule whose tick 0 was 60 s ago at time-scale 1 (tick 6000 due).
  DiscoveredWriters writers;
  PlatoonSchedule schedule{kPeriodS};
  std::unique_ptr<NeighbourTruth> neighbours;
  int inputs = 0;
  static constexpr int kInputsPerState = 1000;

  void Next() {
    if (inputs++ % kInputsPerState != 0) return;
    assembler = std::make_unique<FrameAssembler>(kVehicles, RoadsidePiece::kVehicleTruth,
                                                 std::chrono::milliseconds(50));
    scan_assembler = std::make_unique<FrameAssembler>(kVehicles, RoadsidePiece::kScan,
                                                      std::chrono::milliseconds(50));
    bridge = std::make_unique<GapBridge>(kVehicles, 20);
    board = std::make_unique<AlarmBoard>();
    hub = std::make_unique<WebHub>(WebHubOptions{});
    if (!schedule.known()) {
      schedule.Follow(UnixMs() - 60'000, 1.0);
      for (int v : {0, 2}) Discover(&writers, NeighbourWriter(v), VehiclePartition(0, v));
    }
    neighbours = std::make_unique<NeighbourTruth>(scenario.sim, 0, 1, kTicks, writers, schedule);
  }
};

Consumers& TheConsumers() {
  static Consumers* c = new Consumers();  // never destroyed: the fuzzer exits without it
  return *c;
}

void OnSample(const msg::SensorSample& m) {
  Consumers& c = TheConsumers();
  // As in PlatoonMonitor::OnSample: the vehicle in the roster, a plausible tick and time.
  const std::int64_t id = m.vehicle_id();
  if (id >= kVehicles) return;
  const std::int64_t tick = m.tick();
  if (tick < 0 || tick >= kTicks + kTickSlack || !std::isfinite(m.t_s()) ||
      std::abs(m.t_s() - static_cast<double>(tick) * kPeriodS) > 0.5 * kPeriodS) {
    return;
  }
  const Clock::time_point now = Clock::now();
  c.assembler->AddSample(FromMessage(m), m.stamp_ns(), now);
  PendingFrame p;
  pipeline::MonitorFrame frame;
  while (c.assembler->PopReady(
      now + std::chrono::seconds(1), [](int) { return false; }, &p)) {
    FillSamples(p, kPeriodS, &frame);
  }
}

void OnTruth(const msg::VehicleTruth& t) {
  Consumers& c = TheConsumers();
  // A vehicle agent's intake, from the writer of the vehicle the truth names (its neighbours'
  // are discovered; another one is refused by the gate).
  const Clock::time_point now = Clock::now();
  c.neighbours->Take(t, NeighbourWriter(static_cast<int>(t.vehicle_id() % 4)), UnixMs(), now);
  // The gaps of a tick of the run (the agent asks for its own ticks only: 0 ≤ k < ticks).
  const std::int64_t k = t.tick() >= 0 && t.tick() < kTicks ? t.tick() : 0;
  (void)c.neighbours->GapsAt(k, t.t_s(), 0.0, 0.25);
  // As in PlatoonMonitor::OnTruth.
  const std::int64_t id = t.vehicle_id();
  if (id >= kVehicles || t.tick() < 0 || t.tick() >= kTicks + kTickSlack) return;
  if (!std::isfinite(t.position_m())) return;
  c.assembler->AddTruth(static_cast<int>(id), t.tick(), t.position_m(), now);
}

void OnScan(const msg::RoadsideScan& m) {
  Consumers& c = TheConsumers();
  // As in PlatoonMonitor::OnScan.
  if (m.tick() < 0 || m.tick() >= kTicks + kTickSlack) return;
  if (m.gap_m().size() != static_cast<std::size_t>(kVehicles - 1)) return;
  const Clock::time_point now = Clock::now();
  c.scan_assembler->AddScan(m.tick(), m.gap_m(), now);
  PendingFrame p;
  pipeline::MonitorFrame frame;
  while (c.scan_assembler->PopReady(
      now + std::chrono::seconds(1), [](int) { return false; }, &p)) {
    FillSamples(p, kPeriodS, &frame);
    frame.roadside_gap_m = p.scan_gap_m;  // as RoadsideSource::Measure with a scan
    c.bridge->Bridge(p, RoadsidePiece::kScan, &frame);
  }
}

void OnAlarm(const msg::Alarm& a) {
  Consumers& c = TheConsumers();
  StoredChange change;
  change.row = 1;
  change.alarm = a;
  change.received_unix_ms = 1700000000000;
  (void)ToFdiEvent(a);
  (void)ChangeJsonLine(change);
  (void)LevelName(a.level());
  (void)EventName(a.event());
  (void)StateName(a.state());
  const BoardEntry* entry = c.board->Apply(change);  // nullptr: a change of an ended run
  if (entry == nullptr) return;
  (void)AlarmEntryJson(*entry);
  c.hub->UpdateAlarm(*entry);
}

void OnStatus(const msg::FleetStatus& s) {
  Consumers& c = TheConsumers();
  (void)StatusPointJson(s, 1700000000000, StatusDetail::kFull);
  (void)StatusPointJson(s, 1700000000000, StatusDetail::kPlotted);
  c.hub->UpdateStatus(s, 1700000000000, std::chrono::steady_clock::now());
  (void)c.hub->StateJson();
}

void OnAck(const msg::AlarmAck& k) {
  (void)IsWellFormedAlarmId(k.alarm_id());
  if (const BoardEntry* e =
          TheConsumers().board->Acknowledge({k.alarm_id(), k.operator_name(), k.unix_ms()})) {
    (void)AlarmEntryJson(*e);
  }
}

void OnFaultCommand(const msg::FaultCommand& cmd) {
  // The vehicle agent's intake (FaultCommands::Take) for a simulated and a replaying vehicle 1,
  // the command addressed to it (its platoon and vehicle: the rest is what is fuzzed).
  const sim::SimulationConfig& sc = TheConsumers().scenario.sim;
  msg::FaultCommand c = cmd;
  c.platoon_id(0);
  c.vehicle_id(1);
  sim::SimulatedVehicle simulated(sc, 1, sim::InitialStates(sc)[1]);
  FaultCommands simulated_agent(0, 1, sc.platoon.vehicles());
  if (simulated_agent.Take(c, 0, 0.0, FaultTarget{&simulated, nullptr})) {
    (void)Describe(simulated_agent.log().entries().back());
  }
  sim::SensorFaultInjector replay(sc.seed, 1);
  FaultCommands replaying_agent(0, 1, sc.platoon.vehicles());
  if (!replaying_agent.Take(c, 0, 0.0, FaultTarget{nullptr, &replay})) return;
  const FaultAction& a = replaying_agent.log().entries().back().action;
  sim::SensorSample s;
  s.vehicle = 1;
  for (double t : {0.0, a.fault.start_s, a.fault.end_s}) {
    if (std::isfinite(t)) replay.ApplyTo(&s, t);
  }
}

void OnStart(const msg::PlatoonStart& m) {
  StartAnnouncement a;
  a.vehicle = static_cast<int>(m.vehicle_id());
  a.epoch_unix_ms = m.epoch_unix_ms();
  a.time_scale = m.time_scale();
  a.ticks = m.ticks();
  a.source_unix_ms = 1700000000000;
  a.received_unix_ms = 1700000000010;
  LocalRun run;
  run.ticks = kTicks;
  run.period_s = kPeriodS;
  (void)CheckStart(a, run, 1700000000000);
  (void)RunWallMs(run);
  // The agent's merge (FaultCommands::Merge) and its own past applied; a short replay of the
  // platoon with the merged log (as ReplayThePast).
  const sim::SimulationConfig& sc = TheConsumers().scenario.sim;
  FaultCommands agent(0, 1, sc.platoon.vehicles());
  if (!agent.Merge(m)) return;
  for (const LoggedFault& e : agent.log().entries()) (void)Describe(e);
  sim::SimulatedVehicle simulated(sc, 1, sim::InitialStates(sc)[1]);
  agent.ApplyOwnPast(std::numeric_limits<std::int64_t>::max(), FaultTarget{&simulated, nullptr});
  (void)NeighbourReplay(sc, {0, 1}, 50, agent.log().entries());
}

template <class PubSubType, class Message, class Consume>
void Run(const std::uint8_t* data, std::size_t size, Consume consume) {
  Message m;
  if (!Decode<PubSubType>(data, size, &m)) return;
  try {
    consume(m);
  } catch (const InvalidArgument&) {
    // a documented refusal
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_default_logger(
      std::make_shared<spdlog::logger>("fuzz", std::make_shared<spdlog::sinks::null_sink_mt>()));
  spdlog::set_level(spdlog::level::trace);
  TheConsumers();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  TheConsumers().Next();
  const std::uint8_t* payload = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 8) {
    case 0:
      Run<msg::SensorSamplePubSubType, msg::SensorSample>(payload, n, OnSample);
      break;
    case 1:
      Run<msg::VehicleTruthPubSubType, msg::VehicleTruth>(payload, n, OnTruth);
      break;
    case 2:
      Run<msg::AlarmPubSubType, msg::Alarm>(payload, n, OnAlarm);
      break;
    case 3:
      Run<msg::FleetStatusPubSubType, msg::FleetStatus>(payload, n, OnStatus);
      break;
    case 4:
      Run<msg::AlarmAckPubSubType, msg::AlarmAck>(payload, n, OnAck);
      break;
    case 5:
      Run<msg::FaultCommandPubSubType, msg::FaultCommand>(payload, n, OnFaultCommand);
      break;
    case 6:
      Run<msg::PlatoonStartPubSubType, msg::PlatoonStart>(payload, n, OnStart);
      break;
    case 7:
      Run<msg::RoadsideScanPubSubType, msg::RoadsideScan>(payload, n, OnScan);
      break;
  }
  return 0;
}
