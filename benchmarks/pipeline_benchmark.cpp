// The whole FDI pipeline per tick (DESIGN §4–§6): the spacing bank step, its thresholds (the
// adaptive one, or the lag-compensated one, side by side), every vehicle's component residuals,
// flags and block CUSUMs, and the isolation. Frames come from a pre-recorded simulation so that
// only the pipeline is timed.
#include <benchmark/benchmark.h>

#include <string>

#include "fdi/pipeline/fdi_pipeline.hpp"

namespace {

void BM_FdiPipelineStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto detector = fdi::decision::kDetectorKinds[state.range(1)];
  state.SetLabel(std::string(fdi::decision::ToString(detector)));
  fdi::sim::SimulationConfig c;
  c.platoon = fdi::model::PlatoonParams::Uniform(n);
  c.duration_s = 20.0;
  fdi::sim::PlatoonSimulator sim(c);
  std::vector<fdi::pipeline::MonitorFrame> frames;
  while (!sim.done()) frames.push_back(fdi::pipeline::ToMonitorFrame(sim.Step()));
  fdi::pipeline::FdiPipeline fdi(fdi::pipeline::OptionsFor(c, {}, detector));
  std::vector<fdi::decision::FdiEvent> events;
  events.reserve(1024);
  size_t k = 0;
  for (auto _ : state) {
    fdi.Step(frames[k], &events);
    // Replay the 20 s in a loop; the pipeline runs on as if time went on.
    if (++k == frames.size()) {
      k = 0;
      state.PauseTiming();
      const double offset = frames.back().t_s + c.period_s;
      for (auto& f : frames) {
        f.t_s += offset;
        f.tick += static_cast<std::int64_t>(frames.size());
        for (auto& s : f.samples) s.t_s += offset;
      }
      events.clear();
      state.ResumeTiming();
    }
  }
  state.counters["ticks/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// {vehicles, index in kDetectorKinds}: the adaptive threshold (0) and the lag-compensated one.
static_assert(fdi::decision::kDetectorKinds[0] == fdi::decision::DetectorKind::kAdaptive &&
              fdi::decision::kDetectorKinds[4] == fdi::decision::DetectorKind::kLagCompensated);
BENCHMARK(BM_FdiPipelineStep)->ArgsProduct({{3, 10, 100}, {0, 4}})->Unit(benchmark::kMicrosecond);

}  // namespace
