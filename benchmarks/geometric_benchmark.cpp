// System-level residual bank: synthesis of the whole follower bank and one run-time step of it,
// for n = 3, 10, 30, 100 vehicles (DESIGN §4, docs/PERFORMANCE.md).
#include <benchmark/benchmark.h>

#include "fdi/geometric/monitor_bank.hpp"
#include "fdi/geometric/residual_generator.hpp"
#include "fdi/model/monitor_model.hpp"

namespace {

fdi::model::MonitorModel Model(int n) {
  fdi::model::PlatoonParams p = fdi::model::PlatoonParams::Uniform(n);
  for (int i = 0; i < n; ++i) p.gains[i] = 0.5 + 0.01 * i;  // unequal gains
  return fdi::model::BuildMonitorModel(p);
}

// Discrete design (T = 0.01 s, λ = −2) of all n − 1 follower channels, ZOH included.
void BM_BankSynthesis(benchmark::State& state) {
  const fdi::model::MonitorModel m = Model(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    fdi::geometric::ResidualBankDesign d = fdi::geometric::DesignMonitorBank(m);
    benchmark::DoNotOptimize(d.channels.data());
  }
  state.counters["channels"] = static_cast<double>(state.range(0) - 1);
}

// One step of every residual of the bank (z, O, e → r).
void BM_BankStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const fdi::model::MonitorModel m = Model(n);
  fdi::geometric::ResidualBank bank(fdi::geometric::DesignMonitorBank(m));
  const Eigen::VectorXd z = Eigen::VectorXd::Constant(n - 1, 0.5);
  const Eigen::VectorXd O = Eigen::VectorXd::Constant(n, 0.01);
  const Eigen::VectorXd e = m.Exogenous(0.2, 0.5);
  Eigen::VectorXd r(bank.channels());
  for (auto _ : state) {
    bank.Step(z, O, e, r);
    benchmark::DoNotOptimize(r.data());
    benchmark::ClobberMemory();
  }
}

}  // namespace

BENCHMARK(BM_BankSynthesis)->Arg(3)->Arg(10)->Arg(30)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BankStep)->Arg(3)->Arg(10)->Arg(30)->Arg(100)->Unit(benchmark::kMicrosecond);
