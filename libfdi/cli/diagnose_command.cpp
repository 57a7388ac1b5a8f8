// fdi diagnose: runs the two-level FDI over a simulated scenario or a recorded log.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "diagnosis_run.hpp"
#include "event_format.hpp"
#include "fdi/cli/option_checks.hpp"
#include "fdi/common/error.hpp"
#include "fdi/decision/residual_evaluator.hpp"
#include "plot_writer.hpp"

namespace fdi::cli {
namespace {

struct DiagnoseOptions {
  DiagnosisSource source;
  std::string detector = "adaptive";
  std::string events_path;
  std::string plots_dir;
  bool quiet = false;
};

int RunDiagnose(DiagnoseOptions& o) {
  const auto kind = decision::ParseDetectorKind(o.detector);
  if (!kind) throw InvalidArgument("unknown detector '" + o.detector + "'");
  o.source.detector = *kind;
  std::unique_ptr<std::ofstream> events_file;
  if (!o.events_path.empty()) {
    events_file = std::make_unique<std::ofstream>(o.events_path);
    if (!*events_file) throw std::runtime_error("cannot write " + o.events_path);
  }
  std::unique_ptr<PlotWriter> plots;
  if (!o.plots_dir.empty()) plots = std::make_unique<PlotWriter>(o.plots_dir);
  FrameObserver observer;
  if (plots) {
    observer = [&](const pipeline::MonitorFrame& f, const pipeline::FdiPipeline& p) {
      plots->Record(f, p);
    };
  }
  const DiagnosisResult result = RunDiagnosis(o.source, observer);

  std::printf("diagnosing %s: %d vehicles, %.6g s, detector %s\n", result.name.c_str(),
              result.vehicles, result.duration_s, o.detector.c_str());
  for (const sim::FaultSpec& f : result.faults) std::printf("injected: %s\n", Describe(f).c_str());
  int diagnoses = 0;
  for (const decision::FdiEvent& e : result.events) {
    if (events_file) *events_file << decision::ToJsonLine(e) << "\n";
    if (decision::IsDiagnosis(e.type)) ++diagnoses;
    if (!o.quiet || decision::IsDiagnosis(e.type)) std::printf("%s\n", FormatEvent(e).c_str());
  }
  std::printf("%zu events, %d diagnoses\n", result.events.size(), diagnoses);
  if (events_file) {
    events_file->close();
    if (!*events_file) throw std::runtime_error("writing " + o.events_path + " failed");
    std::printf("wrote %s\n", o.events_path.c_str());
  }
  if (plots) {
    for (const std::string& png : plots->Write()) std::printf("wrote %s\n", png.c_str());
  }
  return kExitOk;
}

}  // namespace

void AddDiagnoseCommand(CLI::App& app, int* exit_code) {
  auto o = std::make_shared<DiagnoseOptions>();
  CLI::App* cmd = app.add_subcommand(
      "diagnose",
      "Run the two-level FDI (spacing residual bank, component residuals, isolation) over a "
      "simulated scenario or a recorded log, and print what it detected and diagnosed.");
  auto* scenario =
      cmd->add_option("--scenario", o->source.scenario,
                      "Scenario YAML to simulate; with --log, only its parameters are used")
          ->check(CLI::ExistingFile);
  auto* log =
      cmd->add_option("--log", o->source.log,
                      "Replay this recorded CSV (fdi simulate format) instead of simulating; "
                      "without --scenario the DESIGN §7 parameters are used")
          ->check(CLI::ExistingFile);
  (void)scenario;
  (void)log;
  cmd->add_option("--seed", o->source.seed, "Override the scenario's noise seed (0 .. 2^64 - 1)")
      ->check(SeedValue());
  cmd->add_option("--detector", o->detector, "Residual evaluation of the spacing bank")
      ->check(CLI::IsMember(decision::DetectorNames()))
      ->capture_default_str();
  cmd->add_option("--events", o->events_path, "Write every event as a JSON line to this file");
  cmd->add_option("--plots", o->plots_dir,
                  "Write PNG plots (spacings, r_j with ±TA_j, component residual ratios) here");
  cmd->add_flag("--quiet", o->quiet, "Print only the diagnoses and the summary");
  cmd->callback([o, exit_code] {
    RunGuarded("diagnose", exit_code, [&] {
      if (!o->source.scenario && !o->source.log) {
        throw InvalidArgument("give --scenario FILE or --log run.csv");
      }
      return RunDiagnose(*o);
    });
  });
}

}  // namespace fdi::cli
