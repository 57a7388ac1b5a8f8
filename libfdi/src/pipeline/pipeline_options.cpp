#include "fdi/pipeline/pipeline_options.hpp"

#include <algorithm>

namespace fdi::pipeline {

PipelineOptions OptionsFor(const sim::SimulationConfig& sim, const scenario::FdiParams& fdi,
                           decision::DetectorKind detector) {
  PipelineOptions o;
  o.platoon = sim.platoon;
  o.period_s = sim.period_s;
  o.fdi = fdi;
  o.detector = detector;
  o.gps_rate_hz = sim.noise.gps_rate_hz;
  return o;
}

PipelineOptions OptionsFor(const scenario::Scenario& s, decision::DetectorKind detector) {
  return OptionsFor(s.sim, s.fdi, detector);
}

double ComponentResponseBound(const PipelineOptions& o) {
  const double filtered = o.fdi.component_filter_s + o.component_confirm_s;
  const double gps = o.fdi.gps_filter_s + o.component_confirm_s + 1.0 / o.gps_rate_hz;
  return std::max(filtered, gps);
}

}  // namespace fdi::pipeline
