// Simulated platoon steps per second (one step = every vehicle sensed, controlled and advanced
// over T = 0.01 s with ten 1 ms substeps, plus the roadside sensor).
#include <benchmark/benchmark.h>

#include "fdi/sim/platoon_simulator.hpp"

namespace {

void BM_PlatoonSimulatorStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  fdi::sim::SimulationConfig c;
  c.platoon = fdi::model::PlatoonParams::Uniform(n);
  c.duration_s = 1e6;  // never done within the benchmark
  c.road = {fdi::sim::RoadArc{0.0, 1e6, 0.05}};
  fdi::sim::PlatoonSimulator sim(c);
  for (auto _ : state) {
    const fdi::sim::Frame& f = sim.Step();
    benchmark::DoNotOptimize(f.true_gap_m.data());
  }
  state.counters["steps/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["vehicle_steps/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * n, benchmark::Counter::kIsRate);
}

BENCHMARK(BM_PlatoonSimulatorStep)->Arg(3)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);

}  // namespace
