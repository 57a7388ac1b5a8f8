// The command-line side of services/common's runtime: the options every service
// shares refuse bad values, LoadRun and CheckWallClockLength bound what a run may ask for.
#include "fdi/services/runtime.hpp"

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <limits>
#include <string>
#include <vector>

#include "fdi/common/error.hpp"
#include "fdi/services/dds_node.hpp"

namespace fdi::services {
namespace {

std::string PaperC() { return std::string(FDI_SOURCE_DIR) + "/deploy/scenarios/paper_c.yaml"; }

// The parse error of a command line with the common and run options ("" if it parses).
std::string ParseError(std::vector<std::string> args, RunSelection* run = nullptr,
                       std::string* level = nullptr) {
  CLI::App app;
  NodeConfig node;
  RunSelection own_run;
  std::string own_level = "info";
  AddCommonOptions(app, &node, level ? level : &own_level);
  AddRunOptions(app, run ? run : &own_run);
  args.insert(args.begin(), {"--scenario", PaperC()});
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(RuntimeOptions, LogLevelMustBeKnown) {
  std::string level;
  EXPECT_EQ(ParseError({"--log-level", "warn"}, nullptr, &level), "");
  EXPECT_EQ(level, "warn");
  const std::string why = ParseError({"--log-level", "bogus"});
  EXPECT_NE(why.find("--log-level"), std::string::npos) << why;
  EXPECT_NE(why.find("bogus"), std::string::npos) << why;
}

TEST(RuntimeOptions, SetupLoggingRefusesAnUnknownLevel) {
  // spdlog's from_str would take it as "off": no log at all.
  EXPECT_THROW(SetupLogging("runtime_test_bogus", "bogus"), InvalidArgument);
}

TEST(RuntimeOptions, SeedMustBeANonNegative64BitInteger) {
  RunSelection run;
  EXPECT_EQ(ParseError({"--seed", "18446744073709551615"}, &run), "");
  EXPECT_EQ(*run.seed, 18446744073709551615u);
  for (const char* bad : {"-1", "18446744073709551616", "1.5"}) {
    const std::string why = ParseError({"--seed", bad});
    EXPECT_NE(why.find("--seed"), std::string::npos) << bad << ": " << why;
  }
}

TEST(RuntimeOptions, DurationMustBeFinitePositiveSeconds) {
  for (const char* bad : {"nan", "inf", "0", "-3", "1e300"}) {
    const std::string why = ParseError({"--duration", bad});
    EXPECT_NE(why.find("--duration: must be a finite number"), std::string::npos)
        << bad << ": " << why;
  }
}

TEST(LoadRun, ALongDurationKeepsTheScenariosTicks) {
  RunSelection run;
  run.scenario = PaperC();
  run.duration_s = 1e9;  // 1e11 ticks of 0.01 s asked: the scenario's 10000 stay
  EXPECT_EQ(LoadRun(run).ticks, 10000);
  run.duration_s = 58.0;
  EXPECT_EQ(LoadRun(run).ticks, 5800);
  run.duration_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(LoadRun(run), InvalidArgument);
}

TEST(CheckWallClockLength, RefusesARunBeyondTheClock) {
  EXPECT_NO_THROW(CheckWallClockLength(10000, 0.01, 1.0));
  EXPECT_NO_THROW(CheckWallClockLength(1000000000, 1.0, 1.0));  // 1e9 s
  try {
    CheckWallClockLength(1000000000, 1.0, 0.5);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("--time-scale 0.5: the run would last 2e+09 s"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace fdi::services
