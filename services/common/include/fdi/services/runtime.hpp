#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

namespace CLI {
class App;
}

namespace fdi::services {

struct NodeConfig;

/// Installs SIGINT/SIGTERM handlers that request a clean shutdown (the handler only sets a flag
/// and wakes waiters; entities are deleted by the main thread).
void InstallShutdownHandlers();
bool ShutdownRequested();
void RequestShutdown();
/// Sleeps until `deadline` or a shutdown request, whichever comes first.
/// @return false if the shutdown was requested.
bool SleepUntil(std::chrono::steady_clock::time_point deadline);

/// CLOCK_MONOTONIC in nanoseconds (the same clock in every process of one host).
std::int64_t MonotonicNs();
/// Wall clock, milliseconds since the Unix epoch.
std::int64_t UnixMs();

/// spdlog to stderr with the service name; `level` is trace, debug, info, warn, error.
void SetupLogging(const std::string& service, const std::string& level);

/// Adds --domain, --profile, --profiles-file and --log-level to a command line.
void AddCommonOptions(CLI::App& app, NodeConfig* node, std::string* log_level);

/// Exit statuses shared by the services: 0 success, 1 runtime failure, 2 bad input.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

/// Runs a service's body and turns what escapes it into an exit status, logged with spdlog:
/// fdi::InvalidArgument (bad input, scenario errors) → kExitBadInput, any other
/// std::exception → kExitFailure.
int RunLogged(const std::function<int()>& body);

}  // namespace fdi::services
