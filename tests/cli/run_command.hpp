#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace fdi::testing {

struct CommandResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs `command` through the shell and captures its output (stdout, and stderr unless
/// `merge_stderr` is false) and exit status.
inline CommandResult RunCommand(const std::string& command, bool merge_stderr = true) {
  CommandResult r;
  FILE* pipe = popen((command + (merge_stderr ? " 2>&1" : " 2>/dev/null")).c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// A path in the test's temporary folder, named after the running test.
inline std::string Temp(const std::string& name) {
  return ::testing::TempDir() + "/" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + name;
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::string FdiBinary() { return std::string(FDI_BINARY_DIR) + "/bin/fdi"; }
inline std::string ScenarioPath(const std::string& name) {
  return std::string(FDI_SOURCE_DIR) + "/deploy/scenarios/" + name + ".yaml";
}

}  // namespace fdi::testing
