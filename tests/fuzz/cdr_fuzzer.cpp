// libFuzzer target: a sample of every wire type of idl/fdi.idl as it arrives from the network.
// The first byte's low 3 bits pick the type (SensorSample, VehicleTruth, Alarm, FleetStatus,
// AlarmAck, FaultCommand, PlatoonStart, RoadsideScan); the rest is the serialized payload
// (encapsulation header, then CDR), decoded by the fastddsgen-generated PubSubType::deserialize
// as Fast DDS decodes a received sample (a payload it refuses is dropped: normal). Then what the
// services do with a decoded sample (services/common/src/conversions.cpp and the consumers):
//   SensorSample   the RSU monitor's intake (PlatoonMonitor::OnSample: the roster, the
//                  PieceGate — partition, schedule, writer ownership —, the network figures, tick
//                  and time, the liveness, FromMessage, FrameAssembler::AddSample), then its Step
//                  (the frames released through FillSamples, RoadsideSource, GapBridge, the FDI
//                  pipeline and the AlarmPublisher) and its status (PublishStatus), in a monitor
//                  that emulates the roadside from truth and in one that takes roadside scans;
//   VehicleTruth   the monitor's intake (PlatoonMonitor::OnTruth: the gate, AddTruth) and Step;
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
//                  FaultLog::Add) and replayed on a platoon (NeighbourReplay); the monitors'
//                  PlatoonMonitor::OnStart (they follow a tick 0 already: another one, or one
//                  that cannot be followed, is ignored);
//   RoadsideScan   the monitor's intake (PlatoonMonitor::OnScan: the gate, the size,
//                  FrameAssembler::AddScan) and Step (GapBridge::Bridge of its spacings).
// The monitors are real PlatoonMonitors of platoon 0 of paper scenario C, run as RsuMonitorApp
// runs them but without DDS (as tests/rsu_monitor/platoon_monitor_test.cpp does): their
// participant discovered each vehicle's agent (a sample and a truth writer in the vehicle's
// partition), the roadside sensor (in the roadside's partition) and the other writers of
// StreamWriters; they follow the run's tick 0, and their clocks (wall and steady) run from it,
// one tick period every kPiecesPerTick pieces: at tick k, a piece of up to tick k + 100
// (kScheduleSkewS) is on the schedule, a later one disqualifies its writer. For a piece of the
// monitors the first byte says, beside the type:
//   bits 3-5  who wrote it: 0 the stream's owner (the agent of the vehicle the piece names, the
//             roadside sensor), 1-7 another writer (StreamWriters: refused, or taking over);
//   bit 6     clear: its tick (and time) counts from the monitors' current tick k, as in a
//             stream that follows the schedule; set: the tick as written (once the run is under
//             way, a seed's is late);
//   bit 7     the owner's participant lost its liveliness first (ReleaseLostWriter).
// The SampleInfo names the writer; its source timestamp is the piece's stamp (the writer's
// clock). Every piece goes to platoon 0's monitors, whatever platoon it names (RsuMonitorApp
// picks the monitor by it; a monitor does not read it). An exception out of a monitor is a
// finding (RsuMonitorApp does not catch one).
// Log lines are formatted and dropped (a null sink): a format error is a finding too.
//
// A documented refusal (fdi::InvalidArgument) is a normal outcome; anything else that escapes,
// a crash, a sanitizer report, a hang are findings.
#include <prometheus/registry.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "alarm_board.hpp"
#include "alarm_store.hpp"
#include "discovery_fakes.hpp"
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
#include "host_console_app.hpp"
#include "neighbour_replay.hpp"
#include "neighbour_truth.hpp"
#include "platoon_monitor.hpp"
#include "tick_zero.hpp"
#include "web_hub.hpp"
#include "web_json.hpp"

namespace {

using namespace fdi;
using namespace fdi::services;
using discovery_fakes::WriterGuid;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;
using Clock = PlatoonMonitor::Clock;

constexpr char kScenarioFile[] = FDI_SOURCE_DIR "/deploy/scenarios/paper_c.yaml";  // 3 vehicles
constexpr std::int64_t kTicks = 6000;  // the agent's run's length, and the monitors'
constexpr double kPeriodS = 0.01;
constexpr std::int64_t kPeriodMs = 10;
// The monitors' tick 0 (Unix ms).
constexpr std::int64_t kEpochUnixMs = 1'700'000'000'000;
// The monitors' clocks advance one tick period every kPiecesPerTick pieces (a tick's samples,
// truth and scan of a platoon arrive together, between pieces of other types); a status every
// kStatusEveryTicks, as RsuMonitorApp's status_period_s.
constexpr std::int64_t kPiecesPerTick = 4;
constexpr std::int64_t kStatusEveryTicks = 10;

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

// The writer of vehicle `v`'s truth as the agent's participant knows it (a made-up GUID: no
// participant).
GUID_t NeighbourWriter(int v) { return WriterGuid(static_cast<std::uint8_t>(v + 1), 0); }

// A stream of the monitors: vehicle v's samples or truth, or the roadside's scans.
enum class Stream { kSamples, kTruth, kScans };
constexpr int kOtherWriters = 7;

// The writers a piece of one stream may come from, all but one discovered by the monitors'
// participant (as Fast DDS announces them: discovery_fakes). A GUID prefix names the
// participant: vehicle v's agent is participant v + 1 (its sample writer entity 1, its truth
// writer entity 2), the roadside sensor participant 0x20 (its scan writer entity 3).
struct StreamWriters {
  GUID_t own;  // the stream's owner: the vehicle's agent, the roadside sensor
  // others[k − 1], picked by k = 1..7 (the first byte's bits 3-5):
  //   1 the owner of the next vehicle's stream (of vehicle 0's samples, for the scans): in
  //     another partition;
  //   2 the owner's other writer (its truth writer for samples and the reverse; the roadside
  //     sensor's second writer): in the partition, the owner's participant;
  //   3 a second source configured as the same vehicle (roadside sensor), in its partition;
  //   4 a writer in two partitions, the stream's and another vehicle's;
  //   5 a writer never announced;
  //   6 the same stream's writer of platoon 1 (its partition);
  //   7 a writer announced in the stream's partition, then removed.
  GUID_t others[kOtherWriters];

  // Stream `stream` of vehicle `v` of `n` (v unused for the scans), its writers announced to
  // `discovered` (the owners are announced by the streams that own them).
  StreamWriters(Stream stream, int v, int n, DiscoveredWriters* discovered) {
    const auto p = static_cast<std::uint8_t>(stream == Stream::kScans ? n : v);
    const std::uint8_t entity = stream == Stream::kSamples ? 1 : stream == Stream::kTruth ? 2 : 3;
    const std::string partition =
        stream == Stream::kScans ? RoadsidePartition(0) : VehiclePartition(0, v);
    const std::string foreign_partition =
        VehiclePartition(0, stream == Stream::kScans ? 0 : (v + 1) % n);
    const auto announce = [&](const GUID_t& g, const std::vector<std::string>& partitions) {
      discovery_fakes::Announce(discovered, g, partitions);
      return g;
    };
    own = stream == Stream::kScans ? WriterGuid(0x20, entity)
                                   : WriterGuid(static_cast<std::uint8_t>(v + 1), entity);
    announce(own, {partition});
    others[0] = stream == Stream::kScans
                    ? WriterGuid(1, 1)
                    : WriterGuid(static_cast<std::uint8_t>((v + 1) % n + 1), entity);
    others[1] = stream == Stream::kScans ? announce(WriterGuid(0x20, 4), {partition})
                                         : WriterGuid(static_cast<std::uint8_t>(v + 1),
                                                      stream == Stream::kSamples ? 2 : 1);
    others[2] = announce(WriterGuid(static_cast<std::uint8_t>(0x30 + p), entity), {partition});
    others[3] = announce(WriterGuid(static_cast<std::uint8_t>(0x40 + p), entity),
                         {partition, foreign_partition});
    others[4] = WriterGuid(static_cast<std::uint8_t>(0x50 + p), entity);
    others[5] =
        announce(WriterGuid(static_cast<std::uint8_t>(0x60 + p), entity),
                 {stream == Stream::kScans ? RoadsidePartition(1) : VehiclePartition(1, v)});
    others[6] = announce(WriterGuid(static_cast<std::uint8_t>(0x70 + p), entity), {partition});
    discovery_fakes::Announce(discovered, others[6], {partition},
                              WriterDiscoveryInfo::REMOVED_WRITER);
  }
};

// Platoon 0's monitors, as RsuMonitorApp runs one per platoon: `truth` emulates the roadside
// from the vehicles' truth, `scan` takes the roadside sensor's scans. Their clocks start at tick
// 0 (`start`) and advance with the pieces they were given (`pieces`).
struct Monitors {
  std::unique_ptr<prometheus::Registry> registry = std::make_unique<prometheus::Registry>();
  std::unique_ptr<PlatoonMonitor> truth, scan;
  Clock::time_point start = Clock::now();
  std::int64_t pieces = 0;

  explicit Monitors(const DiscoveredWriters& writers) {
    RunSelection run;
    run.scenario = kScenarioFile;
    run.duration_s = static_cast<double>(kTicks) * kPeriodS;
    PlatoonMonitorOptions options;
    const PlatoonMonitor::Sinks sinks{[](msg::Alarm&) {}, [](msg::FleetStatus&) {}};
    truth = std::make_unique<PlatoonMonitor>(options, run, "run1", writers, *registry, sinks);
    options.roadside_scan = true;
    scan = std::make_unique<PlatoonMonitor>(options, run, "run1", writers, *registry, sinks,
                                            "[scan] ");
    msg::PlatoonStart tick_zero;
    tick_zero.vehicle_id(0);
    tick_zero.epoch_unix_ms(kEpochUnixMs);
    tick_zero.time_scale(1.0);
    tick_zero.ticks(kTicks);
    for (PlatoonMonitor* m : All()) m->OnStart(tick_zero);
  }
  ~Monitors() {
    // What a monitor says at exit; the monitors go before their registry.
    for (PlatoonMonitor* m : All()) m->LogSummary(1.0, m->counters().samples);
    truth.reset();
    scan.reset();
  }
  std::vector<PlatoonMonitor*> All() const { return {truth.get(), scan.get()}; }
};

struct Consumers {
  scenario::Scenario scenario = scenario::LoadScenarioFile(kScenarioFile);
  // The state a run accumulates, made again every kInputsPerState inputs so that a long
  // campaign's memory stays bounded (an input still meets what the ones before it left).
  std::unique_ptr<AlarmBoard> board;
  std::unique_ptr<WebHub> hub;
  // Vehicle 1's agent of platoon 0: its neighbours' writers discovered in their partitions, on
  // a schedule whose tick 0 was 60 s ago at time-scale 1 (tick 6000 due).
  DiscoveredWriters writers;
  PlatoonSchedule schedule{kPeriodS};
  std::unique_ptr<NeighbourTruth> neighbours;
  // The monitors' participant's discovered writers: of each vehicle's samples and truth, of
  // the roadside's scans.
  DiscoveredWriters monitor_writers;
  std::vector<StreamWriters> sample_writers, truth_writers;
  std::unique_ptr<StreamWriters> scan_writers;
  std::unique_ptr<Monitors> monitors;
  int inputs = 0;
  static constexpr int kInputsPerState = 1000;

  Consumers() {
    const int n = scenario.sim.platoon.vehicles();
    for (int v = 0; v < n; ++v) {
      sample_writers.emplace_back(Stream::kSamples, v, n, &monitor_writers);
      truth_writers.emplace_back(Stream::kTruth, v, n, &monitor_writers);
    }
    scan_writers = std::make_unique<StreamWriters>(Stream::kScans, 0, n, &monitor_writers);
  }

  void Next() {
    if (inputs++ % kInputsPerState != 0) return;
    board = std::make_unique<AlarmBoard>();
    hub = std::make_unique<WebHub>(WebHubOptions{});
    if (!schedule.known()) {
      schedule.Follow(UnixMs() - 60'000, 1.0);
      for (int v : {0, 2}) {
        discovery_fakes::Announce(&writers, NeighbourWriter(v), {VehiclePartition(0, v)});
      }
    }
    neighbours = std::make_unique<NeighbourTruth>(scenario.sim, 0, 1, kTicks, writers, schedule);
    monitors.reset();
    monitors = std::make_unique<Monitors>(monitor_writers);
  }
};

Consumers& TheConsumers() {
  static Consumers* c = new Consumers();  // never destroyed: the fuzzer exits without it
  return *c;
}

// The first byte of the input: the type, and for the monitors' pieces who wrote it and when
// (see the top).
std::uint8_t g_first_byte = 0;

// `tick` + `shift` without overflow (wrapping, as any fuzzed tick may be near the int64 ends).
std::int64_t Shifted(std::int64_t tick, std::int64_t shift) {
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(tick) +
                                   static_cast<std::uint64_t>(shift));
}

// Piece `piece` of `writers`' stream handed to both monitors (`on`: OnSample, OnTruth, OnScan)
// from the writer the first byte picks, its source timestamp `stamp_ns`, at the monitors' next
// time; then each monitor's Step and, every kStatusEveryTicks, its status.
template <class Message>
void ToMonitors(const StreamWriters& writers, Message piece, std::int64_t stamp_ns,
                void (PlatoonMonitor::*on)(const Message&, const PlatoonMonitor::SampleInfo&,
                                           Clock::time_point)) {
  Monitors& monitors = *TheConsumers().monitors;
  const unsigned pick = (g_first_byte >> 3) & 7u;
  const bool on_the_clock = (g_first_byte & 0x40u) == 0;
  const bool owner_lost = (g_first_byte & 0x80u) != 0;
  const GUID_t& writer = pick == 0 ? writers.own : writers.others[pick - 1];
  PlatoonMonitor::SampleInfo info;
  info.valid_data = true;
  info.publication_handle = eprosima::fastrtps::rtps::InstanceHandle_t(writer);
  info.source_timestamp.from_ns(stamp_ns);  // the writer's clock: whatever a remote one sets
  const std::int64_t n = monitors.pieces++;
  const std::int64_t k = n / kPiecesPerTick;  // the tick due
  const std::int64_t since_us = 1000 * kPeriodMs * n / kPiecesPerTick;
  const Clock::time_point now = monitors.start + std::chrono::microseconds(since_us);
  if (on_the_clock) {
    piece.tick(Shifted(piece.tick(), k));
    piece.t_s(piece.t_s() + static_cast<double>(k) * kPeriodS);
  }
  try {
    for (PlatoonMonitor* m : monitors.All()) {
      m->SetWallClock(kEpochUnixMs + since_us / 1000);
      if (owner_lost) m->ReleaseLostWriter(eprosima::fastrtps::rtps::InstanceHandle_t(writers.own));
      (m->*on)(piece, info, now);
      m->Step(now);
      (void)m->NextDeadline(now);
      if (n % (kStatusEveryTicks * kPiecesPerTick) == 0) m->PublishStatus(now, MonitorMatches());
    }
  } catch (const InvalidArgument& e) {
    // Not a refusal: RsuMonitorApp catches nothing of its monitors, the monitor would exit.
    std::fprintf(stderr, "PlatoonMonitor threw on a piece: %s\n", e.what());
    std::abort();
  }
}

// The stream of vehicle `id`'s pieces in `streams` (an id outside the roster: a vehicle's
// stream all the same, for its writers; the monitor refuses the id).
const StreamWriters& StreamOf(const std::vector<StreamWriters>& streams, std::uint32_t id) {
  return streams[id % streams.size()];
}

void OnSample(const msg::SensorSample& m) {
  ToMonitors(StreamOf(TheConsumers().sample_writers, m.vehicle_id()), m, m.stamp_ns(),
             &PlatoonMonitor::OnSample);
}

void OnTruth(const msg::VehicleTruth& t) {
  Consumers& c = TheConsumers();
  // A vehicle agent's intake, from the writer of the vehicle the truth names (its neighbours'
  // are discovered; another one is refused by the gate).
  c.neighbours->Take(t, NeighbourWriter(static_cast<int>(t.vehicle_id() % 4)), UnixMs(),
                     Clock::now());
  // The gaps of a tick of the run (the agent asks for its own ticks only: 0 ≤ k < ticks).
  const std::int64_t k = t.tick() >= 0 && t.tick() < kTicks ? t.tick() : 0;
  (void)c.neighbours->GapsAt(k, t.t_s(), 0.0, 0.25);
  // The monitors (a truth has no stamp: no source timestamp, which they do not use for truth).
  ToMonitors(StreamOf(c.truth_writers, t.vehicle_id()), t, 0, &PlatoonMonitor::OnTruth);
}

void OnScan(const msg::RoadsideScan& m) {
  ToMonitors(*TheConsumers().scan_writers, m, m.stamp_ns(), &PlatoonMonitor::OnScan);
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
  // The monitors (RsuMonitorApp hands an announcement to the monitor of its platoon).
  for (PlatoonMonitor* monitor : TheConsumers().monitors->All()) monitor->OnStart(m);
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
  g_first_byte = data[0];
  const std::uint8_t* payload = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] & 7u) {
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
