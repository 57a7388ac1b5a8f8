#pragma once

#include <exception>
#include <functional>
#include <string>

#include "fdi/common/error.hpp"

namespace fdi {

/// The exit statuses of every program of the project (the fdi tool and the services):
/// 0 success, 1 runtime failure, 2 bad input (usage, a scenario, a log, a file given).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

/// Runs a program's (or subcommand's) body and turns what escapes it into its exit status:
/// fdi::InvalidArgument (bad input: scenario errors, InputError, FieldError) → kExitBadInput,
/// any other std::exception → kExitFailure. `report` gets the exception's message, once.
inline int RunReportingErrors(const std::function<int()>& body,
                              const std::function<void(const std::string&)>& report) {
  try {
    return body();
  } catch (const InvalidArgument& e) {
    report(e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    report(e.what());
    return kExitFailure;
  }
}

}  // namespace fdi
