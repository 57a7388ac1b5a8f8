#pragma once

#include <optional>
#include <vector>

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

/// Whether the raised residuals' signs (`flags`, `signs` as below) agree with `row`'s direction
/// for one sign of the fault.
constexpr bool DirectionsAgree(const residual::MonitoredSensorInfo& row, ResidualMask flags,
                               const residual::ResidualDirection& signs) {
  bool agrees[2] = {true, true};  // the sensor reading high, low
  for (int r = 0; r < residual::kComponentResidualCount; ++r) {
    if (!(flags & Bit(r)) || row.direction[r] == 0 || signs[r] == 0) continue;
    agrees[0] = agrees[0] && signs[r] == row.direction[r];
    agrees[1] = agrees[1] && signs[r] == -row.direction[r];
  }
  return agrees[0] || agrees[1];
}

/// The sensors whose signature holds every raised flag with the raised residuals' directions:
/// what a partial signature leaves open, in kMonitoredSensorTable order.
inline std::vector<sim::Component> SensorsConsistentWith(ResidualMask flags,
                                                         const residual::ResidualDirection& signs) {
  std::vector<sim::Component> out;
  for (const residual::MonitoredSensorInfo& row : residual::kMonitoredSensorTable) {
    if (flags != 0 && (flags & ~row.signature) == 0 && DirectionsAgree(row, flags, signs)) {
      out.push_back(row.component);
    }
  }
  return out;
}

/// The match of DESIGN §6 when some residuals could not respond: `flags` raised, `blind` the
/// residuals that were not updated at some time of the evidence window (an outage, a refused
/// reading: R3/R4 start their window W afresh after one), `signs` the sign of each raised
/// residual at its rise. A row matches when it holds every raised flag, the residuals of it
/// that did not rise are transient ones (MonitoredSensorInfo::transient) that were blind, and
/// the raised residuals' signs agree with its direction for one sign of the fault (a directional
/// residual test: left and right encoders share R2 and R5, and differ in R2's sign against
/// R5's). The sensor, if exactly one row matches.
constexpr std::optional<sim::Component> MatchSignatureAcrossBlindness(
    ResidualMask flags, ResidualMask blind, const residual::ResidualDirection& signs) {
  std::optional<sim::Component> found;
  int matches = 0;
  for (const residual::MonitoredSensorInfo& row : residual::kMonitoredSensorTable) {
    const ResidualMask missing = static_cast<ResidualMask>(row.signature & ~flags);
    if (flags == 0 || (flags & ~row.signature) != 0) continue;
    if ((missing & ~(row.transient & blind)) != 0) continue;
    if (!DirectionsAgree(row, flags, signs)) continue;
    found = row.component;
    ++matches;
  }
  if (matches != 1) return std::nullopt;
  return found;
}

}  // namespace fdi::decision
