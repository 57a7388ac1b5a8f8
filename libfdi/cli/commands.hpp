#pragma once

#include <CLI/CLI.hpp>

namespace fdi::cli {

/// Exit status of a subcommand: 0 success, 1 runtime failure, 2 bad input (usage, config).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

/// Each Add*Command registers one subcommand on `app`. Its callback stores the subcommand's
/// exit status in `*exit_code`; it never lets an exception escape.
void AddSimulateCommand(CLI::App& app, int* exit_code);
void AddDesignCommand(CLI::App& app, int* exit_code);
void AddDiagnoseCommand(CLI::App& app, int* exit_code);
void AddEvaluateCommand(CLI::App& app, int* exit_code);

}  // namespace fdi::cli
