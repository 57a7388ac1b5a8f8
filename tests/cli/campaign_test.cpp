// `fdi evaluate --campaign` as a user runs it, on a tiny grid: the rows written (one
// per run, deterministic whatever the number of jobs), a resumed campaign running only what it
// lacks (a row cut short included), the summary recomputed here from the rows equal to the
// printed one, what the theory promises of the runs (a fault-free platoon raises nothing, a
// large front-IR bias is isolated to its vehicle and component), and bad campaign files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "run_command.hpp"

namespace fdi::testing {
namespace {

void WriteFile(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) out.push_back(line);
  return out;
}

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// The rows of a CSV as column → value maps, without wall_s (the only field that may differ
// between two runs of one campaign).
std::vector<std::map<std::string, std::string>> Rows(const std::string& csv) {
  const std::vector<std::string> lines = Lines(ReadFile(csv));
  std::vector<std::map<std::string, std::string>> rows;
  if (lines.empty()) return rows;
  const std::vector<std::string> header = Fields(lines[0]);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = Fields(lines[i]);
    EXPECT_EQ(f.size(), header.size()) << lines[i];
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < header.size() && k < f.size(); ++k) {
      if (header[k] != "wall_s") row[header[k]] = f[k];
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

// A 3-vehicle platoon at cruise, 20 s, and a campaign of 2 fault classes × 2 seeds: 4 runs.
class CampaignTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario_ = Temp("base.yaml");
    WriteFile(scenario_,
              "name: tiny\nduration_s: 20\nperiod_s: 0.01\nseed: 1\nplatoon: {vehicles: 3}\n");
    campaign_ = Temp("campaign.yaml");
    rows_ = Temp("rows.csv");
    std::remove(rows_.c_str());
    WriteFile(campaign_, "name: tiny_grid\nscenarios: [" + scenario_ +
                             "]\nseeds: 2\nhorizon_s: 8\nfaults:\n  - none\n"
                             "  - {component: ir_front, kind: bias, magnitude: -0.08, vehicle: 1, "
                             "start_s: 10}\n");
  }
  // One run at a time unless a test asks for more: the suite's real-time integration tests run
  // beside the unit tests, and a campaign takes every core by default.
  CommandResult Evaluate(const std::string& extra) const {
    return RunCommand(FdiBinary() + " evaluate --campaign " + campaign_ + " --rows " + rows_ +
                          " --json " +
                          (extra.find("--jobs") == std::string::npos ? "--jobs 1 " : "") + extra,
                      /*merge_stderr=*/false);
  }
  std::string scenario_, campaign_, rows_;
};

TEST_F(CampaignTest, RowsAreWrittenOncePerRunAndAResumeRunsOnlyWhatIsMissing) {
  CommandResult r = Evaluate("--jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["runs"], 4);
  EXPECT_EQ(j["ran"], 4);
  EXPECT_EQ(j["rows"], 4);
  const auto first = Rows(rows_);
  ASSERT_EQ(first.size(), 4u);
  std::map<std::string, int> keys;
  for (const auto& row : first) ++keys[row.at("key")];
  EXPECT_EQ(keys.size(), 4u) << "one row per run";

  // Everything done: nothing runs again, the file stays as it is.
  const std::string before = ReadFile(rows_);
  r = Evaluate("--jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(r.output)["ran"], 0);
  EXPECT_EQ(ReadFile(rows_), before);

  // An interruption: the last row lost, the one before cut short. Both runs again, no more.
  std::vector<std::string> lines = Lines(before);
  ASSERT_EQ(lines.size(), 5u);
  WriteFile(rows_, lines[0] + "\n" + lines[1] + "\n" + lines[2] + "\n" + lines[3].substr(0, 20));
  r = Evaluate("--jobs 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(r.output)["ran"], 2);
  auto resumed = Rows(rows_);
  ASSERT_EQ(resumed.size(), 4u) << ReadFile(rows_);
  // The same results whatever the order and the number of jobs (deterministic runs).
  auto by_key = [](std::vector<std::map<std::string, std::string>> rows) {
    std::map<std::string, std::map<std::string, std::string>> m;
    for (auto& row : rows) m[row.at("key")] = row;
    return m;
  };
  EXPECT_EQ(by_key(resumed), by_key(first));
}

TEST_F(CampaignTest, TheSummaryIsWhatTheRowsSayAndWhatTheTheoryPromises) {
  const CommandResult r = Evaluate("");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  const auto rows = Rows(rows_);
  ASSERT_EQ(rows.size(), 4u);
  // Recomputed here from the rows.
  int faulty = 0, missed = 0, correct = 0, false_alarms = 0;
  double fault_free_s = 0;
  std::vector<double> delays;
  for (const auto& row : rows) {
    false_alarms += std::stoi(row.at("false_alarms"));
    fault_free_s += std::stod(row.at("fault_free_s"));
    if (row.at("component") == "none") {
      EXPECT_EQ(row.at("outcome"), "fault_free");
      EXPECT_EQ(row.at("false_alarms"), "0") << "a fault-free platoon at cruise raises nothing";
      continue;
    }
    ++faulty;
    if (row.at("detected") == "0") ++missed;
    if (row.at("outcome") == "correct") {
      ++correct;
      delays.push_back(std::stod(row.at("isolation_delay_s")));
    }
    // An 8 cm bias of vehicle 1's front range finder: seen and blamed on it (paper C's first
    // fault, DESIGN §7).
    EXPECT_EQ(row.at("outcome"), "correct") << row.at("key");
    EXPECT_EQ(row.at("diagnosed_vehicle"), "1");
    EXPECT_EQ(row.at("diagnosed_component"), "ir_front");
  }
  ASSERT_EQ(j["summary"].size(), 2u) << j.dump();
  // One entry per (detector, fault class), sorted so.
  const nlohmann::json& bias = j["summary"][0];
  const nlohmann::json& none = j["summary"][1];
  EXPECT_EQ(bias["fault_class"], "ir_front/bias");
  EXPECT_EQ(none["fault_class"], "none");
  EXPECT_EQ(bias["detector"], "adaptive");
  EXPECT_EQ(bias["runs"], faulty);
  EXPECT_EQ(bias["missed"], missed);
  EXPECT_EQ(bias["correct"], correct);
  EXPECT_EQ(none["false_alarms"].get<int>() + bias["false_alarms"].get<int>(), false_alarms);
  EXPECT_NEAR(none["fault_free_hours"].get<double>() + bias["fault_free_hours"].get<double>(),
              fault_free_s / 3600.0, 1e-9);
  std::sort(delays.begin(), delays.end());
  ASSERT_EQ(delays.size(), 2u);
  EXPECT_DOUBLE_EQ(bias["isolation_delay_p50_s"].get<double>(), delays[0]);  // nearest rank
  EXPECT_DOUBLE_EQ(bias["isolation_delay_p95_s"].get<double>(), delays[1]);
  EXPECT_EQ(bias["confusion"]["vehicle 1 ir_front"]["vehicle 1 ir_front"], 2);
  // Re-analysed from the rows alone: the same summary.
  const CommandResult again = Evaluate("--report-only");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(nlohmann::json::parse(again.output)["summary"], j["summary"]);
}

// Unequal gains (gain_spreads): the same grid at each spread, its rows marked with it; at
// ±30 % gains the FDI, which knows them, still raises nothing fault-free at cruise and still
// isolates the 8 cm front IR bias to vehicle 1.
TEST_F(CampaignTest, UnequalGainsAreOneMoreAxisAndTheFdiStillHolds) {
  WriteFile(campaign_, ReadFile(campaign_) + "gain_spreads: [0, 0.3]\n");
  const CommandResult r = Evaluate("--jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = Rows(rows_);
  ASSERT_EQ(rows.size(), 8u);
  int spread = 0;
  for (const auto& row : rows) {
    const bool unequal = row.at("gain_spread") == "0.3";
    EXPECT_TRUE(unequal || row.at("gain_spread") == "0") << row.at("gain_spread");
    EXPECT_EQ(row.at("key").find("|g=0.3|") != std::string::npos, unequal) << row.at("key");
    spread += unequal;
    if (row.at("component") == "none") {
      EXPECT_EQ(row.at("false_alarms"), "0") << row.at("key");
    } else {
      EXPECT_EQ(row.at("outcome"), "correct") << row.at("key");
      EXPECT_EQ(row.at("diagnosed_vehicle"), "1");
    }
  }
  EXPECT_EQ(spread, 4);
  // The spread changes the platoon: its runs do not reproduce the equal-gain ones.
  std::map<std::string, std::string> delay_by_run;
  int differ = 0;
  for (const auto& row : rows) {
    if (row.at("component") == "none") continue;
    std::string key = row.at("key");
    const auto g = key.find("|g=0.3");
    if (g != std::string::npos) key.erase(g, 6);
    auto [it, first] = delay_by_run.emplace(key, row.at("isolation_delay_s"));
    if (!first) differ += it->second != row.at("isolation_delay_s");
  }
  EXPECT_GT(differ, 0) << "gain_spreads changed nothing";
}

// The ROC's operating points (threshold_scales): a higher threshold can only make the first
// alarm later or never — every detector's statistic is the same trajectory against a threshold
// scaled up, and an alarm needs it above for N_c samples — so a fault-free run with no system
// alarm at one scale has none at a larger one, and over a faulty run with no system alarm
// before the onset (none active when the fault starts) the detection delay never shrinks as the
// scale grows. (A run alarming before the onset at a low scale can show a later first alarm in
// the window than at a higher one: the early alarm must clear before another is raised.)
TEST_F(CampaignTest, AHigherThresholdScaleNeverDetectsEarlierNorRaisesWhatALowerOneDidNot) {
  // The leader's speed dip at 8–12 s: alarms at the low scales.
  WriteFile(
      scenario_,
      "name: dip\nduration_s: 30\nperiod_s: 0.01\nseed: 1\nplatoon: {vehicles: 4}\n"
      "leader:\n  profile:\n    - {kind: speed_dip, start_s: 8, duration_s: 4, depth_m_s: 0.10}\n");
  WriteFile(campaign_, "name: roc\nscenarios: [" + scenario_ +
                           "]\ndetectors: [adaptive, fixed, cusum, glr]\n"
                           "threshold_scales: [0.25, 0.5, 1, 2, 4, 8, 16]\nseeds: 2\nhorizon_s: 8\n"
                           "faults:\n  - none\n  - {component: ir_front, kind: bias, magnitude: "
                           "-0.04, vehicle: 2, start_s: 20}\n");
  const std::string plots = Temp("plots");
  const CommandResult r = Evaluate("--plots " + plots);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["roc"].size(), 28u) << "4 detectors × 7 scales";
  ASSERT_EQ(j["plots"].size(), 2u) << j["plots"].dump();  // roc.png, sensitivity_ir_front_bias.png
  for (const auto& png : j["plots"]) {
    EXPECT_GT(ReadFile(png.get<std::string>()).size(), 1000u) << png;
  }
  // The sensitivity data: size, delay p50, detected %, isolated right % (never above detected).
  std::istringstream dat(ReadFile(plots + "/sensitivity_ir_front_bias.dat"));
  int points = 0;
  for (std::string line; std::getline(dat, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string size, delay;
    double detected = -1, isolated = -1;
    fields >> size >> delay >> detected >> isolated;
    ASSERT_TRUE(fields || fields.eof()) << line;
    EXPECT_GE(isolated, 0.0) << line;
    EXPECT_LE(isolated, detected) << line;
    ++points;
  }
  EXPECT_EQ(points, 4) << "one size, four detectors";
  // run (detector, fault, seed) → scale → row
  std::map<std::string, std::map<double, std::map<std::string, std::string>>> by_run;
  for (const auto& row : Rows(rows_)) {
    by_run[row.at("detector") + "|" + row.at("component") + "|" + row.at("seed")]
          [std::stod(row.at("threshold_scale"))] = row;
  }
  ASSERT_EQ(by_run.size(), 16u);
  int fa_low = 0, fa_high = 0, compared = 0;
  for (const auto& [run, scales] : by_run) {
    ASSERT_EQ(scales.size(), 7u) << run;
    double last_delay = -1;
    bool quiet = false;  // a lower scale had no false alarm
    for (const auto& [scale, row] : scales) {
      if (row.at("component") == "none") {
        const bool alarms = std::stoi(row.at("system_false_alarms")) > 0;
        EXPECT_FALSE(quiet && alarms) << run << " at ×" << scale << ": raises what ×lower did not";
        quiet = quiet || !alarms;
        (scale < 1 ? fa_low : fa_high) += std::stoi(row.at("system_false_alarms"));
        continue;
      }
      if (std::stoi(row.at("system_false_alarms")) > 0) {
        EXPECT_LT(last_delay, 0) << run << " at ×" << scale << ": alarms before the onset "
                                 << "where a lower scale did not";
        continue;  // alarmed before the onset: its window's first alarm says nothing
      }
      if (row.at("system_detected") == "0") {
        last_delay = 1e9;  // never detected from here on
        continue;
      }
      const double d = std::stod(row.at("system_detection_delay_s"));
      EXPECT_GE(d, last_delay) << run << " at ×" << scale << ": detected earlier";
      last_delay = d;
      ++compared;
    }
  }
  // The sweep spans something: more false alarms at the low scales than at the high ones, and
  // detections to compare.
  EXPECT_GT(fa_low, fa_high);
  EXPECT_GE(compared, 4);
  // The printed ROC is the rows' (the system level's alarms in every run's fault-free time).
  for (const auto& p : j["roc"]) {
    int fa = 0;
    for (const auto& [run, scales] : by_run) {
      if (run.rfind(p["detector"].get<std::string>() + "|", 0) != 0) continue;
      fa += std::stoi(scales.at(p["threshold_scale"].get<double>()).at("system_false_alarms"));
    }
    EXPECT_EQ(p["false_alarms"], fa) << p.dump();
  }
}

TEST_F(CampaignTest, BadCampaignsAreRefusedNamingTheLineAndKey) {
  const std::string bad = Temp("bad.yaml");
  const auto refused = [&](const std::string& text, const std::string& says) {
    WriteFile(bad, text);
    const CommandResult r =
        RunCommand(FdiBinary() + " evaluate --campaign " + bad + " --rows " + Temp("bad.csv"));
    EXPECT_EQ(r.exit_code, 2) << text << "\n" << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << text << "\n" << r.output;
  };
  const std::string base = "scenarios: [" + scenario_ + "]\nseeds: 1\n";
  refused(base + "faults: [none]\ncolour: red\n", ":4: colour: unknown key");
  refused(
      base + "faults:\n  - {component: radar, kind: bias, magnitude: 1, vehicle: 1, start_s: 5}\n",
      ":4: faults[0].component: one of ");
  refused(base + "faults:\n  - {component: gps, kind: bias, vehicle: 1, start_s: 5}\n",
          "faults[0].magnitude: is required for a bias fault");
  refused(
      base + "faults:\n  - {component: gps, kind: bias, magnitude: 1, vehicle: 1, start_s: 50}\n",
      "beyond the 20 s");
  refused(
      base + "faults:\n  - {component: gps, kind: bias, magnitude: 1, vehicle: 7, start_s: 5}\n",
      "no run: every fault's vehicle is beyond the sizes");
  refused("scenarios: [nowhere.yaml]\nseeds: 1\nfaults: [none]\n", "scenarios[0]: no such file");
  refused(base + "faults: [none]\ndetectors: [magic]\n",
          "detectors[0]: adaptive, fixed, cusum, glr or lag_compensated");
  refused(base + "faults: [none, none]\n", "in the grid twice");
  refused(base + "faults: [none]\ngain_spreads: [0, 1.2]\n",
          ":4: gain_spreads[1]: a share within [0, 1)");
  // A rows file that is not a campaign's.
  WriteFile(Temp("other.csv"), "a,b,c\n1,2,3\n");
  const CommandResult r = RunCommand(FdiBinary() + " evaluate --campaign " + campaign_ +
                                     " --rows " + Temp("other.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("other.csv:1: not a campaign's rows"), std::string::npos) << r.output;
  EXPECT_EQ(RunCommand(FdiBinary() + " evaluate --campaign " + campaign_ + " --seeds 3").exit_code,
            2)
      << "--seeds is --scenario's";
}

// The shipped campaigns load and expand to the run counts docs/EVALUATION.md gives for them (a
// report of no rows runs nothing, and exits 1: the campaign is not complete).
TEST(ShippedCampaigns, LoadWithTheRunCountsTheDocsGive) {
  const std::map<std::string, int> documented = {
      {"small", 56}, {"large", 6150}, {"roc", 5400}, {"sensitivity", 828}, {"unequal_gains", 828}};
  for (const auto& [name, runs] : documented) {
    const std::string file = std::string(FDI_SOURCE_DIR) + "/deploy/campaigns/" + name + ".yaml";
    const std::string rows = Temp("shipped_" + name + ".csv");
    std::remove(rows.c_str());
    const CommandResult r = RunCommand(FdiBinary() + " evaluate --campaign " + file + " --rows " +
                                       rows + " --report-only");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("campaign " + name + ": " + std::to_string(runs) + " runs"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("0 of " + std::to_string(runs) + " runs"), std::string::npos)
        << r.output;
  }
}

}  // namespace
}  // namespace fdi::testing
