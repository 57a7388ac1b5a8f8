// fdi simulate: runs a scenario's platoon simulation and writes the recorded-log CSV.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <set>
#include <string>

#include "commands.hpp"
#include "fdi/cli/option_checks.hpp"
#include "fdi/io/run_csv_writer.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/sim/platoon_simulator.hpp"

namespace fdi::cli {
namespace {

struct SimulateOptions {
  std::string scenario;
  std::string out;
  std::optional<std::uint64_t> seed;
  std::optional<int> vehicles;
};

void PrintSpacingRow(const std::string& label, const std::vector<double>& gaps, double d_star) {
  std::printf("  %-22s d*=%.3f", label.c_str(), d_star);
  for (size_t j = 0; j < gaps.size(); ++j) std::printf("  d%zu=%.4f", j, gaps[j]);
  std::printf("\n");
}

int RunSimulate(const SimulateOptions& o) {
  scenario::ScenarioOverrides overrides;
  overrides.seed = o.seed;
  overrides.vehicles = o.vehicles;
  const scenario::Scenario sc = scenario::LoadScenarioFile(o.scenario, overrides);
  const sim::SimulationConfig& cfg = sc.sim;
  std::printf("scenario %s (%s): %d vehicles, %.6g s at T = %.6g s, seed %llu\n", sc.name.c_str(),
              o.scenario.c_str(), cfg.platoon.vehicles(), cfg.duration_s, cfg.period_s,
              static_cast<unsigned long long>(cfg.seed));
  if (cfg.faults.empty()) std::printf("faults: none\n");
  for (const sim::FaultSpec& f : cfg.faults) std::printf("fault: %s\n", Describe(f).c_str());

  // Snapshots of the true spacings just before each fault onset and at the end.
  std::set<std::int64_t> snapshot_ticks;
  for (const sim::FaultSpec& f : cfg.faults) {
    const auto k = static_cast<std::int64_t>(std::llround(f.start_s / cfg.period_s)) - 1;
    if (k >= 0 && k < cfg.ticks()) snapshot_ticks.insert(k);
  }

  io::RunCsvWriter writer(o.out);
  sim::PlatoonSimulator simulator(cfg);
  const bool show_progress = isatty(STDERR_FILENO) != 0;
  const std::int64_t total = cfg.ticks();
  int last_percent = -1;
  std::printf("true spacings [m]:\n");
  sim::Frame last;
  while (!simulator.done()) {
    const sim::Frame& frame = simulator.Step();
    writer.Write(frame);
    if (snapshot_ticks.count(frame.tick)) {
      char label[64];
      std::snprintf(label, sizeof label, "t=%.2f s (pre-fault)", frame.t_s);
      PrintSpacingRow(label, frame.true_gap_m, frame.desired_gap_m);
    }
    if (show_progress) {
      const int percent = static_cast<int>(100 * (frame.tick + 1) / total);
      if (percent != last_percent) {
        std::fprintf(stderr, "\rsimulating: %3d%%", percent);
        last_percent = percent;
      }
    }
    if (simulator.done()) last = frame;
  }
  if (show_progress) std::fprintf(stderr, "\n");
  writer.Close();
  char label[64];
  std::snprintf(label, sizeof label, "t=%.2f s (final)", last.t_s);
  PrintSpacingRow(label, last.true_gap_m, last.desired_gap_m);
  double v_min = last.truth.front().speed_m_s, v_max = v_min;
  for (const sim::VehicleTruth& t : last.truth) {
    v_min = std::min(v_min, t.speed_m_s);
    v_max = std::max(v_max, t.speed_m_s);
  }
  std::printf("final speeds [m/s]: %.4f .. %.4f (v_ref %.4f)\n", v_min, v_max, last.v_ref_m_s);
  std::printf("wrote %s (%lld rows)\n", o.out.c_str(), static_cast<long long>(writer.rows()));
  return kExitOk;
}

}  // namespace

void AddSimulateCommand(CLI::App& app, int* exit_code) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Simulate a scenario's platoon and write one CSV row per tick and vehicle (the "
      "recorded-log format). Prints the faults applied and the spacings before each fault "
      "and at the end.");
  cmd->add_option("--scenario", options->scenario, "Scenario YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", options->out, "CSV file to write")->required();
  cmd->add_option("--seed", options->seed, "Override the scenario's noise seed (0 .. 2^64 - 1)")
      ->check(SeedValue());
  cmd->add_option("--vehicles", options->vehicles,
                  "Override the number of vehicles (per-vehicle lists must then match)")
      ->check(CLI::Range(2, 10000));
  cmd->callback([options, exit_code] {
    RunGuarded("simulate", exit_code, [&] { return RunSimulate(*options); });
  });
}

}  // namespace fdi::cli
