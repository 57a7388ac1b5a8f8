#include "ack_command.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <optional>

#include "alarm_store.hpp"
#include "fdi/services/listeners.hpp"
#include "fdi/services/runtime.hpp"
#include "fdi/services/topics.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {

int Acknowledge(const NodeConfig& node_config, const std::string& db, const std::string& id,
                const std::string& operator_name) {
  AlarmStore store(db);
  const std::optional<std::string> alarm = store.ResolveAlarm(id);
  if (!alarm) {
    spdlog::error("{}: no alarm {} in the history", db, id);
    return kExitBadInput;
  }
  const StoredAck ack{*alarm, operator_name, UnixMs()};
  store.InsertAck(ack.alarm_id, ack.operator_name, ack.unix_ms);
  NodeConfig nc = node_config;
  nc.name = "host_console_ack";
  DdsNode node(nc);
  eprosima::fastdds::dds::DataWriter* w =
      node.CreateWriter(node.topic<msg::AlarmAckPubSubType>(kAlarmAckTopic), AlarmAckWriterQos());
  // Volatile topic: give the running consoles a moment to match, then publish.
  WaitForMatch(w, 1, std::chrono::seconds(2));
  msg::AlarmAck k = ToMessage(ack);
  w->write(&k);
  w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  std::printf("acknowledged %s (%d console(s) told)\n", alarm->c_str(), MatchedReaders(w));
  return kExitOk;
}

}  // namespace fdi::services
