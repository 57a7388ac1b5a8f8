#pragma once

#include <array>
#include <vector>

#include "fdi/decision/fdi_event.hpp"
#include "fdi/residual/component_table.hpp"
#include "fdi/residual/sensor_validator.hpp"

namespace fdi::decision {

/// The statuses of one vehicle's monitored sensors, in kMonitoredSensorTable order.
using SensorStatuses = std::array<residual::DataStatus, residual::kMonitoredSensorTable.size()>;

/// Diagnoses a sensor that gives no usable readings. The component residuals hold their state
/// while a reading is refused (SensorValidator: missing, non-finite, out of range, stuck), so a
/// sensor that is dead, not biased, never reaches a residual signature (a dropped-out encoder
/// was never diagnosed, docs/EVALUATION.md). Here, once one sensor of a vehicle has been refused
/// for `confirm_s` without a break while the vehicle's samples arrive, that sensor is diagnosed
/// faulty: a kDiagnosis of level kData naming the vehicle and the sensor, its onset the first
/// refused reading, its reason the latest status. A sample without any reading is a vehicle
/// that is absent (the network's matter: the RSU monitor's communication alarms), not a faulty
/// sensor: the clocks do not run. After valid readings again a later loss is diagnosed again.
class DataFaultDiagnoser {
 public:
  DataFaultDiagnoser() = default;
  DataFaultDiagnoser(int vehicles, double confirm_s);

  /// Vehicle `vehicle`'s statuses at `t_s`; `arrived`: its sample carries a reading
  /// (pipeline::HasReading). Appends a diagnosis to `events` when one is due.
  void Step(int vehicle, double t_s, bool arrived, const SensorStatuses& status,
            std::vector<FdiEvent>* events);

  /// The mutable state for pipeline::SavePipelineState (confirm_s and the vehicle count come
  /// from the constructor).
  template <class Archive>
  void SerializeState(Archive& ar) {
    ar(sensors_);
  }

 private:
  struct Sensor {
    double refused_since = 0.0;
    bool refused = false;
    bool diagnosed = false;  // in this episode of refusals
    template <class Archive>
    void SerializeState(Archive& ar) {
      ar(refused_since, refused, diagnosed);
    }
  };
  double confirm_s_ = 1.0;
  std::vector<std::array<Sensor, residual::kMonitoredSensorTable.size()>> sensors_;
};

}  // namespace fdi::decision
