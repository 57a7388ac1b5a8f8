#include "fdi/services/runtime.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "fdi/cli/option_checks.hpp"
#include "fdi/common/error.hpp"
#include "fdi/services/dds_node.hpp"
#include "fdi/services/listeners.hpp"
#include "shutdown_registry.hpp"

namespace fdi::services {

namespace {

std::atomic<bool> g_shutdown{false};
std::mutex g_mutex;  // guards g_wakers; g_sleep waits on it
std::condition_variable g_sleep;
std::set<Waker*> g_wakers;

void NotifyShutdown() {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_shutdown.store(true);
  for (Waker* w : g_wakers) w->Notify();
  g_sleep.notify_all();
}

}  // namespace

namespace internal {
void RegisterWaker(Waker* w) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_wakers.insert(w);
}
void UnregisterWaker(Waker* w) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_wakers.erase(w);
}
}  // namespace internal

void InstallShutdownHandlers() {
  // SIGINT and SIGTERM are blocked in this thread, so in every thread created after it (Fast
  // DDS's, httplib's), and taken by one thread with sigwait: it can lock and notify, which a
  // signal handler may not, so nothing polls for the request. A second signal ends the process
  // at once (a shutdown that hangs can still be interrupted).
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set] {
    int signal = 0;
    sigwait(&set, &signal);
    NotifyShutdown();
    sigwait(&set, &signal);
    std::_Exit(128 + signal);
  }).detach();
}

bool ShutdownRequested() { return g_shutdown.load(); }

bool SleepUntil(std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(g_mutex);
  g_sleep.wait_until(lock, deadline, [] { return g_shutdown.load(); });
  return !g_shutdown.load();
}

std::int64_t MonotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

std::int64_t UnixMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void SetupLogging(const std::string& service, const std::string& level) {
  auto logger = spdlog::stderr_color_mt(service);
  logger->set_pattern("%H:%M:%S.%e %n %^%l%$ %v");
  spdlog::set_default_logger(logger);
  // from_str maps an unknown name to "off": the command line checks it (LogLevelName), a
  // caller that did not is told.
  const spdlog::level::level_enum parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off") {
    throw InvalidArgument("unknown log level '" + level + "'");
  }
  spdlog::set_level(parsed);
}

void AddCommonOptions(CLI::App& app, NodeConfig* node, std::string* log_level) {
  app.add_option("--domain", node->domain, "DDS domain id (default 0)")->check(CLI::Range(0, 232));
  app.add_option("--profile", node->profile,
                 "participant profile: default, udp_only, udp_roaming, udp_loopback, "
                 "discovery_client (default: default)");
  app.add_flag("--shared-memory", node->shared_memory,
               "keep the shared-memory transport of a profile with Fast DDS's built-in ones "
               "(default: UDPv4 alone; with it, UDPv4 alone too while ports of processes "
               "killed hard are still written to, which it says: docs/ROBUSTNESS.md)");
  app.add_option("--socket-buffer", node->socket_buffer_bytes,
                 "receive and send buffer of each UDP socket in bytes, 0 or 65536 .. 1073741824 "
                 "(default 4194304; 0: the kernel's default, 208 KiB on Linux, with which a "
                 "process starved of CPU drops datagrams: docs/ROBUSTNESS.md, \"CPU overload\"; "
                 "the kernel caps it at net.core.rmem_max / wmem_max, which it says)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            const std::string range = cli::CheckFiniteRange(text, 0, 1073741824.0, false);
            if (!range.empty()) return range;
            const double v = std::stod(text);
            if (v != std::floor(v)) return "a whole number of bytes, got " + text;
            if (v != 0 && v < kMinSocketBufferBytes) {
              return "0 (the kernel's default) or at least 65536 (one datagram), got " + text;
            }
            return "";
          },
          "BYTES"));
  app.add_option("--peers", node->peers,
                 "unicast discovery: IPv4 addresses (comma-separated) to announce this "
                 "participant to, instead of the multicast group (every participant of those "
                 "hosts is found; use it under --secure, docs/SECURITY.md)")
      ->delimiter(',');
  app.add_option("--profiles-file", node->profiles_file,
                 "XML profiles (default: $FDI_PROFILES_FILE or deploy/profiles/fdi_profiles.xml)");
  app.add_option("--qos-variant", node->qos_variant,
                 "topic QoS variant: the profiles TOPIC.VARIANT of the profiles file where it has "
                 "them (shipped: best_effort, for fdi/sensor_sample; default none)");
  app.add_option("--secure", node->secure_dir,
                 "DDS Security: the PKI folder made by deploy/security/make_pki.sh (authenticated, "
                 "encrypted, access-controlled; every participant of the domain must use it)");
  app.add_option("--identity", node->identity,
                 "with --secure: the identity (identities/NAME) to run as (default: the "
                 "service's own, e.g. p0_vehicle_1, p0_monitor, console_main)");
  app.add_option("--log-level", *log_level,
                 "trace, debug, info, warn, error, critical, off (default info)")
      ->check(cli::LogLevelName());
}

void AddRunOptions(CLI::App& app, RunSelection* run) {
  app.add_option("--scenario", run->scenario, "scenario file (YAML)")->required();
  app.add_option("--platoon", run->platoon, "platoon id (default 0)");
  app.add_option("--seed", run->seed, "replace the scenario's noise seed (0 .. 2^64 - 1)")
      ->check(cli::SeedValue());
  app.add_option("--vehicles", run->vehicles, "replace the scenario's vehicle count");
  app.add_option("--duration", run->duration_s, "stop after this simulated time [s]")
      ->check(cli::PositiveSeconds());
}

SelectedRun LoadRun(const RunSelection& run) {
  scenario::ScenarioOverrides overrides;
  overrides.seed = run.seed;
  overrides.vehicles = run.vehicles;
  SelectedRun out;
  out.scenario = scenario::LoadScenarioFile(run.scenario, overrides);
  if (run.platoon < 0) throw InvalidArgument("--platoon must be ≥ 0");
  out.ticks = out.scenario.sim.ticks();  // ≤ SimulationConfig::kMaxTicks: validated
  if (run.duration_s) {
    if (!(std::isfinite(*run.duration_s) && *run.duration_s > 0.0)) {
      throw InvalidArgument("--duration must be a finite number > 0");
    }
    // In double first: the ratio of a long --duration to a short period may not fit 64 bits.
    const double asked = std::ceil(*run.duration_s / out.scenario.sim.period_s);
    if (asked < static_cast<double>(out.ticks)) out.ticks = static_cast<std::int64_t>(asked);
  }
  return out;
}

void CheckWallClockLength(std::int64_t ticks, double period_s, double time_scale) {
  const double wall_s = static_cast<double>(ticks) * period_s / time_scale;
  if (!(wall_s <= cli::kMaxOptionSeconds)) {
    std::ostringstream os;
    os << "--time-scale " << time_scale << ": the run would last " << wall_s
       << " s of wall-clock time (" << ticks << " ticks of " << period_s
       << " s), more than the 1e9 s a run may";
    throw InvalidArgument(os.str());
  }
}

int RunLogged(const std::function<int()>& body) {
  return RunReportingErrors(body, [](const std::string& m) { spdlog::error("{}", m); });
}

}  // namespace fdi::services
