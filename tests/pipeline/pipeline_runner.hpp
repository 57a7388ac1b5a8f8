#pragma once

#include <functional>
#include <string>
#include <vector>

#include "fdi/pipeline/fdi_pipeline.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/sim/platoon_simulator.hpp"

namespace fdi::testing {

using decision::EventLevel;
using decision::EventType;
using decision::FdiEvent;

inline pipeline::PipelineOptions OptionsFor(
    const sim::SimulationConfig& c,
    decision::DetectorKind kind = decision::DetectorKind::kAdaptive) {
  return pipeline::OptionsFor(c, {}, kind);
}

/// Simulates `c` and runs the pipeline; `tamper` may alter each monitor frame first.
inline std::vector<FdiEvent> RunPipeline(
    const sim::SimulationConfig& c, const pipeline::PipelineOptions& o,
    const std::function<void(pipeline::MonitorFrame*)>& tamper = {}) {
  sim::PlatoonSimulator simulator(c);
  pipeline::FdiPipeline fdi(o);
  pipeline::MonitorFrame frame;
  std::vector<FdiEvent> events;
  while (!simulator.done()) {
    pipeline::ToMonitorFrame(simulator.Step(), &frame);
    if (tamper) tamper(&frame);
    fdi.Step(frame, &events);
  }
  return events;
}

inline scenario::Scenario PaperScenario(const std::string& name) {
  return scenario::LoadScenarioFile(std::string(FDI_SOURCE_DIR) + "/deploy/scenarios/" + name +
                                    ".yaml");
}

inline std::vector<FdiEvent> Diagnoses(const std::vector<FdiEvent>& events) {
  std::vector<FdiEvent> out;
  for (const FdiEvent& e : events) {
    if (decision::IsDiagnosis(e.type)) out.push_back(e);
  }
  return out;
}

inline std::vector<FdiEvent> SystemAlarms(const std::vector<FdiEvent>& events) {
  std::vector<FdiEvent> out;
  for (const FdiEvent& e : events) {
    if (e.type == EventType::kAlarmRaised && e.level == EventLevel::kSystem) out.push_back(e);
  }
  return out;
}

inline std::string Describe(const std::vector<FdiEvent>& events) {
  std::string s;
  for (const FdiEvent& e : events) s += decision::ToJsonLine(e) + "\n";
  return s;
}

}  // namespace fdi::testing
