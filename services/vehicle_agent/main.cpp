// vehicle_agent: one simulated (or replayed) vehicle of a platoon over DDS. See README.md.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "fdi/cli/option_checks.hpp"
#include "fdi/common/error.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/services/runtime.hpp"
#include "vehicle_agent_app.hpp"

int main(int argc, char** argv) {
  using namespace fdi::services;
  VehicleAgentConfig config;
  std::string log_level = "info";
  CLI::App app{"vehicle_agent: simulates or replays one vehicle and publishes its samples"};
  AddRunOptions(app, &config.run);
  app.add_option("--vehicle", config.vehicle, "vehicle index, 0 = leader (default 0)");
  app.add_option("--time-scale", config.time_scale,
                 "simulated seconds per wall-clock second (default 1)")
      ->check(fdi::cli::PositiveFinite());
  app.add_option("--replay", config.replay, "replay this recorded log (fdi simulate --out)");
  app.add_option("--epoch", config.epoch_unix_ms,
                 "common start time of tick 0, Unix ms (default: the one vehicle 0 announces "
                 "on fdi/platoon_start; needs synchronised clocks across hosts)");
  app.add_option("--start-lead", config.start_lead_s,
                 "vehicle 0 only: announce tick 0 this far ahead [s] (default 1, at most 60)")
      ->check(fdi::cli::FiniteRange(0.0, kMaxStartLeadS));
  app.add_option("--neighbour-wait", config.neighbour_wait_s,
                 "wall-clock wait for a neighbour's truth [s] (default 0.1)")
      ->check(fdi::cli::NonNegativeSeconds());
  app.add_option("--discovery-timeout", config.discovery_timeout_s,
                 "wait for the monitor and neighbours [s] (default 10)")
      ->check(fdi::cli::NonNegativeSeconds());
  app.add_option("--position-file", config.position_file,
                 "write the vehicle's position (t_s s_m x_m y_m) to this file every 0.1 s of "
                 "scenario time, for the lab's radio channel (deploy/netlab.sh radio)");
  bool count_vehicles = false;
  app.add_flag("--count-vehicles", count_vehicles,
               "print the scenario's vehicle count and exit (for launchers)");
  AddCommonOptions(app, &config.node, &log_level);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  SetupLogging("vehicle_agent", log_level);
  if (count_vehicles) {
    return RunLogged([&] {
      std::printf("%d\n", LoadRun(config.run).scenario.sim.platoon.vehicles());
      return kExitOk;
    });
  }
  InstallShutdownHandlers();
  return RunLogged([&] {
    VehicleAgentApp agent(config);
    return agent.Run();
  });
}
