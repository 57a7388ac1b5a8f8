// rsu_monitor: the roadside unit; frames, the libfdi pipeline, Alarm and FleetStatus over DDS.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "fdi/cli/option_checks.hpp"
#include "fdi/common/error.hpp"
#include "fdi/services/metrics.hpp"
#include "fdi/services/runtime.hpp"
#include "fleet_file.hpp"
#include "rsu_monitor_app.hpp"

int main(int argc, char** argv) {
  using namespace fdi::services;
  RsuMonitorConfig config;
  std::string log_level = "info", roadside = "truth";
  bool run_forever = false;
  CLI::App app{"rsu_monitor: assembles frames, runs the FDI pipeline, publishes alarms"};
  AddRunOptions(app, &config.run);
  std::string fleet_file;
  // Either the one platoon of --scenario, or the platoons of a fleet file.
  app.get_option("--scenario")->required(false);
  auto* fleet = app.add_option("--fleet", fleet_file,
                               "the platoons this monitor serves, each with its scenario "
                               "(deploy/fleets/*.yaml; instead of --scenario)");
  for (const char* one : {"--scenario", "--platoon", "--seed", "--vehicles", "--duration"}) {
    fleet->excludes(one);
  }
  // Or one RSU of a motorway: every platoon of its file, while it is responsible for it.
  std::string motorway_file, rsu_name;
  auto* motorway = app.add_option(
      "--motorway", motorway_file,
      "one roadside unit of this motorway (deploy/motorways/*.yaml, docs/MOTORWAY.md): every "
      "platoon of the file, published while this RSU is the one responsible for it, handed over "
      "to the next with its state (needs --rsu; instead of --scenario and --fleet)");
  auto* rsu = app.add_option("--rsu", rsu_name, "with --motorway: the RSU this monitor is");
  bool lab_radio = false;
  app.add_flag("--lab-radio", lab_radio,
               "with --motorway: the lab's radio (deploy/netlab.sh radio --motorway) decides which "
               "vehicles this RSU hears; without it the RSU's range is emulated here (a vehicle's "
               "pieces used only while it is within range_m)")
      ->needs(motorway);
  motorway->needs(rsu);
  rsu->needs(motorway);
  motorway->excludes(fleet);
  for (const char* one : {"--scenario", "--platoon", "--seed", "--vehicles", "--duration"}) {
    motorway->excludes(one);
  }
  app.add_option("--frame-wait", config.options.frame_wait_s,
                 "least wall-clock wait for the rest of a frame [s] (default 0.1)")
      ->check(fdi::cli::PositiveSeconds());
  app.add_option("--max-frame-wait", config.options.max_frame_wait_s,
                 "the most the frame wait adapts to when pieces arrive late [s] (default 1)")
      ->check(fdi::cli::PositiveSeconds());
  app.add_option("--gap-hold", config.options.gap_hold_s,
                 "simulated time a vehicle's missing samples are bridged with its last one [s] "
                 "(default 0.2; 0: never)")
      ->check(fdi::cli::NonNegativeSeconds());
  app.add_option("--silence-timeout", config.options.liveness.silence_timeout_s,
                 "a vehicle silent this long is lost [s] (default 0.3)")
      ->check(fdi::cli::PositiveSeconds());
  app.add_option("--startup-grace", config.options.liveness.startup_grace_s,
                 "a vehicle never heard is lost this long after the first traffic [s] (default 5)")
      ->check(fdi::cli::NonNegativeSeconds());
  app.add_option("--replay", config.options.replay,
                 "take the roadside spacings from this recorded log");
  app.add_option("--roadside", roadside,
                 "where the roadside spacings come from: truth (the RSU's sensor emulated from "
                 "every vehicle's fdi/vehicle_truth, default) or scan (a roadside sensor's "
                 "fdi/roadside_scan, one message per tick: platoon_publisher --roadside scan)")
      ->check(CLI::IsMember({"truth", "scan"}))
      ->excludes("--replay");
  app.get_option("--replay")->excludes(fleet);
  app.get_option("--replay")->excludes(motorway);
  app.add_flag("--forever", run_forever, "keep running after the last tick of the scenario");
  app.add_option("--network-window", config.options.network_window_s,
                 "wall-clock window of each vehicle's loss and latency in FleetStatus [s] "
                 "(default 10)")
      ->check(fdi::cli::PositiveSeconds());
  std::string detector = "adaptive";
  app.add_option("--detector", detector,
                 "the spacing residuals' evaluation (docs/DESIGN.md §6): adaptive (the paper's "
                 "threshold), fixed, cusum, glr or lag_compensated (the engine lags' term "
                 "removed: as quiet in manoeuvres, faster; needs platoon.engine_tau_s right "
                 "within 30 %); default adaptive")
      ->check(CLI::IsMember(fdi::decision::DetectorNames()));
  AddMetricsOptions(app, &config.metrics);
  AddCommonOptions(app, &config.node, &log_level);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  if (fleet_file.empty() && config.run.scenario.empty() && motorway_file.empty()) {
    std::fprintf(stderr, "rsu_monitor: --scenario, --fleet or --motorway is required (--help)\n");
    return kExitBadInput;
  }
  config.options.exit_at_end = !run_forever;
  config.options.detector = *fdi::decision::ParseDetectorKind(detector);
  config.options.roadside_scan = roadside == "scan";
  SetupLogging("rsu_monitor", log_level);
  InstallShutdownHandlers();
  return RunLogged([&] {
    if (!fleet_file.empty()) config.fleet = LoadFleetFile(fleet_file);
    if (!motorway_file.empty())
      config.motorway = MotorwaySelection{motorway_file, rsu_name, !lab_radio};
    RsuMonitorApp monitor(config);
    return monitor.Run();
  });
}
