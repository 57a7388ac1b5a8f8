#include "fdi/decision/data_fault_diagnoser.hpp"

#include <cstdio>
#include <string>

#include "fdi/common/error.hpp"
#include "fdi/sim/fault.hpp"

namespace fdi::decision {

using residual::DataStatus;

DataFaultDiagnoser::DataFaultDiagnoser(int vehicles, double confirm_s)
    : confirm_s_(confirm_s), sensors_(static_cast<std::size_t>(vehicles)) {
  if (vehicles < 1) throw InvalidArgument("a data fault diagnoser needs at least one vehicle");
  if (!(confirm_s > 0.0)) throw InvalidArgument("data_fault_s must be a positive duration");
}

void DataFaultDiagnoser::Step(int vehicle, double t_s, bool arrived, const SensorStatuses& status,
                              std::vector<FdiEvent>* events) {
  auto& sensors = sensors_.at(static_cast<std::size_t>(vehicle));
  for (std::size_t k = 0; k < status.size(); ++k) {
    Sensor& s = sensors[k];
    if (status[k] == DataStatus::kValid) {
      s = Sensor{};
      continue;
    }
    if (!arrived) {
      // The whole vehicle is absent: restart the clock, keep what was diagnosed.
      s.refused = false;
      continue;
    }
    if (!s.refused) {
      s.refused = true;
      s.refused_since = t_s;
    }
    if (s.diagnosed || t_s - s.refused_since < confirm_s_) continue;
    s.diagnosed = true;
    FdiEvent e;
    e.t_s = t_s;
    e.type = EventType::kDiagnosis;
    e.level = EventLevel::kData;
    e.vehicle = vehicle;
    e.component = std::string(sim::ComponentName(residual::kMonitoredSensorTable[k].component));
    e.onset_s = s.refused_since;
    e.reason = std::string(residual::ToString(status[k]));
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.2f", t_s - s.refused_since);
    e.message = "vehicle " + std::to_string(vehicle) + ": " + e.component +
                " faulty (no valid reading for " + seconds + " s: " + e.reason + ")";
    events->push_back(std::move(e));
  }
}

}  // namespace fdi::decision
