// host_console: live alarms and status over DDS, durable history in SQLite. See README.md.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "ack_command.hpp"
#include "fault_command.hpp"
#include "fdi/cli/option_checks.hpp"
#include "fdi/services/metrics.hpp"
#include "fdi/services/runtime.hpp"
#include "history_command.hpp"
#include "host_console_app.hpp"
#include "motorway_file.hpp"
#include "road_json.hpp"
#include "user_command.hpp"

int main(int argc, char** argv) {
  using namespace fdi::services;
  HostConsoleConfig config;
  std::string log_level = "info";
  CLI::App app{"host_console: operators' view of the platoon alarms"};
  app.add_option("--db", config.db, "alarm history, SQLite (default alarms.sqlite)");
  app.add_option("--status-every", config.status_every_s,
                 "status line period [s] (default 1 on a terminal, else 5)")
      ->check(fdi::cli::PositiveSeconds());
  app.add_flag("--quiet", config.quiet, "store only, print nothing");
  app.add_option("--exit-after", config.exit_after_s, "stop after this many seconds")
      ->check(fdi::cli::NonNegativeSeconds());
  config.http.web_root = FDI_WEB_ROOT;
  app.add_flag("!--no-web", config.web, "no web console, the terminal only");
  app.add_option("--http-address", config.http.address,
                 "web console address (default 127.0.0.1: loopback only; any other needs "
                 "--tls-cert, --tls-key and --users)");
  app.add_option("--http-port", config.http.port,
                 "web console port (default 8080; 0 takes a free port, logged at start)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--web-root", config.http.web_root,
                 "folder with the page (public/) and uPlot (node_modules/) (default: the source "
                 "tree's services/host_console/web)");
  app.add_option("--web-rate", config.web_status_rate_hz,
                 "most statuses sent to each page per second (default 5)")
      ->check(fdi::cli::FiniteRange(0.1, 100.0));
  app.add_option("--tls-cert", config.http.tls_cert,
                 "web console over HTTPS only: its certificate (PEM, may hold the chain)");
  app.add_option("--tls-key", config.http.tls_key,
                 "the certificate's private key (PEM, no passphrase)");
  app.add_option("--users", config.http.users_file,
                 "operator accounts (host_console user add): a login is required for the web "
                 "console");
  app.add_option("--platoon", config.platoon,
                 "the platoon whose status the status line shows and the web page opens on "
                 "(default: the first heard; the page lists every platoon and drills down to "
                 "any); alarms of every platoon are stored and shown");
  std::string motorway_file;
  app.add_option("--motorway", motorway_file,
                 "a motorway file (deploy/motorways/*.yaml): the web page draws its road, RSUs "
                 "and platoons (GET /api/motorway)");
  AddMetricsOptions(app, &config.metrics);
  AddCommonOptions(app, &config.node, &log_level);
  app.fallthrough();

  HistoryOptions history_options;
  CLI::App* history = app.add_subcommand("history", "list the stored alarm changes");
  history->add_option("--since", history_options.since,
                      "received at or after: Unix seconds or YYYY-MM-DDTHH:MM:SS UTC");
  history->add_option("--until", history_options.until, "received at or before (same forms)");
  history->add_option("--level", history_options.levels,
                      "only these levels, comma-separated: system,component,communication,data");
  history->add_flag("--json", history_options.json,
                    "one JSON line per change (fields of fdi diagnose --events)");

  std::string ack_id, operator_name = getlogin() != nullptr ? getlogin() : "operator";
  CLI::App* ack = app.add_subcommand("ack", "acknowledge an alarm (alarm id or history row)");
  ack->add_option("ID", ack_id, "alarm id (p0/system/r1) or history row")->required();
  ack->add_option("--operator", operator_name, "who acknowledges (default: the login name)");
  FaultOptions fault;
  CLI::App* fault_cmd = app.add_subcommand(
      "fault", "inject a fault into a running simulated vehicle (or --clear its faults)");
  fault_cmd->add_option("VEHICLE", fault.vehicle, "vehicle id (0 = leader)")->required();
  fault_cmd->add_option("COMPONENT", fault.component,
                        "ir_front, ir_rear, encoder_left, encoder_right, gps, gyro, "
                        "accelerometer, actuator (with --clear: only this one)");
  fault_cmd->add_option("KIND", fault.kind, "bias, gain, stuck, drift, noise, dropout");
  fault_cmd->add_option("--value", fault.value,
                        "bias [unit of the reading], gain factor, "
                        "drift rate [/s], noise sigma");
  fault_cmd->add_option("--start", fault.start_s, "simulated time it starts [s] (default now)");
  fault_cmd->add_option("--end", fault.end_s, "simulated time it ends [s] (default never)");
  fault_cmd->add_option("--platoon", fault.platoon, "platoon id (default 0)");
  fault_cmd->add_flag("--clear", fault.clear, "clear the run-time faults instead");
  UserCommand user_command;
  CLI::App* user = app.add_subcommand("user", "the web console's operator accounts (--users FILE)");
  CLI::App* user_add = user->add_subcommand(
      "add", "add an account; the password from standard input (asked twice on a terminal)");
  user_add->add_option("NAME", user_command.name, "operator name (1-64 characters, no ':')")
      ->required();
  CLI::App* user_remove = user->add_subcommand("remove", "remove an account (its sessions end)");
  user_remove->add_option("NAME", user_command.name, "operator name")->required();
  CLI::App* user_list = user->add_subcommand("list", "list the accounts");
  for (CLI::App* verb : {user_add, user_remove, user_list}) verb->fallthrough();
  user->fallthrough();
  user->require_subcommand(1);
  app.require_subcommand(0, 1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  SetupLogging("host_console", log_level);
  if (config.node.identity.empty()) config.node.identity = "console_main";  // --secure
  return RunLogged([&] {
    if (*history) return PrintHistory(config.db, history_options);
    if (*ack) return Acknowledge(config.node, config.db, ack_id, operator_name);
    if (*fault_cmd) return SendFaultCommand(config.node, fault);
    if (*user) {
      user_command.verb = *user_add      ? UserCommand::Verb::kAdd
                          : *user_remove ? UserCommand::Verb::kRemove
                                         : UserCommand::Verb::kList;
      user_command.users_file = config.http.users_file;
      return RunUserCommand(user_command);
    }
    if (!motorway_file.empty()) {
      config.http.road_json = fdi::motorway::RoadJson(fdi::motorway::LoadMotorway(motorway_file))
                                  .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    }
    InstallShutdownHandlers();
    HostConsoleApp console(config);
    return console.Run();
  });
}
