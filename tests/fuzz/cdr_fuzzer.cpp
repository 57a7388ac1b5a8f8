// libFuzzer target: a sample of every wire type of idl/fdi.idl as it arrives from the network.
// The first byte picks the type (SensorSample, VehicleTruth, Alarm, FleetStatus, AlarmAck,
// FaultCommand, PlatoonStart, RoadsideScan); the rest is the serialized payload (encapsulation
// header, then CDR), decoded by the fastddsgen-generated PubSubType::deserialize as Fast DDS
// decodes a received sample (a payload it refuses is dropped: normal). Then what the services do
// with a decoded sample (services/common/src/conversions.cpp and the consumers):
//   SensorSample   the RSU monitor's checks (platoon_monitor.cpp OnSample: vehicle, tick and
//                  time), FromMessage, FrameAssembler::AddSample / PopReady / FillSamples;
//   VehicleTruth   the monitor's checks (PlatoonMonitor::OnTruth), FrameAssembler::AddTruth;
//   Alarm          the console: ToFdiEvent, the history's JSON line (ChangeJsonLine), the alarm
//                  board (AlarmBoard::Apply) and its web JSON (AlarmEntryJson), the names;
//   FleetStatus    the console's web hub (WebHub::UpdateStatus, StateJson), StatusPointJson;
//   AlarmAck       the console's board (AlarmBoard::Acknowledge), IsWellFormedAlarmId;
//   FaultCommand   the vehicle agent (vehicle_agent_app.cpp DrainFaultCommands): the component
//                  and kind parsed, the fault added to a simulated vehicle (or, replaying, to a
//                  SensorFaultInjector applied to a sample), sim::Describe;
//   PlatoonStart   the agent's tick-0 check (tick_zero.hpp CheckStart); its fault log read
//                  (fault_log.hpp FromMessage), merged (FaultLog::Add) and replayed on a
//                  platoon (NeighbourReplay);
//   RoadsideScan   the monitor's checks (PlatoonMonitor::OnScan: tick, size),
//                  FrameAssembler::AddScan / PopReady, FillSamples and GapBridge::Bridge of its
//                  spacings.
// The checks the apps make inline are repeated here (marked "as in ...").
//
// A documented refusal (fdi::InvalidArgument) is a normal outcome; anything else that escapes,
// a crash, a sanitizer report, a hang are findings.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "alarm_board.hpp"
#include "alarm_store.hpp"
#include "fault_log.hpp"
#include "fdi/common/error.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/services/alarm_id.hpp"
#include "fdi/services/checked_type.hpp"
#include "fdi/services/conversions.hpp"
#include "fdi/sim/fault.hpp"
#include "fdi/sim/sensor_fault_injector.hpp"
#include "fdi/sim/simulated_vehicle.hpp"
#include "fdiPubSubTypes.h"
#include "frame_assembler.hpp"
#include "gap_bridge.hpp"
#include "host_console_app.hpp"
#include "neighbour_replay.hpp"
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
  // As in PlatoonMonitor::OnTruth.
  const std::int64_t id = t.vehicle_id();
  if (id >= kVehicles || t.tick() < 0 || t.tick() >= kTicks + kTickSlack) return;
  if (!std::isfinite(t.position_m())) return;
  TheConsumers().assembler->AddTruth(static_cast<int>(id), t.tick(), t.position_m(), Clock::now());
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
  // As in VehicleAgentApp::DrainFaultCommands, for a simulated and a replaying vehicle 1.
  const sim::SimulationConfig& sc = TheConsumers().scenario.sim;
  std::optional<sim::Component> comp;
  if (!cmd.component_name().empty()) comp = sim::ParseComponent(cmd.component_name());
  sim::SimulatedVehicle simulated(sc, 1, sim::InitialStates(sc)[1]);
  sim::SensorFaultInjector replay(sc.seed, 1);
  if (cmd.clear()) {
    simulated.ClearFaults(comp);
    replay.Clear(comp);
    return;
  }
  const std::optional<sim::FaultKind> kind = sim::ParseFaultKind(cmd.kind());
  if (!comp || !kind) return;
  sim::FaultSpec f;
  f.vehicle = 1;
  f.component = *comp;
  f.kind = *kind;
  if (std::isfinite(cmd.value())) f.value = cmd.value();
  if ((f.kind != sim::FaultKind::kStuck && f.kind != sim::FaultKind::kDropout) && !f.value) return;
  f.start_s = std::isfinite(cmd.start_s()) ? cmd.start_s() : 0.0;
  f.end_s = std::isfinite(cmd.end_s()) ? cmd.end_s() : sim::kForever;
  (void)sim::Describe(f);
  try {
    simulated.AddFault(f);
  } catch (const InvalidArgument&) {
    // "fault command refused: ..."
  }
  if (*comp == sim::Component::kGps || *comp == sim::Component::kActuator) return;
  replay.Add(f);
  sim::SensorSample s;
  s.vehicle = 1;
  for (double t : {0.0, f.start_s, f.end_s}) {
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
  // As in VehicleAgentApp::MergeFaults and ReplayThePast (a short replay).
  const sim::SimulationConfig& sc = TheConsumers().scenario.sim;
  std::vector<std::string> problems;
  FaultLog log;
  for (const LoggedFault& e : FromMessage(m, sc.platoon.vehicles(), &problems)) {
    (void)log.Add(e);
    (void)Describe(e);
  }
  if (!log.entries().empty()) (void)NeighbourReplay(sc, {0, 1}, 50, log.entries());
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
