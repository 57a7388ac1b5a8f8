#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "fdiPubSubTypes.h"

namespace CLI {
class App;
}
namespace prometheus {
class Counter;
class Exposer;
class Registry;
template <typename T>
class Family;
}  // namespace prometheus

namespace fdi::services {

/// Where a service exposes its Prometheus metrics. Defaults: port 0 (no exposer: metrics off);
/// address 127.0.0.1 (loopback only: the metrics name the platoon's vehicles and alarms, so
/// another interface is a choice, `--metrics-address 0.0.0.0`).
struct MetricsOptions {
  int port = 0;
  std::string address = "127.0.0.1";
};

/// Adds --metrics-port (0..65535, CLI11 refuses anything else with exit status 2) and
/// --metrics-address.
void AddMetricsOptions(CLI::App& app, MetricsOptions* options);

/// A service's Prometheus registry and, when a port is given, its HTTP exposer
/// (prometheus-cpp, `GET /metrics` in the text format). The registry exists either way, so the
/// service counts the same with metrics off; nothing is served then.
class MetricsEndpoint {
 public:
  /// @throws fdi::InvalidArgument if the address is not an IPv4 address, or the exposer cannot
  ///         listen there (the port taken): bad input, the message names the option and port.
  explicit MetricsEndpoint(const MetricsOptions& options);
  ~MetricsEndpoint();
  MetricsEndpoint(const MetricsEndpoint&) = delete;
  MetricsEndpoint& operator=(const MetricsEndpoint&) = delete;

  prometheus::Registry& registry() { return *registry_; }
  bool serving() const { return exposer_ != nullptr; }
  /// http://ADDRESS:PORT/metrics, or "" when not serving.
  std::string url() const;

 private:
  MetricsOptions options_;
  std::shared_ptr<prometheus::Registry> registry_;
  std::unique_ptr<prometheus::Exposer> exposer_;
};

/// A counter family of alarm changes with the labels `level` (system, component,
/// communication, data) and `event` (alarm_raised, ...: the history's names); a series appears
/// with its first change.
class AlarmChangeCounter {
 public:
  AlarmChangeCounter(prometheus::Registry& registry, const std::string& name,
                     const std::string& help);
  void Count(const msg::Alarm& a);

 private:
  prometheus::Family<prometheus::Counter>* family_;
};

/// A Prometheus counter that follows a count kept elsewhere (the services' own counters):
/// Set() adds what the count grew by since the last call.
class CounterMirror {
 public:
  explicit CounterMirror(prometheus::Counter* c = nullptr) : counter_(c) {}
  void Set(std::uint64_t count);

 private:
  prometheus::Counter* counter_;
  std::uint64_t last_ = 0;
};

/// The registry in the Prometheus text format (what `GET /metrics` answers; tests, logs).
std::string SerializeMetrics(prometheus::Registry& registry);

}  // namespace fdi::services
