#include "fault_command.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>

#include "fdi/services/fault_decoder.hpp"
#include "fdi/services/listeners.hpp"
#include "fdi/services/runtime.hpp"
#include "fdi/services/topics.hpp"
#include "fdi/sim/fault.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {

namespace {

// What is wrong with the options, or "" if nothing: what an agent's DecodeFault would refuse,
// worded with the options (the agent resolves a start not given to its now, unknown here).
std::string Problem(const FaultOptions& o) {
  if (o.vehicle < 0) return "the vehicle must be 0 or more";
  if (o.platoon < 0) return "--platoon must be 0 or more";
  const FaultFields fields{o.clear, o.component, o.kind, o.value, o.start_s, o.end_s};
  return DecodeFault(fields, o.vehicle, -sim::kForever, {"--value", "--start", "--end"}).error;
}

}  // namespace

int SendFaultCommand(const NodeConfig& node_config, const FaultOptions& o) {
  if (const std::string why = Problem(o); !why.empty()) {
    spdlog::error("fault: {}", why);
    return kExitBadInput;
  }
  NodeConfig nc = node_config;
  nc.name = "host_console_fault";
  DdsNode node(nc);
  eprosima::fastdds::dds::DataWriter* w = node.CreateWriter(
      node.topic<msg::FaultCommandPubSubType>(kFaultCommandTopic), FaultCommandWriterQos());
  // Volatile topic: the command reaches only the agents matched when it is written.
  const auto timeout = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(o.match_timeout_s));
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (!WaitForMatch(w, 1, timeout)) {
    spdlog::error("fault: no vehicle agent is listening on domain {} (waited {} s)",
                  node_config.domain, o.match_timeout_s);
    return kExitFailure;
  }
  // The agents are discovered one by one: wait until no new one has matched for a second (the
  // target may not be the first), within the same timeout.
  for (int matched = MatchedReaders(w); std::chrono::steady_clock::now() < deadline;) {
    SleepUntil(std::chrono::steady_clock::now() + std::chrono::seconds(1));
    if (MatchedReaders(w) == matched || ShutdownRequested()) break;
    matched = MatchedReaders(w);
  }
  if (MatchedReaders(w) == 0) {
    spdlog::error("fault: the vehicle agents of domain {} went away", node_config.domain);
    return kExitFailure;
  }
  msg::FaultCommand c;
  c.platoon_id(static_cast<std::uint32_t>(o.platoon));
  c.vehicle_id(static_cast<std::uint32_t>(o.vehicle));
  c.clear(o.clear);
  c.component_name(o.component);
  c.kind(o.kind);
  const double nan = std::nan("");
  c.value(o.value.value_or(nan));
  c.start_s(o.start_s.value_or(nan));
  c.end_s(o.end_s.value_or(nan));
  w->write(&c);
  if (w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0)) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    spdlog::error("fault: not every vehicle agent acknowledged the command within 5 s ({} matched)",
                  MatchedReaders(w));
    return kExitFailure;
  }
  if (o.clear) {
    std::printf("cleared the run-time faults of vehicle %d (%s); %d agent(s) told\n", o.vehicle,
                o.component.empty() ? "every component" : o.component.c_str(), MatchedReaders(w));
  } else {
    std::printf("fault sent to vehicle %d: %s %s%s; %d agent(s) told\n", o.vehicle,
                o.component.c_str(), o.kind.c_str(),
                o.value ? (" " + std::to_string(*o.value)).c_str() : "", MatchedReaders(w));
  }
  return kExitOk;
}

}  // namespace fdi::services
