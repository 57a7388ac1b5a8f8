#include "diagnosis_run.hpp"

#include "fdi/common/error.hpp"
#include "fdi/io/run_csv_reader.hpp"
#include "fdi/sim/platoon_simulator.hpp"

namespace fdi::cli {

DiagnosisResult RunDiagnosis(const DiagnosisSource& source, const FrameObserver& observer) {
  if (!source.scenario && !source.log) throw InvalidArgument("give --scenario or --log");
  DiagnosisResult result;
  pipeline::PipelineOptions options;
  options.detector = source.detector;
  std::optional<scenario::Scenario> sc;
  if (source.scenario) {
    scenario::ScenarioOverrides overrides;
    overrides.seed = source.seed;
    sc = scenario::LoadScenarioFile(*source.scenario, overrides);
    options = pipeline::OptionsFor(*sc, source.detector);
    result.name = sc->name;
  }
  std::vector<decision::FdiEvent>& events = result.events;
  pipeline::MonitorFrame frame;

  if (source.log) {
    io::RunCsvReader reader(*source.log);
    if (!reader.Next(&frame)) throw InputError(*source.log + ": the log has no rows");
    const int n = reader.vehicles();
    if (sc && sc->sim.platoon.vehicles() != n) {
      throw InvalidArgument(*source.log + " has " + std::to_string(n) + " vehicles, scenario " +
                            *source.scenario + " has " +
                            std::to_string(sc->sim.platoon.vehicles()));
    }
    if (!sc) options.platoon = model::PlatoonParams::Uniform(n);
    // The first two ticks give the period when no scenario does.
    pipeline::MonitorFrame second;
    const bool has_second = reader.Next(&second);
    if (!sc && has_second)
      options.period_s = (second.t_s - frame.t_s) / double(second.tick - frame.tick);
    result.name = *source.log;
    result.vehicles = n;
    pipeline::FdiPipeline fdi(options);
    fdi.Step(frame, &events);
    if (observer) observer(frame, fdi);
    if (has_second) {
      fdi.Step(second, &events);
      if (observer) observer(second, fdi);
      result.duration_s = second.t_s;
      while (reader.Next(&frame)) {
        fdi.Step(frame, &events);
        if (observer) observer(frame, fdi);
        result.duration_s = frame.t_s;
      }
    }
    if (sc) result.faults = sc->sim.faults;
    return result;
  }

  result.vehicles = sc->sim.platoon.vehicles();
  result.faults = sc->sim.faults;
  pipeline::FdiPipeline fdi(options);
  sim::PlatoonSimulator simulator(sc->sim);
  while (!simulator.done()) {
    pipeline::ToMonitorFrame(simulator.Step(), &frame);
    fdi.Step(frame, &events);
    if (observer) observer(frame, fdi);
    result.duration_s = frame.t_s;
  }
  return result;
}

}  // namespace fdi::cli
