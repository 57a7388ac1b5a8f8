// Writes the seed corpus of cdr_fuzzer (tests/fuzz/corpus/cdr_fuzzer/): samples of every wire
// type of idl/fdi.idl serialized by the fastddsgen-generated PubSubType::serialize as a writer
// does, each prefixed with the byte that selects its type in cdr_fuzzer.cpp (for the monitors'
// pieces, its other bits 0: from the stream's owner, on the monitors' clock). The sensor
// samples, truths and roadside scans come from a simulated paper scenario C (a scan of its n − 1
// spacings), an alarm from a libfdi event (FillAlarm), the rest are filled as the services fill
// them. A few pieces again with other writers (cdr_fuzzer.cpp's first byte, bits 3-7): vehicle
// 1's sample from a second source, then from it with the owner lost (a takeover), and vehicle
// 2's from vehicle 0's agent (another partition).
//
//   make_cdr_seeds OUT_DIR
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "fdi/decision/fdi_event.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/services/conversions.hpp"
#include "fdi/sim/platoon_simulator.hpp"
#include "fdiPubSubTypes.h"

namespace {

using namespace fdi;
using namespace fdi::services;

std::string g_dir;
int g_count = 0;

// The first byte's bits of cdr_fuzzer.cpp beside the type: the writer (bits 3-5: 1 the owner of
// the next vehicle's stream, 3 a second source of the same vehicle), the owner lost (bit 7).
constexpr std::uint8_t kFromNextVehiclesOwner = 1 << 3;
constexpr std::uint8_t kFromSecondSource = 3 << 3;
constexpr std::uint8_t kOwnerLost = 0x80;

template <class PubSubType, class Message>
void Write(std::uint8_t selector, const char* name, Message& m) {
  PubSubType type;
  const std::uint32_t size = type.getSerializedSizeProvider(&m)();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size);
  if (!type.serialize(&m, &payload)) {
    std::fprintf(stderr, "make_cdr_seeds: cannot serialize %s\n", name);
    return;
  }
  const std::string path = g_dir + "/" + name + "_" + std::to_string(g_count++) + ".bin";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return;
  std::fputc(selector, f);
  std::fwrite(payload.data, 1, payload.length, f);
  std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_cdr_seeds OUT_DIR\n");
    return 2;
  }
  g_dir = argv[1];
  const scenario::Scenario sc =
      scenario::LoadScenarioFile(FDI_SOURCE_DIR "/deploy/scenarios/paper_c.yaml");
  sim::PlatoonSimulator simulator(sc.sim);
  for (int k = 0; k < 2; ++k) {
    const sim::Frame& frame = simulator.Step();
    for (std::size_t v = 0; v < frame.samples.size(); ++v) {
      msg::SensorSample s;
      ToMessage(frame.samples[v], 0, static_cast<std::uint64_t>(k), 1000000 + k, &s);
      Write<msg::SensorSamplePubSubType>(0, "sensor_sample", s);
      if (k == 1 && v == 1) {
        Write<msg::SensorSamplePubSubType>(kFromSecondSource, "sensor_sample", s);
        Write<msg::SensorSamplePubSubType>(kFromSecondSource | kOwnerLost, "sensor_sample", s);
      }
      if (k == 1 && v == 2) {
        Write<msg::SensorSamplePubSubType>(kFromNextVehiclesOwner, "sensor_sample", s);
      }
      msg::VehicleTruth t;
      t.platoon_id(0);
      t.vehicle_id(static_cast<std::uint32_t>(v));
      t.tick(frame.tick);
      t.t_s(frame.t_s);
      t.length_m(0.3);
      FillTruthState(frame.truth[v], &t);
      if (k == 1 && v == 1) t.active_faults({"ir_front bias -0.08 from 30 s"});
      Write<msg::VehicleTruthPubSubType>(1, "vehicle_truth", t);
    }
    // The roadside sensor's scan of the tick: the true spacings (as RoadsideSource::Measure
    // computes them), one it did not measure (NaN).
    msg::RoadsideScan z;
    z.platoon_id(0);
    z.tick(frame.tick);
    z.t_s(frame.t_s);
    z.stamp_ns(1000000 + k);
    for (std::size_t j = 0; j + 1 < frame.truth.size(); ++j) {
      z.gap_m().push_back(frame.truth[j].position_m - frame.truth[j + 1].position_m -
                          sc.sim.platoon.length_m[j + 1]);
    }
    if (k == 1) z.gap_m().back() = std::nan("");
    Write<msg::RoadsideScanPubSubType>(7, "roadside_scan", z);
  }
  decision::FdiEvent e;
  e.t_s = 28.71;
  e.type = decision::EventType::kDiagnosis;
  e.level = decision::EventLevel::kSystem;
  e.residual = "r1";
  e.spacing = 0;
  e.vehicle = 1;
  e.component = "ir_front";
  e.value = 0.02;
  e.threshold = 0.012;
  e.onset_s = 28.2;
  e.message = "vehicle 1 ir_front faulty";
  msg::Alarm a;
  FillAlarm(e, 0, &a);
  a.alarm_id("p0/diagnosis/v1/ir_front");
  a.monitor_run("run1");
  a.seq(1);
  a.source_stamp_ns(123456789);
  Write<msg::AlarmPubSubType>(2, "alarm", a);
  e.type = decision::EventType::kAlarmRaised;
  e.level = decision::EventLevel::kComponent;
  e.residual = "R1";
  FillAlarm(e, 0, &a);
  a.alarm_id("p0/component/v1/R1");
  Write<msg::AlarmPubSubType>(2, "alarm", a);

  msg::FleetStatus s;
  s.platoon_id(0);
  s.tick(2871);
  s.t_s(28.71);
  s.desired_spacing_m(0.5);
  s.spacing_band_m(0.05);
  for (int j = 0; j < 2; ++j) {
    s.spacing_m().push_back(0.5);
    s.residual_name().push_back("r" + std::to_string(j + 1));
    s.residual().push_back(j == 0 ? 0.001 : std::nan(""));
    s.threshold().push_back(0.012);
  }
  s.component_residual_name({"R1", "R2", "R3", "R4", "R5", "R6"});
  s.component_residual_label(
      {"front IR", "wheel/gyro", "right incr.", "left incr.", "GPS", "rear IR"});
  for (std::uint32_t v = 0; v < 3; ++v) {
    msg::VehicleStatus x;
    x.vehicle_id(v);
    x.state(v == 1 ? msg::VEHICLE_ERROR : msg::VEHICLE_OK);
    x.component_ratio({0.1, 0.2, 0.3, 0.4, 0.5, std::nan("")});
    x.loss_pct(0.5);
    x.latency_p50_ms(0.3);
    x.latency_p99_ms(1.2);
    x.samples_received(2871);
    s.vehicles().push_back(x);
  }
  s.frames(2871);
  s.network_window_s(10.0);
  s.latency_method("source timestamp to reception, one host's clock");
  s.window_frames(1000);
  Write<msg::FleetStatusPubSubType>(3, "fleet_status", s);

  msg::AlarmAck k;
  k.alarm_id("p0/component/v1/R1");
  k.operator_name("web");
  k.unix_ms(1700000000000);
  Write<msg::AlarmAckPubSubType>(4, "alarm_ack", k);

  msg::FaultCommand c;
  c.platoon_id(0);
  c.vehicle_id(1);
  c.clear(false);
  c.component_name("ir_front");
  c.kind("bias");
  c.value(-0.08);
  c.start_s(std::nan(""));
  c.end_s(std::nan(""));
  Write<msg::FaultCommandPubSubType>(5, "fault_command", c);
  c.component_name("gps");
  c.kind("stuck");
  c.start_s(10.0);
  c.end_s(20.0);
  Write<msg::FaultCommandPubSubType>(5, "fault_command", c);
  c.clear(true);
  c.component_name("");
  Write<msg::FaultCommandPubSubType>(5, "fault_command", c);

  msg::PlatoonStart p;
  p.platoon_id(0);
  p.vehicle_id(0);
  p.epoch_unix_ms(1700000002000);
  p.time_scale(1.0);
  p.ticks(6000);
  Write<msg::PlatoonStartPubSubType>(6, "platoon_start", p);
  // With a fault log: a fault applied at tick 2800, a clear of every component at 4000.
  msg::LoggedFault applied;
  applied.vehicle_id(1);
  applied.tick(2800);
  applied.component_name("ir_front");
  applied.kind("bias");
  applied.value(-0.08);
  applied.start_s(28.0);
  applied.end_s(std::nan(""));
  p.faults().push_back(applied);
  msg::LoggedFault cleared;
  cleared.vehicle_id(1);
  cleared.index(1);
  cleared.tick(4000);
  cleared.clear(true);
  cleared.value(std::nan(""));
  cleared.start_s(std::nan(""));
  cleared.end_s(std::nan(""));
  p.faults().push_back(cleared);
  Write<msg::PlatoonStartPubSubType>(6, "platoon_start", p);
  std::printf("make_cdr_seeds: %d samples in %s\n", g_count, g_dir.c_str());
  return 0;
}
