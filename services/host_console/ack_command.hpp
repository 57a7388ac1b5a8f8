#pragma once

#include <string>

#include "fdi/services/dds_node.hpp"

namespace fdi::services {

/// `host_console ack ID`: resolves ID (an alarm id, or a history row) in the history `db`,
/// stores the acknowledgement by `operator_name` there and publishes it on fdi/alarm_ack, so
/// that the running consoles store and show it too (it waits up to 2 s for them to match).
/// kExitBadInput (logged) if the history has no such alarm. @throws StoreError, DdsError.
int Acknowledge(const NodeConfig& node, const std::string& db, const std::string& id,
                const std::string& operator_name);

}  // namespace fdi::services
