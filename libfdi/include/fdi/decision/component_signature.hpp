#pragma once

#include <optional>

#include "fdi/residual/component_table.hpp"

namespace fdi::decision {

using residual::Bit;
using residual::ResidualMask;

/// The monitored sensor whose signature row (residual::kMonitoredSensorTable, DESIGN §5)
/// equals `flags` exactly, if any.
constexpr std::optional<sim::Component> MatchSignature(ResidualMask flags) {
  for (const residual::MonitoredSensorInfo& row : residual::kMonitoredSensorTable) {
    if (row.signature == flags) return row.component;
  }
  return std::nullopt;
}

}  // namespace fdi::decision
