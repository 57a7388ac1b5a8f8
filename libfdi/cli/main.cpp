// fdi: offline tools of platoon-fdi (simulation, residual-generator design, diagnosis).
#include <CLI/CLI.hpp>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "platoon-fdi offline tools: simulate a platoon, design the residual-generator bank,\n"
      "diagnose a run and evaluate detectors over many seeds.\n"
      "Run 'fdi <command> --help' for a command's options."};
  app.require_subcommand(1);
  int exit_code = fdi::cli::kExitOk;
  fdi::cli::AddSimulateCommand(app, &exit_code);
  fdi::cli::AddDiagnoseCommand(app, &exit_code);
  fdi::cli::AddEvaluateCommand(app, &exit_code);
  fdi::cli::AddDesignCommand(app, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : fdi::cli::kExitBadInput;
  }
  return exit_code;
}
