// `fdi diagnose` and `fdi evaluate` as a user runs them.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fdi/decision/residual_evaluator.hpp"
#include "run_command.hpp"

namespace fdi::testing {
namespace {

TEST(DiagnoseCommand, ScenarioCPrintsBothDiagnosesAndWritesEventsAndPlots) {
  const std::string events = Temp("events.jsonl"), plots = Temp("plots");
  const CommandResult r =
      RunCommand(FdiBinary() + " diagnose --scenario " + ScenarioPath("paper_c") + " --events " +
                 events + " --plots " + plots);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("vehicle 1 ir_front"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("vehicle 2 encoder_right"), std::string::npos) << r.output;
  std::ifstream in(events);
  std::string line;
  int diagnoses = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    for (const char* key : {"t_s", "event", "level"}) EXPECT_TRUE(j.contains(key)) << line;
    if (j["event"] == "diagnosis") {
      ++diagnoses;
      EXPECT_TRUE(j.contains("vehicle") && j.contains("component")) << line;
    }
    if (j["event"] == "alarm_raised" && j["level"] == "system") {
      EXPECT_TRUE(j.contains("residual") && j.contains("spacing") && j.contains("value") &&
                  j.contains("threshold"))
          << line;
    }
  }
  EXPECT_EQ(diagnoses, 2);
  for (const char* png : {"spacings.png", "residuals.png", "components_vehicle2.png"}) {
    const std::string bytes = ReadFile(plots + "/" + png);
    ASSERT_GT(bytes.size(), 1000u) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
  }
}

// The recorded log of `fdi simulate`, replayed, gives the events of running the scenario.
TEST(DiagnoseCommand, ReplayingTheSimulateLogGivesTheSameEvents) {
  const std::string csv = Temp("run.csv"), live = Temp("live.jsonl"), replay = Temp("replay.jsonl");
  ASSERT_EQ(
      RunCommand(FdiBinary() + " simulate --scenario " + ScenarioPath("paper_c") + " --out " + csv)
          .exit_code,
      0);
  ASSERT_EQ(RunCommand(FdiBinary() + " diagnose --scenario " + ScenarioPath("paper_c") +
                       " --events " + live)
                .exit_code,
            0);
  const CommandResult r = RunCommand(FdiBinary() + " diagnose --log " + csv + " --scenario " +
                                     ScenarioPath("paper_c") + " --events " + replay);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(ReadFile(live).empty());
  EXPECT_EQ(ReadFile(replay), ReadFile(live));
  // Without a scenario the DESIGN §7 parameters (which paper_c uses) give the same result.
  const std::string bare = Temp("bare.jsonl");
  ASSERT_EQ(RunCommand(FdiBinary() + " diagnose --log " + csv + " --events " + bare).exit_code, 0);
  EXPECT_EQ(ReadFile(bare), ReadFile(live));
}

TEST(DiagnoseCommand, BadInputExitsWithStatus2) {
  EXPECT_EQ(RunCommand(FdiBinary() + " diagnose").exit_code, 2);
  EXPECT_EQ(RunCommand(FdiBinary() + " diagnose --scenario " + ScenarioPath("paper_a") +
                       " --detector bayes")
                .exit_code,
            2);
  const std::string bad = Temp("bad.csv");
  std::ofstream(bad) << "tick,t_s,vehicle\n0,0,0\n";
  const CommandResult r = RunCommand(FdiBinary() + " diagnose --log " + bad);
  EXPECT_EQ(r.exit_code, 2) << "a malformed log is bad input";
  EXPECT_NE(r.output.find("no column 'ir_front_m'"), std::string::npos) << r.output;
}

// A copy of the recorded log `from` with each row's t_s replaced by retime(tick, t_s).
void Retimed(const std::string& from, const std::string& to,
             const std::function<double(long, double)>& retime) {
  std::ifstream in(from);
  std::ofstream out(to);
  std::string line;
  std::getline(in, line);
  out << line << "\n";  // the header
  while (std::getline(in, line)) {
    const auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
    const long tick = std::stol(line.substr(0, c1));
    const double t = std::stod(line.substr(c1 + 1, c2 - c1 - 1));
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", retime(tick, t));
    out << line.substr(0, c1 + 1) << buf << line.substr(c2) << "\n";
  }
}

// The period of a log is one for all its rows: from the scenario, else from its first two
// ticks (which must give a period the scenarios allow). A row off that clock is refused, named.
TEST(DiagnoseCommand, ALogWhoseTimesLeaveItsPeriodIsRefusedNamingTheTick) {
  const std::string csv = Temp("run.csv");
  ASSERT_EQ(
      RunCommand(FdiBinary() + " simulate --scenario " + ScenarioPath("paper_a") + " --out " + csv)
          .exit_code,
      0);
  const std::string shifted = Temp("shifted.csv");
  Retimed(csv, shifted, [](long tick, double t) { return tick == 500 ? t + 0.05 : t; });
  CommandResult r = RunCommand(FdiBinary() + " diagnose --log " + shifted);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("tick 500 is at t_s 5.05 s, but the period 0.01 s (of the log's first "
                          "two ticks) puts it at 5 s"),
            std::string::npos)
      << r.output;

  const std::string slow = Temp("slow.csv");  // a log of period 0.02 s
  Retimed(csv, slow, [](long, double t) { return 2 * t; });
  r = RunCommand(FdiBinary() + " diagnose --log " + slow + " --scenario " +
                 ScenarioPath("paper_a"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("tick 1 is at t_s 0.02 s, but the period 0.01 s (of the scenario)"),
            std::string::npos)
      << r.output;

  const std::string absurd = Temp("absurd.csv");  // 5 s per tick
  Retimed(csv, absurd, [](long tick, double) { return 5.0 * static_cast<double>(tick); });
  r = RunCommand(FdiBinary() + " diagnose --log " + absurd);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("give a period of 5 s, outside [0.0001, 1] s"), std::string::npos)
      << r.output;
}

TEST(EvaluateCommand, JsonHasTheMetricsOfEveryDetector) {
  const CommandResult r =
      RunCommand(FdiBinary() + " evaluate --scenario " + ScenarioPath("paper_b") +
                     " --seeds 3 --detector all --json",
                 /*merge_stderr=*/false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["results"].size(), std::size(decision::kDetectorKinds));
  for (const auto& m : j["results"]) {
    EXPECT_EQ(m["seeds"], 3);
    EXPECT_EQ(m["faults"], 3);
    EXPECT_EQ(m["missed_detections"], 0);
    EXPECT_DOUBLE_EQ(m["isolation_accuracy"].get<double>(), 1.0);
    EXPECT_EQ(m["confusion"]["vehicle 1 ir_front"]["vehicle 1 ir_front"], 3);
  }
  EXPECT_EQ(
      RunCommand(FdiBinary() + " evaluate --scenario " + ScenarioPath("paper_b") + " --seeds 0")
          .exit_code,
      2);
}

}  // namespace
}  // namespace fdi::testing
