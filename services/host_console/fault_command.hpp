#pragma once

#include <optional>
#include <string>

#include "fdi/services/dds_node.hpp"

namespace fdi::services {

/// `host_console fault`: inject a fault into a running simulated vehicle_agent, or clear its
/// run-time faults (fdi/fault_command, DESIGN §2: for demos and tests). Defaults: platoon 0;
/// start now; no end; clear every component when `component` is empty.
struct FaultOptions {
  int platoon = 0;
  int vehicle = -1;
  std::string component;  ///< ir_front ... actuator; "" with clear: every component.
  std::string kind;       ///< bias, gain, stuck, drift, noise, dropout.
  std::optional<double> value;
  std::optional<double> start_s, end_s;  ///< Simulated seconds.
  bool clear = false;
  double match_timeout_s = 5.0;  ///< How long to wait for an agent to hear the command.
};

/// Checks the options (kExitBadInput with a message naming what is wrong), publishes one
/// FaultCommand and waits until the agents have it. kExitFailure if no agent is listening.
int SendFaultCommand(const NodeConfig& node, const FaultOptions& options);

}  // namespace fdi::services
