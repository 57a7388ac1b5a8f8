// SavePipelineState and RestorePipelineState (the RSU handover) for platoons of 3 to 100
// vehicles, mid-run: after 20 s of the manoeuvres base (deploy/campaigns/bases/manoeuvres.yaml,
// its sinusoid under way), when every ring, filter and block history is filled. The restore goes
// into a pipeline built from the same options; it includes the copy that keeps a failed restore
// from changing the pipeline. Counter "bytes": the state's size.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "fdi/pipeline/pipeline_state.hpp"
#include "fdi/scenario/scenario.hpp"

namespace {

struct MidRun {
  fdi::pipeline::PipelineOptions options;
  std::unique_ptr<fdi::pipeline::FdiPipeline> pipeline;
  std::string state;
};

// The pipeline of `vehicles` after 20 s of the manoeuvres base, built once per size.
const MidRun& PipelineAfter20s(int vehicles) {
  static std::map<int, MidRun> cache;
  auto it = cache.find(vehicles);
  if (it != cache.end()) return it->second;
  fdi::scenario::ScenarioOverrides overrides;
  overrides.vehicles = vehicles;
  fdi::scenario::Scenario sc = fdi::scenario::LoadScenarioFile(
      std::string(FDI_SOURCE_DIR) + "/deploy/campaigns/bases/manoeuvres.yaml", overrides);
  sc.sim.duration_s = 20.0;
  MidRun run;
  run.options = fdi::pipeline::OptionsFor(sc);
  run.pipeline = std::make_unique<fdi::pipeline::FdiPipeline>(run.options);
  fdi::sim::PlatoonSimulator sim(sc.sim);
  fdi::pipeline::MonitorFrame frame;
  std::vector<fdi::decision::FdiEvent> events;
  while (!sim.done()) {
    fdi::pipeline::ToMonitorFrame(sim.Step(), &frame);
    run.pipeline->Step(frame, &events);
  }
  run.state = fdi::pipeline::SavePipelineState(*run.pipeline);
  return cache.emplace(vehicles, std::move(run)).first->second;
}

void BM_SavePipelineState(benchmark::State& state) {
  const MidRun& run = PipelineAfter20s(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    std::string bytes = fdi::pipeline::SavePipelineState(*run.pipeline);
    benchmark::DoNotOptimize(bytes.data());
  }
  state.counters["bytes"] = static_cast<double>(run.state.size());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(run.state.size()));
}

void BM_RestorePipelineState(benchmark::State& state) {
  const MidRun& run = PipelineAfter20s(static_cast<int>(state.range(0)));
  fdi::pipeline::FdiPipeline next_rsu(run.options);
  for (auto _ : state) {
    fdi::pipeline::RestorePipelineState(run.state, &next_rsu);
    benchmark::ClobberMemory();
  }
  state.counters["bytes"] = static_cast<double>(run.state.size());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(run.state.size()));
}

BENCHMARK(BM_SavePipelineState)->Arg(3)->Arg(5)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RestorePipelineState)
    ->Arg(3)
    ->Arg(5)
    ->Arg(10)
    ->Arg(100)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
