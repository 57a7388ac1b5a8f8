#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>

#include "fdi/common/exit_status.hpp"

namespace fdi::cli {

using fdi::kExitBadInput;
using fdi::kExitFailure;
using fdi::kExitOk;

/// Runs a subcommand's body (fdi::RunReportingErrors): the exit status goes to *exit_code,
/// an error to one line on stderr, "fdi <name>: <message>".
inline void RunGuarded(const char* name, int* exit_code, const std::function<int()>& body) {
  *exit_code = RunReportingErrors(
      body, [name](const std::string& m) { std::cerr << "fdi " << name << ": " << m << "\n"; });
}

/// Each Add*Command registers one subcommand on `app`. Its callback stores the subcommand's
/// exit status in `*exit_code`; it never lets an exception escape.
void AddSimulateCommand(CLI::App& app, int* exit_code);
void AddDesignCommand(CLI::App& app, int* exit_code);
void AddDiagnoseCommand(CLI::App& app, int* exit_code);
void AddEvaluateCommand(CLI::App& app, int* exit_code);

}  // namespace fdi::cli
