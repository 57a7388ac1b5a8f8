#include "fdi/services/metrics.hpp"

#include <arpa/inet.h>
#include <prometheus/counter.h>
#include <prometheus/exposer.h>
#include <prometheus/family.h>
#include <prometheus/registry.h>
#include <prometheus/text_serializer.h>

#include <CLI/CLI.hpp>
#include <sstream>

#include "fdi/common/error.hpp"
#include "fdi/services/conversions.hpp"

namespace fdi::services {

void AddMetricsOptions(CLI::App& app, MetricsOptions* options) {
  app.add_option("--metrics-port", options->port,
                 "serve Prometheus metrics on this TCP port, GET /metrics (default 0: off)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--metrics-address", options->address,
                 "IPv4 address the metrics listen on (default 127.0.0.1: loopback only)");
}

MetricsEndpoint::MetricsEndpoint(const MetricsOptions& options)
    : options_(options), registry_(std::make_shared<prometheus::Registry>()) {
  if (options_.port == 0) return;
  if (options_.port < 0 || options_.port > 65535) {
    throw InvalidArgument("--metrics-port " + std::to_string(options_.port) +
                          ": expected 1..65535 (0: no metrics)");
  }
  in_addr a{};
  if (inet_pton(AF_INET, options_.address.c_str(), &a) != 1) {
    throw InvalidArgument("--metrics-address '" + options_.address +
                          "': expected an IPv4 address such as 127.0.0.1");
  }
  const std::string bind = options_.address + ":" + std::to_string(options_.port);
  try {
    exposer_ = std::make_unique<prometheus::Exposer>(bind, 1);
  } catch (const std::exception&) {
    // civetweb says only "null context when constructing CivetServer".
    throw InvalidArgument("--metrics-port " + std::to_string(options_.port) +
                          ": cannot listen on " + bind + " (is the port taken?)");
  }
  exposer_->RegisterCollectable(registry_);
}

MetricsEndpoint::~MetricsEndpoint() = default;

std::string MetricsEndpoint::url() const {
  if (!exposer_) return "";
  return "http://" + options_.address + ":" + std::to_string(options_.port) + "/metrics";
}

AlarmChangeCounter::AlarmChangeCounter(prometheus::Registry& registry, const std::string& name,
                                       const std::string& help)
    : family_(&prometheus::BuildCounter().Name(name).Help(help).Register(registry)) {}

void AlarmChangeCounter::Count(const msg::Alarm& a) {
  family_->Add({{"level", LevelName(a.level())}, {"event", EventName(a.event())}}).Increment();
}

void CounterMirror::Set(std::uint64_t count) {
  if (counter_ == nullptr || count <= last_) return;
  counter_->Increment(static_cast<double>(count - last_));
  last_ = count;
}

std::string SerializeMetrics(prometheus::Registry& registry) {
  std::ostringstream out;
  prometheus::TextSerializer().Serialize(out, registry.Collect());
  return out.str();
}

}  // namespace fdi::services
