// rogue_publisher: a misbehaving participant for the integration tests. It publishes, with the
// services' own QoS, SensorSamples that claim a real vehicle id, samples of a vehicle outside
// the roster, samples full of NaN and absurd values, impossible ticks, and VehicleTruth
// garbage — as fast as it can for --duration seconds, from the partition of the vehicle it
// claims (or --partition). With --forge it writes forged alarms or fault commands instead. Run
// with --secure and another service's --identity it shows what DDS Security lets through.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <string>

#include "fdi/cli/option_checks.hpp"
#include "fdi/services/conversions.hpp"
#include "fdi/services/runtime.hpp"
#include "vehicle_stream_writers.hpp"

namespace {

using namespace fdi::services;

// Forged alarms (a false diagnosis of vehicle `claim`) or fault commands (a bias on its front IR)
// for `duration_s`: under DDS Security only the monitor may write the first, only a console the
// second.
int Forge(DdsNode& node, const std::string& kind, int platoon, int claim, double duration_s) {
  eprosima::fastdds::dds::DataWriter* w =
      kind == "alarm"
          ? node.CreateWriter(node.topic<fdi::msg::AlarmPubSubType>(kAlarmTopic), AlarmWriterQos())
          : node.CreateWriter(node.topic<fdi::msg::FaultCommandPubSubType>(kFaultCommandTopic),
                              FaultCommandWriterQos());
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration_s);
  std::uint64_t sent = 0;
  while (std::chrono::steady_clock::now() < end && !ShutdownRequested()) {
    if (kind == "alarm") {
      fdi::msg::Alarm a;
      a.alarm_id("p" + std::to_string(platoon) + "/diagnosis/v" + std::to_string(claim) +
                 "/forged");
      a.monitor_run("forged");
      a.seq(++sent);
      a.event(fdi::msg::EVENT_DIAGNOSIS);
      a.level(fdi::msg::LEVEL_COMPONENT);
      a.state(fdi::msg::STATE_RAISED);
      a.platoon_id(static_cast<std::uint32_t>(platoon));
      a.vehicle(claim);
      a.spacing(-1);
      a.component_name("forged");
      a.message("forged by rogue_publisher");
      w->write(&a);
    } else {
      fdi::msg::FaultCommand c;
      c.platoon_id(static_cast<std::uint32_t>(platoon));
      c.vehicle_id(static_cast<std::uint32_t>(claim));
      c.component_name("ir_front");
      c.kind("bias");
      c.value(-5.0);
      c.start_s(std::nan(""));
      c.end_s(std::nan(""));
      w->write(&c);
      ++sent;
    }
    SleepUntil(std::chrono::steady_clock::now() + std::chrono::milliseconds(20));
  }
  eprosima::fastdds::dds::PublicationMatchedStatus matched;
  w->get_publication_matched_status(matched);
  spdlog::info("rogue: {} forged {} messages sent, matched readers {}", sent, kind,
               matched.total_count);
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace fdi::services;
  NodeConfig node_config;
  std::string log_level = "info";
  double duration_s = 3.0;
  int claim = 1;
  int platoon = 0;
  CLI::App app{"rogue_publisher: garbage on fdi/sensor_sample and fdi/vehicle_truth (tests)"};
  app.add_option("--duration", duration_s, "seconds of garbage (default 3)")
      ->check(fdi::cli::PositiveSeconds());
  app.add_option("--claim", claim, "real vehicle id to impersonate (default 1)");
  app.add_option("--platoon", platoon, "platoon id (default 0)");
  std::optional<std::string> partition;
  app.add_option("--partition", partition,
                 "partition of its sample and truth writers (default: the claimed vehicle's, "
                 "p<P>_veh_<claim>)");
  std::string forge;
  app.add_option("--forge", forge,
                 "write forged messages of this kind instead of samples: alarm, fault_command")
      ->check(CLI::IsMember({"alarm", "fault_command"}));
  AddCommonOptions(app, &node_config, &log_level);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  SetupLogging("rogue_publisher", log_level);
  InstallShutdownHandlers();
  return RunLogged([&] {
    node_config.name = "rogue_publisher";
    if (node_config.identity.empty()) node_config.identity = "rogue";
    DdsNode node(node_config);
    if (!forge.empty()) return Forge(node, forge, platoon, claim, duration_s);
    const VehicleStreamWriters writers(
        node, partition ? *partition : VehiclePartition(platoon, claim), std::chrono::seconds(10));
    auto* samples = writers.samples;
    auto* truth = writers.truth;
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> wild(-1e9, 1e9);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration_s);
    std::uint64_t sent = 0;
    fdi::msg::SensorSample m;
    fdi::msg::VehicleTruth t;
    for (std::int64_t k = 0; std::chrono::steady_clock::now() < end && !ShutdownRequested(); ++k) {
      fdi::sim::SensorSample s;
      const int kind = static_cast<int>(k % 5);
      s.vehicle = kind == 1 ? 99 : kind == 2 ? 1000000 : claim;
      s.tick = kind == 3 ? -5 : kind == 4 ? (std::int64_t{1} << 60) : k % 10000;
      s.t_s = kind == 3 ? nan : static_cast<double>(s.tick) * 0.01;
      s.ir_front_m = kind == 0 ? nan : wild(rng);
      s.ir_rear_m = inf;
      s.wheel_left_rad_s = wild(rng);
      s.wheel_right_rad_s = -inf;
      s.gyro_rad_s = wild(rng);
      s.accel_m_s2 = nan;
      s.gps_lat_deg = 1e300;
      s.gps_lon_deg = wild(rng);
      s.gps_fresh = true;
      s.v_ref_m_s = wild(rng);
      ToMessage(s, static_cast<std::uint32_t>(platoon), sent, MonotonicNs(), &m);
      samples->write(&m);
      t.platoon_id(static_cast<std::uint32_t>(platoon));
      t.vehicle_id(static_cast<std::uint32_t>(kind == 1 ? 99 : claim));
      t.tick(k % 10000);
      t.position_m(kind == 0 ? nan : wild(rng));
      t.speed_m_s(wild(rng));
      truth->write(&t);
      ++sent;
      if (k % 5 == 0) SleepUntil(std::chrono::steady_clock::now() + std::chrono::milliseconds(1));
    }
    eprosima::fastdds::dds::PublicationMatchedStatus ms, mt;
    samples->get_publication_matched_status(ms);
    truth->get_publication_matched_status(mt);
    spdlog::info("rogue: {} garbage samples sent, matched readers: samples {}, truth {}", sent,
                 ms.total_count, mt.total_count);
    return kExitOk;
  });
}
