// platoon_publisher: a whole simulated platoon from one process, for load tests and demos on
// small machines. It runs libfdi's PlatoonSimulator for a scenario and publishes, every tick at
// the scenario's rate (× --time-scale), each vehicle's SensorSample and VehicleTruth with the
// services' own QoS — what n vehicle_agent processes publish, from one participant instead of
// n (the monitor cannot tell the difference, and 20 vehicles fit on two cores beside a browser).
// Run-time faults (fdi/fault_command) are not supported: use vehicle_agent for those.
// --roadside scan: instead of every vehicle's truth, one fdi/roadside_scan per tick with the
// simulator's roadside spacings z (the roadside sensor as its own publisher; the monitor then
// runs with --roadside scan).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <vector>

#include "fdi/cli/option_checks.hpp"
#include "fdi/common/error.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/services/conversions.hpp"
#include "fdi/services/platoon_schedule.hpp"
#include "fdi/services/runtime.hpp"
#include "fdi/sim/platoon_simulator.hpp"
#include "vehicle_stream_writers.hpp"

int main(int argc, char** argv) {
  using namespace fdi::services;
  using Clock = std::chrono::steady_clock;
  NodeConfig node_config;
  std::string log_level = "info", scenario_path;
  double time_scale = 1.0;
  std::optional<double> duration_s;
  std::optional<std::int64_t> epoch_unix_ms;
  int platoon = 0;
  std::string roadside = "truth";
  CLI::App app{"platoon_publisher: every vehicle of a simulated platoon from one process"};
  app.add_option("--scenario", scenario_path, "scenario YAML (deploy/scenarios/...)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--time-scale", time_scale, "wall-clock speed-up (default 1: real time)")
      ->check(fdi::cli::PositiveFinite());
  app.add_option("--duration", duration_s, "simulated seconds (default: the scenario's)")
      ->check(fdi::cli::PositiveSeconds());
  app.add_option("--epoch", epoch_unix_ms,
                 "Unix ms of tick 0, announced on fdi/platoon_start (default: 1 s after it is "
                 "announced, as the agents' --start-lead)");
  app.add_option("--platoon", platoon, "platoon id (default 0)");
  app.add_option("--roadside", roadside,
                 "publish every vehicle's fdi/vehicle_truth (truth, default: what the agents do) "
                 "or one fdi/roadside_scan per tick (scan: the roadside sensor's spacings, for "
                 "rsu_monitor --roadside scan)")
      ->check(CLI::IsMember({"truth", "scan"}));
  AddCommonOptions(app, &node_config, &log_level);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  SetupLogging("platoon_publisher", log_level);
  InstallShutdownHandlers();
  return RunLogged([&] {
    if (epoch_unix_ms) {
      if (const auto why = PlatoonSchedule::WhyNotFollowable(*epoch_unix_ms, time_scale)) {
        throw fdi::InvalidArgument("--epoch: " + *why);
      }
    }
    fdi::scenario::Scenario scenario = fdi::scenario::LoadScenarioFile(scenario_path);
    if (duration_s) scenario.sim.duration_s = *duration_s;
    fdi::sim::PlatoonSimulator simulator(scenario.sim);
    CheckWallClockLength(scenario.sim.ticks(), scenario.sim.period_s, time_scale);
    const int n = scenario.sim.platoon.vehicles();
    const auto& length = scenario.sim.platoon.length_m;

    node_config.name = "platoon_publisher";
    DdsNode node(node_config);
    // One pair of writers per vehicle, each in its vehicle's partition.
    std::vector<VehicleStreamWriters> writers;
    const bool scan = roadside == "scan";
    for (int i = 0; i < n; ++i) {
      writers.emplace_back(node, VehiclePartition(platoon, i),
                           i == 0 ? std::chrono::seconds(10) : std::chrono::seconds(2), !scan);
    }
    eprosima::fastdds::dds::DataWriter* scan_writer = nullptr;
    if (scan) {
      scan_writer =
          node.CreateWriter(node.topic<fdi::msg::RoadsideScanPubSubType>(kRoadsideScanTopic),
                            RoadsideScanWriterQos(), nullptr, RoadsidePartition(platoon));
      if (!WaitForMatch(scan_writer, 1, std::chrono::seconds(2))) {
        spdlog::warn("no reader of {} matched within 2 s; publishing anyway", kRoadsideScanTopic);
      }
    }
    // Tick 0 announced as the agents' vehicle 0 does (fdi/platoon_start): the monitor refuses
    // samples before it knows the platoon's schedule. By default 1 s ahead (the agents' start
    // lead), which the announcement reaches the monitor within.
    auto* start_writer = node.CreateWriter(
        node.topic<fdi::msg::PlatoonStartPubSubType>(kPlatoonStartTopic), PlatoonStartWriterQos());
    if (!WaitForMatch(start_writer, 1, std::chrono::seconds(2))) {
      spdlog::warn("no reader of {} matched within 2 s; announcing anyway", kPlatoonStartTopic);
    }
    fdi::msg::PlatoonStart start;
    start.platoon_id(static_cast<std::uint32_t>(platoon));
    start.vehicle_id(0);
    start.epoch_unix_ms(epoch_unix_ms.value_or(UnixMs() + 1000));
    start.time_scale(time_scale);
    start.ticks(scenario.sim.ticks());
    start_writer->write(&start);
    start_writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
    const Clock::time_point epoch =
        Clock::now() + std::chrono::milliseconds(start.epoch_unix_ms() - UnixMs());
    spdlog::info("tick 0 at {} (Unix ms)", start.epoch_unix_ms());
    const double wall_period_s = scenario.sim.period_s / time_scale;
    spdlog::info("platoon {} ({} vehicles): {} ticks of {} s at time-scale {}", platoon, n,
                 scenario.sim.ticks(), scenario.sim.period_s, time_scale);
    std::vector<std::uint64_t> seq(static_cast<std::size_t>(n), 0);
    fdi::msg::SensorSample m;
    fdi::msg::VehicleTruth t;
    fdi::msg::RoadsideScan z;
    z.platoon_id(static_cast<std::uint32_t>(platoon));
    std::int64_t late_ticks = 0;
    while (!simulator.done() && !ShutdownRequested()) {
      const std::int64_t k = simulator.tick();
      const Clock::time_point due =
          epoch + std::chrono::duration_cast<Clock::duration>(
                      std::chrono::duration<double>(static_cast<double>(k) * wall_period_s));
      if (Clock::now() > due + std::chrono::milliseconds(50)) ++late_ticks;
      if (!SleepUntil(due)) break;
      const fdi::sim::Frame& f = simulator.Step();
      if (scan_writer != nullptr) {
        z.tick(f.tick);
        z.t_s(f.t_s);
        z.stamp_ns(MonotonicNs());
        z.gap_m(f.roadside_gap_m);
        scan_writer->write(&z);
      }
      for (int i = 0; i < n; ++i) {
        const auto v = static_cast<std::size_t>(i);
        if (writers[v].truth != nullptr) {
          t.platoon_id(static_cast<std::uint32_t>(platoon));
          t.vehicle_id(static_cast<std::uint32_t>(i));
          t.tick(f.tick);
          t.t_s(f.t_s);
          t.length_m(length[v]);
          FillTruthState(f.truth[v], &t);
          writers[v].truth->write(&t);
        }
        ToMessage(f.samples[v], static_cast<std::uint32_t>(platoon), seq[v]++, MonotonicNs(), &m);
        writers[v].samples->write(&m);
      }
    }
    // The last tick's samples are still on their way: let the readers have them before the
    // participant goes.
    for (const VehicleStreamWriters& w : writers) {
      w.samples->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
      if (w.truth != nullptr)
        w.truth->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
    }
    if (scan_writer != nullptr) {
      scan_writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
    }
    spdlog::info("published {} ticks of {} vehicles ({} more than 50 ms late)", simulator.tick(), n,
                 late_ticks);
    return kExitOk;
  });
}
