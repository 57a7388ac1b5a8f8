// netlab_medium: the shared medium's numbers for deploy/netlab.sh medium and
// deploy/run.sh --lab --medium (deploy/tools/medium_airtime.hpp).
//   netlab_medium preset NAME                      "RATE_KBIT OVERHEAD_BYTES"
//   netlab_medium check --scenario FILE [--time-scale X] (--preset NAME | --rate KBIT
//                 [--overhead BYTES])              the platoon's airtime against the medium
// Exit status: 0 (check: it fits), 3 it does not fit, 2 bad input.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <optional>
#include <string>

#include "fdi/cli/option_checks.hpp"
#include "fdi/common/exit_status.hpp"
#include "fdi/scenario/scenario.hpp"
#include "medium_airtime.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "netlab_medium: the lab's shared radio medium: its presets, and whether a platoon fits it"};
  app.require_subcommand(1);
  std::string preset_name;
  CLI::App* preset = app.add_subcommand("preset", "print a preset's RATE_KBIT OVERHEAD_BYTES");
  preset->add_option("NAME", preset_name, "802.15.4 or 802.11p")->required();
  CLI::App* check = app.add_subcommand("check", "the platoon's airtime against the medium");
  std::string scenario;
  double time_scale = 1.0;
  std::optional<std::string> check_preset;
  std::optional<double> rate;
  double overhead = 0.0;
  check->add_option("--scenario", scenario, "the scenario (its vehicles and period)")->required();
  check->add_option("--time-scale", time_scale, "simulated seconds per wall second (default 1)")
      ->check(fdi::cli::PositiveFinite());
  check->add_option("--preset", check_preset, "802.15.4 or 802.11p");
  check->add_option("--rate", rate, "the medium's rate [kbit/s]")
      ->check(fdi::cli::FiniteRange(1.0, 1e7));
  check
      ->add_option("--overhead", overhead,
                   "bytes of airtime a frame costs beside its own (default 0)")
      ->check(fdi::cli::FiniteRange(0.0, 1e4));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? fdi::kExitOk : fdi::kExitBadInput;
  }
  return fdi::RunReportingErrors(
      [&] {
        if (*preset) {
          const fdi::lab::Medium m = fdi::lab::MediumPreset(preset_name);
          std::printf("%.0f %.0f\n", m.rate_kbit_s, m.overhead_bytes);
          return fdi::kExitOk;
        }
        if (check_preset.has_value() == rate.has_value()) {
          throw fdi::InvalidArgument("give --preset NAME or --rate KBIT [--overhead BYTES]");
        }
        fdi::lab::Medium m;
        if (check_preset) {
          m = fdi::lab::MediumPreset(*check_preset);
        } else {
          m.rate_kbit_s = *rate;
          m.overhead_bytes = overhead;
        }
        const fdi::scenario::Scenario sc = fdi::scenario::LoadScenarioFile(scenario);
        const int n = sc.sim.platoon.vehicles();
        const fdi::lab::AirtimeNeed need = fdi::lab::Need(m, n, sc.sim.period_s, time_scale);
        std::printf("%s\n", fdi::lab::Describe(m, need, n, sc.sim.period_s, time_scale).c_str());
        return need.fits ? fdi::kExitOk : 3;
      },
      [](const std::string& msg) { std::fprintf(stderr, "netlab_medium: %s\n", msg.c_str()); });
}
