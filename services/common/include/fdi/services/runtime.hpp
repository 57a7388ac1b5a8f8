#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "fdi/common/exit_status.hpp"
#include "fdi/scenario/scenario.hpp"

namespace CLI {
class App;
}

namespace fdi::services {

struct NodeConfig;

/// Makes SIGINT/SIGTERM request a clean shutdown: ShutdownRequested() turns true and every
/// Waker and SleepUntil returns at once (entities are deleted by the main thread); a second
/// signal ends the process. Call it before any thread is started (it blocks the signals for
/// the threads that follow and takes them on a thread of its own).
void InstallShutdownHandlers();
bool ShutdownRequested();
/// Sleeps until `deadline` or a shutdown request, whichever comes first.
/// @return false if the shutdown was requested.
bool SleepUntil(std::chrono::steady_clock::time_point deadline);

/// CLOCK_MONOTONIC in nanoseconds (the same clock in every process of one host).
std::int64_t MonotonicNs();
/// Wall clock, milliseconds since the Unix epoch.
std::int64_t UnixMs();

/// spdlog to stderr with the service name; `level` is trace, debug, info, warn, error,
/// critical or off.
/// @throws fdi::InvalidArgument for any other level (spdlog would silently take it as off).
void SetupLogging(const std::string& service, const std::string& level);

/// Adds --domain, --profile, --profiles-file, --qos-variant, --secure, --identity and
/// --log-level (checked: one of the names SetupLogging takes) to a command line.
void AddCommonOptions(CLI::App& app, NodeConfig* node, std::string* log_level);

/// Which run a service takes part in: the scenario file with its overrides, the platoon, and
/// a shorter duration. Defaults: platoon 0; the scenario's seed, vehicle count and duration.
struct RunSelection {
  std::string scenario;
  int platoon = 0;
  std::optional<std::uint64_t> seed;
  std::optional<int> vehicles;
  std::optional<double> duration_s;
};

/// Adds --scenario (required), --platoon, --seed (checked: 0 .. 2^64 − 1, no sign), --vehicles
/// and --duration (checked: finite, > 0, fdi::cli::PositiveSeconds).
void AddRunOptions(CLI::App& app, RunSelection* run);

/// The scenario of a run and the ticks to run (the scenario's, or fewer with --duration).
struct SelectedRun {
  scenario::Scenario scenario;
  std::int64_t ticks = 0;
};
/// @throws scenario::ScenarioError, fdi::InvalidArgument (platoon < 0, duration ≤ 0 or not
///         finite).
SelectedRun LoadRun(const RunSelection& run);

/// Checks that `ticks` periods of `period_s` at `time_scale` (simulated seconds per wall
/// second) last at most fdi::cli::kMaxOptionSeconds of wall-clock time, so that every tick's
/// due time fits the steady clock.
/// @throws fdi::InvalidArgument naming --time-scale and the wall-clock length otherwise.
void CheckWallClockLength(std::int64_t ticks, double period_s, double time_scale);

// The project's exit statuses (libfdi/include/fdi/common/exit_status.hpp).
using fdi::kExitBadInput;
using fdi::kExitFailure;
using fdi::kExitOk;

/// Runs a service's body (fdi::RunReportingErrors), the error logged with spdlog:
/// fdi::InvalidArgument (bad input) → kExitBadInput, any other std::exception → kExitFailure.
int RunLogged(const std::function<int()>& body);

}  // namespace fdi::services
