#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "alarm_publisher.hpp"

namespace fdi::services {

/// What one RSU hands the next with a platoon's monitoring (fdi/monitor_handover's state,
/// docs/MOTORWAY.md "Handover"): the pipeline's whole state after frame `tick`
/// (pipeline::SavePipelineState) and the alarms' (AlarmPublisher::State).
struct PlatoonHandoverState {
  std::int64_t tick = -1;
  int vehicles = 0;
  std::string pipeline;
  AlarmPublisher::State alarms;
};

/// As bytes (cereal's portable binary archive, a format version first).
std::vector<std::uint8_t> EncodeHandoverState(const PlatoonHandoverState& state);
/// @throws fdi::InvalidArgument for bytes EncodeHandoverState did not write (another version,
///         truncated, malformed).
PlatoonHandoverState DecodeHandoverState(const std::vector<std::uint8_t>& bytes);

}  // namespace fdi::services
