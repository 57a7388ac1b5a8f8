// bare_subscriber: the floor the RSU monitor is measured against (benchmarks/
// monitor_throughput.sh, docs/PERFORMANCE.md). A Fast DDS participant that takes
// fdi/sensor_sample (and, with --truth, fdi/vehicle_truth) of one platoon with the monitor's
// own QoS (built-in or the profile's, --qos-variant included), woken by the same listener the
// monitor uses, and does nothing with the samples but count them and their sequence gaps.
// It ends --idle seconds after the last sample and prints one line:
//
//   bare_subscriber: samples=S truths=T lost=L cpu_s=C cpu_us_per_sample=X
//
// cpu_s is the process's CPU time (every thread, Fast DDS's included) from the creation of the
// readers to the end, as the monitor's summary counts it.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <map>
#include <utility>

#include "fdi/cli/option_checks.hpp"
#include "fdi/services/dds_node.hpp"
#include "fdi/services/listeners.hpp"
#include "fdi/services/runtime.hpp"
#include "fdi/services/topics.hpp"
#include "fdiPubSubTypes.h"

namespace {

using namespace fdi::services;
using eprosima::fastdds::dds::SampleInfo;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Counts {
  std::uint64_t samples = 0, truths = 0, lost = 0;
};

int Run(const NodeConfig& nc, int platoon, int platoons, bool truth, double idle_s) {
  Waker waker;  // the listeners outlive the node, whose readers point at them
  DataWaker sample_events(&waker), truth_events(&waker);
  DdsNode node(nc);
  std::vector<std::string> partitions;
  for (int p = platoon; p < platoon + platoons; ++p)
    partitions.push_back(VehiclePartitionPattern(p));
  const auto served = [&](std::uint32_t id) {
    return static_cast<int>(id) >= platoon && static_cast<int>(id) < platoon + platoons;
  };
  auto* samples =
      node.CreateReader(node.topic<fdi::msg::SensorSamplePubSubType>(kSensorSampleTopic),
                        SensorSampleReaderQos(), &sample_events, partitions);
  eprosima::fastdds::dds::DataReader* truths = nullptr;
  if (truth) {
    truths = node.CreateReader(node.topic<fdi::msg::VehicleTruthPubSubType>(kVehicleTruthTopic),
                               VehicleTruthReaderQos(), &truth_events, partitions);
  }
  const double cpu0 = CpuSeconds();
  Counts c;
  // Per (platoon, vehicle): the seq expected next.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint64_t> next_seq;
  fdi::msg::SensorSample m;
  fdi::msg::VehicleTruth t;
  SampleInfo info;
  bool heard = false;
  auto last = Clock::now();
  const auto idle =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(idle_s));
  while (!ShutdownRequested() && !(heard && Clock::now() - last > idle)) {
    waker.WaitUntil(Clock::now() + std::chrono::milliseconds(100));
    bool any = false;
    while (samples->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || !served(m.platoon_id())) continue;
      any = true;
      ++c.samples;
      auto [it, first] = next_seq.try_emplace({m.platoon_id(), m.vehicle_id()}, m.seq() + 1);
      if (!first) {
        if (m.seq() > it->second) c.lost += m.seq() - it->second;
        it->second = std::max(it->second, m.seq() + 1);
      }
    }
    while (truths != nullptr && truths->take_next_sample(&t, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && served(t.platoon_id())) ++c.truths;
    }
    if (any) {
      heard = true;
      last = Clock::now();
    }
  }
  const double cpu = CpuSeconds() - cpu0;
  std::printf(
      "bare_subscriber: samples=%llu truths=%llu lost=%llu cpu_s=%.3f cpu_us_per_sample=%.1f\n",
      static_cast<unsigned long long>(c.samples), static_cast<unsigned long long>(c.truths),
      static_cast<unsigned long long>(c.lost), cpu,
      c.samples ? 1e6 * cpu / static_cast<double>(c.samples) : 0.0);
  std::fflush(stdout);
  return c.samples > 0 ? kExitOk : kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  NodeConfig nc;
  std::string log_level = "warn";
  int platoon = 0, platoons = 1;
  bool truth = false;
  double idle_s = 3.0;
  CLI::App app{
      "bare_subscriber: takes the samples of a platoon (or of several: --platoons) with the "
      "monitor's QoS and does nothing else "
      "(the floor of benchmarks/monitor_throughput.sh)"};
  AddCommonOptions(app, &nc, &log_level);
  app.add_option("--platoon", platoon, "platoon id (default 0)")->check(CLI::NonNegativeNumber);
  app.add_option("--platoons", platoons,
                 "take the platoons --platoon .. --platoon + N - 1, as a monitor of a fleet "
                 "(default 1)")
      ->check(CLI::Range(1, 1000));
  app.add_flag("--truth", truth, "take fdi/vehicle_truth too (the monitor's roadside emulation)");
  app.add_option("--idle", idle_s, "end this many seconds after the last sample (default 3)")
      ->check(fdi::cli::PositiveSeconds());
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  SetupLogging("bare_subscriber", log_level);
  InstallShutdownHandlers();
  nc.name = "bare_subscriber";
  return RunLogged([&] { return Run(nc, platoon, platoons, truth, idle_s); });
}
