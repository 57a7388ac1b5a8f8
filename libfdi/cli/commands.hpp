#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>

#include "fdi/common/error.hpp"

namespace fdi::cli {

/// Exit status of a subcommand: 0 success, 1 runtime failure, 2 bad input (usage, config).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

/// Runs a subcommand's body and turns what it throws into the exit status and one line on
/// stderr ("fdi <name>: <message>"): fdi::InvalidArgument (bad input, scenario errors) gives
/// kExitBadInput, any other std::exception kExitFailure.
inline void RunGuarded(const char* name, int* exit_code, const std::function<int()>& body) {
  try {
    *exit_code = body();
  } catch (const InvalidArgument& e) {
    std::cerr << "fdi " << name << ": " << e.what() << "\n";
    *exit_code = kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "fdi " << name << ": " << e.what() << "\n";
    *exit_code = kExitFailure;
  }
}

/// Each Add*Command registers one subcommand on `app`. Its callback stores the subcommand's
/// exit status in `*exit_code`; it never lets an exception escape.
void AddSimulateCommand(CLI::App& app, int* exit_code);
void AddDesignCommand(CLI::App& app, int* exit_code);
void AddDiagnoseCommand(CLI::App& app, int* exit_code);
void AddEvaluateCommand(CLI::App& app, int* exit_code);

}  // namespace fdi::cli
