#include "fdi/services/runtime.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <ctime>
#include <thread>

#include "fdi/common/error.hpp"
#include "fdi/services/dds_node.hpp"

namespace fdi::services {

namespace {
std::atomic<bool> g_shutdown{false};
extern "C" void OnSignal(int) { g_shutdown.store(true); }
}  // namespace

void InstallShutdownHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool ShutdownRequested() { return g_shutdown.load(); }
void RequestShutdown() { g_shutdown.store(true); }

bool SleepUntil(std::chrono::steady_clock::time_point deadline) {
  while (!ShutdownRequested()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return true;
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
        deadline - now, std::chrono::milliseconds(20)));
  }
  return false;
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
  app.add_option("--log-level", *log_level, "trace, debug, info, warn, error (default info)");
}

int RunLogged(const std::function<int()>& body) {
  try {
    return body();
  } catch (const InvalidArgument& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitFailure;
  }
}

}  // namespace fdi::services
