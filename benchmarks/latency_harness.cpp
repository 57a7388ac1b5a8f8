// latency_harness: end-to-end latency of the distributed services, side by side with a raw
// Fast DDS two-hop relay of the same payload (not a test; see docs/PERFORMANCE.md).
//
//   latency_harness relay   [--domain N --profile P]       hop: bench/relay_in → bench/relay_out
//   latency_harness measure [--duration S] [--rate HZ] ...  publishes SensorSamples on
//       bench/relay_in at HZ, times their return on bench/relay_out, and times every Alarm on
//       fdi/alarm from the publication of the newest sample of the frame that raised it
//       (Alarm.source_stamp_ns, CLOCK_MONOTONIC) to its arrival here, subscribed like the
//       host console. One host: one monotonic clock.
//   latency_harness alarms  [--duration S] ...  only the alarms' timing, as in `measure`
//       (benchmarks/monitor_throughput.sh: no relay beside a loaded monitor).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <vector>

#include "fdi/cli/option_checks.hpp"
#include "fdi/services/conversions.hpp"
#include "fdi/services/dds_node.hpp"
#include "fdi/services/listeners.hpp"
#include "fdi/services/runtime.hpp"
#include "fdi/services/topics.hpp"

namespace {

using namespace fdi::services;
using eprosima::fastdds::dds::SampleInfo;
using eprosima::fastrtps::types::ReturnCode_t;
constexpr const char* kRelayIn = "bench/relay_in";
constexpr const char* kRelayOut = "bench/relay_out";

void Report(const char* name, std::vector<double> us) {
  if (us.empty()) {
    std::printf("%-28s n=0\n", name);
    return;
  }
  std::sort(us.begin(), us.end());
  auto q = [&](double p) {
    return us[std::min(us.size() - 1,
                       static_cast<std::size_t>(p * static_cast<double>(us.size())))];
  };
  std::printf("%-28s n=%-6zu p50=%9.1f us  p99=%9.1f us  max=%9.1f us\n", name, us.size(), q(0.5),
              q(0.99), us.back());
}

int Relay(const NodeConfig& nc) {
  Waker waker;  // the listeners outlive the node, whose readers point at them
  DataWaker events(&waker);
  DdsNode node(nc);
  auto* in = node.CreateReader(node.topic<fdi::msg::SensorSamplePubSubType>(kRelayIn),
                               SensorSampleReaderQos(), &events);
  auto* out = node.CreateWriter(node.topic<fdi::msg::SensorSamplePubSubType>(kRelayOut),
                                SensorSampleWriterQos());
  fdi::msg::SensorSample m;
  SampleInfo info;
  while (!ShutdownRequested()) {
    waker.WaitUntil(std::chrono::steady_clock::now() + std::chrono::milliseconds(100));
    while (in->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) out->write(&m);
    }
  }
  return 0;
}

// The alarms of `reader` raised after `start_ns`, each timed from its newest sample's
// publication (Alarm.source_stamp_ns) to now [µs].
void TakeAlarmLatencies(eprosima::fastdds::dds::DataReader* reader, std::int64_t start_ns,
                        std::vector<double>* alarm_us) {
  fdi::msg::Alarm a;
  SampleInfo info;
  while (reader->take_next_sample(&a, &info) == ReturnCode_t::RETCODE_OK) {
    // Only alarms raised during this run (not the TRANSIENT_LOCAL history of an earlier one).
    if (info.valid_data && a.source_stamp_ns() > start_ns) {
      alarm_us->push_back(1e-3 * static_cast<double>(MonotonicNs() - a.source_stamp_ns()));
    }
  }
}

int Alarms(const NodeConfig& nc, double duration_s) {
  Waker waker;
  DataWaker alarm_events(&waker);
  DdsNode node(nc);
  auto* alarms = node.CreateReader(node.topic<fdi::msg::AlarmPubSubType>(kAlarmTopic),
                                   AlarmReaderQos(), &alarm_events);
  const std::int64_t start_ns = MonotonicNs();
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(duration_s));
  std::vector<double> alarm_us;
  while (!ShutdownRequested() && std::chrono::steady_clock::now() < end) {
    waker.WaitUntil(end);
    TakeAlarmLatencies(alarms, start_ns, &alarm_us);
  }
  Report("sample -> alarm at console", alarm_us);
  std::fflush(stdout);
  return 0;
}

int Measure(const NodeConfig& nc, double duration_s, double rate_hz) {
  Waker waker;  // the listeners outlive the node, whose readers point at them
  DataWaker relay_events(&waker), alarm_events(&waker);
  DdsNode node(nc);
  auto* in = node.CreateWriter(node.topic<fdi::msg::SensorSamplePubSubType>(kRelayIn),
                               SensorSampleWriterQos());
  auto* back = node.CreateReader(node.topic<fdi::msg::SensorSamplePubSubType>(kRelayOut),
                                 SensorSampleReaderQos(), &relay_events);
  auto* alarms = node.CreateReader(node.topic<fdi::msg::AlarmPubSubType>(kAlarmTopic),
                                   AlarmReaderQos(), &alarm_events);
  WaitForMatch(in, 1, std::chrono::seconds(10));
  WaitForMatch(back, 1, std::chrono::seconds(10));
  const std::int64_t start_ns = MonotonicNs();
  std::vector<double> relay_us, alarm_us;
  fdi::msg::SensorSample m, r;
  SampleInfo info;
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / rate_hz));
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(duration_s));
  auto next = std::chrono::steady_clock::now();
  std::uint64_t seq = 0;
  fdi::sim::SensorSample payload;
  payload.ir_front_m = 0.5;
  while (!ShutdownRequested() && std::chrono::steady_clock::now() < end) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= next) {
      payload.tick = static_cast<std::int64_t>(seq);
      payload.vehicle = static_cast<int>(seq % 3);
      ToMessage(payload, 0, seq++, MonotonicNs(), &m);
      in->write(&m);
      next += period;
    }
    waker.WaitUntil(std::min(next, end));
    while (back->take_next_sample(&r, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data)
        relay_us.push_back(1e-3 * static_cast<double>(MonotonicNs() - r.stamp_ns()));
    }
    TakeAlarmLatencies(alarms, start_ns, &alarm_us);
  }
  Report("raw two-hop relay", relay_us);
  Report("sample -> alarm at console", alarm_us);
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  NodeConfig nc;
  std::string log_level = "warn";
  double duration_s = 30.0, rate_hz = 300.0;
  CLI::App app{"latency_harness: sample-to-alarm latency beside a raw Fast DDS two-hop relay"};
  AddCommonOptions(app, &nc, &log_level);
  app.fallthrough();
  CLI::App* relay = app.add_subcommand("relay", "republish bench/relay_in on bench/relay_out");
  CLI::App* measure = app.add_subcommand("measure", "publish, time the relay and the alarms");
  measure->add_option("--duration", duration_s, "seconds (default 30)")
      ->check(fdi::cli::PositiveSeconds());
  measure->add_option("--rate", rate_hz, "relay samples per second (default 300, at most 1e5)")
      ->check(fdi::cli::FiniteRange(1.0, 1e5));
  CLI::App* alarms = app.add_subcommand("alarms", "time the alarms only (no relay)");
  alarms->add_option("--duration", duration_s, "seconds (default 30)")
      ->check(fdi::cli::PositiveSeconds());
  app.require_subcommand(1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  SetupLogging("latency_harness", log_level);
  InstallShutdownHandlers();
  try {
    nc.name = *relay ? "latency_relay" : "latency_measure";
    if (*alarms) return Alarms(nc, duration_s);
    return *relay ? Relay(nc) : Measure(nc, duration_s, rate_hz);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
