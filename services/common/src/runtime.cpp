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
#include <thread>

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
  spdlog::set_level(spdlog::level::from_str(level));
}

void AddCommonOptions(CLI::App& app, NodeConfig* node, std::string* log_level) {
  app.add_option("--domain", node->domain, "DDS domain id (default 0)")->check(CLI::Range(0, 232));
  app.add_option("--profile", node->profile,
                 "participant profile: default, udp_only, udp_loopback, discovery_client "
                 "(default: default)");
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
  app.add_option("--log-level", *log_level, "trace, debug, info, warn, error (default info)");
}

void AddRunOptions(CLI::App& app, RunSelection* run) {
  app.add_option("--scenario", run->scenario, "scenario file (YAML)")->required();
  app.add_option("--platoon", run->platoon, "platoon id (default 0)");
  app.add_option("--seed", run->seed, "replace the scenario's noise seed");
  app.add_option("--vehicles", run->vehicles, "replace the scenario's vehicle count");
  app.add_option("--duration", run->duration_s, "stop after this simulated time [s]");
}

SelectedRun LoadRun(const RunSelection& run) {
  scenario::ScenarioOverrides overrides;
  overrides.seed = run.seed;
  overrides.vehicles = run.vehicles;
  SelectedRun out;
  out.scenario = scenario::LoadScenarioFile(run.scenario, overrides);
  if (run.platoon < 0) throw InvalidArgument("--platoon must be ≥ 0");
  out.ticks = out.scenario.sim.ticks();
  if (run.duration_s) {
    if (!(*run.duration_s > 0.0)) throw InvalidArgument("--duration must be > 0");
    out.ticks = std::min<std::int64_t>(
        out.ticks,
        static_cast<std::int64_t>(std::ceil(*run.duration_s / out.scenario.sim.period_s)));
  }
  return out;
}

int RunLogged(const std::function<int()>& body) {
  return RunReportingErrors(body, [](const std::string& m) { spdlog::error("{}", m); });
}

}  // namespace fdi::services
