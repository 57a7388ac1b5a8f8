// dds_spy: an eavesdropper for the security tests. It subscribes to every topic of the platoon
// (in the default partition and in every partition, "*", or in --partitions), with the
// services' QoS, for
// --duration seconds, and prints how many writers it ever matched and how many samples it
// took, per topic. A reader its permissions do not grant (under --secure) is reported and
// skipped. Exit 0 once the run is over, whatever it heard.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fdi/cli/option_checks.hpp"
#include "fdi/services/dds_node.hpp"
#include "fdi/services/runtime.hpp"
#include "fdi/services/topics.hpp"
#include "fdiPubSubTypes.h"

namespace {

using namespace fdi::services;
using eprosima::fastdds::dds::DataReader;
using eprosima::fastdds::dds::DataReaderQos;

struct Spied {
  std::string topic, partition;
  DataReader* reader = nullptr;
  std::function<void()> drain;
  std::uint64_t samples = 0;
};

// One reader of `topic` in `partition` (none if not granted), its samples counted by `drain`.
template <class PubSubType, class Message>
void Spy(DdsNode& node, const char* topic, const DataReaderQos& qos, const std::string& partition,
         std::vector<Spied>* out) {
  Spied s;
  s.topic = topic;
  s.partition = partition.empty() ? "(default)" : partition;
  try {
    s.reader = node.CreateReader(
        node.topic<PubSubType>(topic), qos, nullptr,
        partition.empty() ? std::vector<std::string>{} : std::vector<std::string>{partition});
  } catch (const DdsError& e) {
    spdlog::info("spy: no reader of {} in {}: {}", topic, s.partition, e.what());
    return;
  }
  out->push_back(s);
  Spied* self = &out->back();
  self->drain = [self] {
    Message m;
    eprosima::fastdds::dds::SampleInfo info;
    while (self->reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) ++self->samples;
    }
  };
}

}  // namespace

int main(int argc, char** argv) {
  NodeConfig node_config;
  std::string log_level = "info";
  double duration_s = 10.0;
  CLI::App app{"dds_spy: subscribes to every platoon topic and counts what it hears (tests)"};
  app.add_option("--duration", duration_s, "seconds to listen (default 10)")
      ->check(fdi::cli::PositiveSeconds());
  std::vector<std::string> partitions{"default", "*"};
  app.add_option("--partitions", partitions,
                 "partitions to listen in, comma-separated; 'default' is the default partition "
                 "(default: default,*)")
      ->delimiter(',');
  AddCommonOptions(app, &node_config, &log_level);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  SetupLogging("dds_spy", log_level);
  InstallShutdownHandlers();
  return RunLogged([&] {
    node_config.name = "dds_spy";
    if (node_config.identity.empty()) node_config.identity = "spy";
    DdsNode node(node_config);
    std::vector<Spied> spied;
    spied.reserve(16);  // the drains point into it
    for (std::string partition : partitions) {
      if (partition == "default") partition.clear();
      using namespace fdi::msg;
      Spy<SensorSamplePubSubType, SensorSample>(node, kSensorSampleTopic, SensorSampleReaderQos(),
                                                partition, &spied);
      Spy<VehicleTruthPubSubType, VehicleTruth>(node, kVehicleTruthTopic, VehicleTruthReaderQos(),
                                                partition, &spied);
      Spy<AlarmPubSubType, Alarm>(node, kAlarmTopic, AlarmReaderQos(), partition, &spied);
      Spy<FleetStatusPubSubType, FleetStatus>(node, kFleetStatusTopic, FleetStatusReaderQos(),
                                              partition, &spied);
      Spy<AlarmAckPubSubType, AlarmAck>(node, kAlarmAckTopic, AlarmAckReaderQos(), partition,
                                        &spied);
      Spy<FaultCommandPubSubType, FaultCommand>(node, kFaultCommandTopic, FaultCommandReaderQos(),
                                                partition, &spied);
      Spy<PlatoonStartPubSubType, PlatoonStart>(node, kPlatoonStartTopic, PlatoonStartReaderQos(),
                                                partition, &spied);
    }
    using Clock = std::chrono::steady_clock;
    const Clock::time_point end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                     std::chrono::duration<double>(duration_s));
    while (SleepUntil(std::min(end, Clock::now() + std::chrono::milliseconds(100)))) {
      for (Spied& s : spied) s.drain();
      if (std::chrono::steady_clock::now() >= end) break;
    }
    std::int64_t matched = 0;
    std::uint64_t samples = 0;
    for (Spied& s : spied) {
      s.drain();
      eprosima::fastdds::dds::SubscriptionMatchedStatus status;
      s.reader->get_subscription_matched_status(status);
      spdlog::info("spy: {} in {}: matched {} writer(s), {} sample(s)", s.topic, s.partition,
                   status.total_count, s.samples);
      matched += status.total_count;
      samples += s.samples;
    }
    spdlog::info("spy: {} readers, matched writers total {}, samples total {}", spied.size(),
                 matched, samples);
    return kExitOk;
  });
}
