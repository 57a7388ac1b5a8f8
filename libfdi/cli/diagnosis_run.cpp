#include "diagnosis_run.hpp"

#include <cmath>
#include <cstdio>

#include "fdi/common/error.hpp"
#include "fdi/io/run_csv_reader.hpp"
#include "fdi/sim/platoon_simulator.hpp"
#include "fdi/sim/simulation_config.hpp"

namespace fdi::cli {

namespace {

std::string Number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

// The period of a log without a scenario, from its first two ticks: within the scenarios'
// bounds (SimulationConfig), or the log is refused.
double PeriodOfFirstTicks(const std::string& path, const pipeline::MonitorFrame& first,
                          const pipeline::MonitorFrame& second) {
  const double period_s = (second.t_s - first.t_s) / static_cast<double>(second.tick - first.tick);
  if (!(period_s >= sim::SimulationConfig::kMinPeriodS &&
        period_s <= sim::SimulationConfig::kMaxPeriodS)) {
    throw InputError(path + ": its first two ticks (" + std::to_string(first.tick) + " at " +
                     Number(first.t_s) + " s, " + std::to_string(second.tick) + " at " +
                     Number(second.t_s) + " s) give a period of " + Number(period_s) +
                     " s, outside [" + Number(sim::SimulationConfig::kMinPeriodS) + ", " +
                     Number(sim::SimulationConfig::kMaxPeriodS) + "] s");
  }
  return period_s;
}

// Every row's time is its tick × the period, within half a period: a log whose times drift from
// its ticks (another period than the scenario's, a hand-edited or spliced file) would be
// diagnosed on a wrong clock (the observers' discrete-time matrices are of one period).
void CheckFrameTime(const std::string& path, const pipeline::MonitorFrame& f, double period_s,
                    const char* period_from) {
  const double expected_s = static_cast<double>(f.tick) * period_s;
  if (!(std::fabs(f.t_s - expected_s) <= 0.5 * period_s)) {
    throw InputError(path + ": tick " + std::to_string(f.tick) + " is at t_s " + Number(f.t_s) +
                     " s, but the period " + Number(period_s) + " s (" + period_from +
                     ") puts it at " + Number(expected_s) + " s");
  }
}

}  // namespace

DiagnosisResult RunDiagnosis(const DiagnosisSource& source, const FrameObserver& observer) {
  if (!source.scenario && !source.log) throw InvalidArgument("give --scenario or --log");
  DiagnosisResult result;
  pipeline::PipelineOptions options;
  options.detector = source.detector;
  std::optional<scenario::Scenario> sc;
  if (source.scenario) {
    scenario::ScenarioOverrides overrides;
    overrides.seed = source.seed;
    overrides.vehicles = source.vehicles;
    sc = scenario::LoadScenarioFile(*source.scenario, overrides);
    if (source.duration_s) sc->sim.duration_s = *source.duration_s;
    if (source.faults) sc->sim.faults = *source.faults;
    model::SpreadGains(source.gain_spread, sc->sim.seed, &sc->sim.platoon);  // 0: unchanged
    options = pipeline::OptionsFor(*sc, source.detector);
    options.threshold_scale = source.threshold_scale;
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
    if (!sc && has_second) options.period_s = PeriodOfFirstTicks(*source.log, frame, second);
    const char* period_from = sc ? "of the scenario" : "of the log's first two ticks";
    const auto checked = [&](const pipeline::MonitorFrame& f) -> const pipeline::MonitorFrame& {
      CheckFrameTime(*source.log, f, options.period_s, period_from);
      return f;
    };
    result.name = *source.log;
    result.vehicles = n;
    pipeline::FdiPipeline fdi(options);
    fdi.Step(checked(frame), &events);
    if (observer) observer(frame, fdi);
    if (has_second) {
      fdi.Step(checked(second), &events);
      if (observer) observer(second, fdi);
      result.duration_s = second.t_s;
      while (reader.Next(&frame)) {
        fdi.Step(checked(frame), &events);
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
