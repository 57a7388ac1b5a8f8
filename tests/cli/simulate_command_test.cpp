// The `fdi simulate` command as a user runs it.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "run_command.hpp"

namespace fdi::testing {
namespace {

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) fields.push_back(f);
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

class SimulateCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    out_ = ::testing::TempDir() + "/simulate_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".csv";
    std::remove(out_.c_str());
  }
  std::string out_;
};

TEST_F(SimulateCommand, WritesTheRecordedLogAndASummary) {
  const CommandResult r = RunCommand(FdiBinary() + " simulate --scenario " +
                                     ScenarioPath("paper_c") + " --out " + out_);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("fault: vehicle 1 ir_front bias -0.08 from 28 s"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("fault: vehicle 2 encoder_right gain 0.5 from 53 s"), std::string::npos);
  EXPECT_NE(r.output.find("t=27.99 s (pre-fault)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("wrote " + out_ + " (30000 rows)"), std::string::npos) << r.output;

  std::ifstream in(out_);
  std::string header;
  ASSERT_TRUE(std::getline(in, header));
  const std::vector<std::string> columns = Split(header);
  for (const char* required :
       {"t_s", "vehicle", "position_m", "speed_m_s", "accel_m_s2", "gap_front_m", "ir_front_m",
        "ir_rear_m", "wheel_left_rad_s", "wheel_right_rad_s", "gyro_rad_s", "accel_meas_m_s2",
        "gps_lat_deg", "gps_lon_deg", "gps_fresh", "v_ref_m_s", "roadside_gap_front_m"}) {
    EXPECT_NE(std::find(columns.begin(), columns.end(), required), columns.end()) << required;
  }
  const auto col = [&](const char* name) {
    return std::find(columns.begin(), columns.end(), name) - columns.begin();
  };
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = Split(line);
    ASSERT_EQ(f.size(), columns.size()) << line;
    const int vehicle = std::stoi(f[col("vehicle")]);
    // The leader has no vehicle ahead: no gap, no front IR, no roadside spacing ahead.
    EXPECT_EQ(f[col("gap_front_m")].empty(), vehicle == 0) << line;
    EXPECT_EQ(f[col("ir_front_m")].empty(), vehicle == 0) << line;
    EXPECT_EQ(f[col("ir_rear_m")].empty(), vehicle == 2) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 10000 * 3);
}

TEST_F(SimulateCommand, SeedAndVehicleOverrides) {
  const CommandResult r =
      RunCommand(FdiBinary() + " simulate --scenario " + ScenarioPath("paper_a") +
                 " --vehicles 5 --seed 9 --out " + out_);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("5 vehicles"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("seed 9"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(50000 rows)"), std::string::npos) << r.output;
}

TEST_F(SimulateCommand, BadScenarioExitsWithStatus2AndNamesTheLine) {
  const std::string bad = ::testing::TempDir() + "/bad_scenario.yaml";
  std::ofstream(bad) << "name: bad\nduration_s: 10\nperiod_s: 0.01\nseed: 1\nplatoon:\n"
                        "  vehicles: 3\nfaults:\n  - {vehicle: 7, component: gps, kind: bias, "
                        "value: 1, start_s: 0}\n";
  const CommandResult r =
      RunCommand(FdiBinary() + " simulate --scenario " + bad + " --out " + out_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(bad + ":8: faults[0].vehicle: must be a vehicle of the platoon"),
            std::string::npos)
      << r.output;
}

TEST_F(SimulateCommand, UsageErrorsExitWithStatus2) {
  EXPECT_EQ(RunCommand(FdiBinary() + " simulate --out " + out_).exit_code, 2);
  EXPECT_EQ(
      RunCommand(FdiBinary() + " simulate --scenario /nonexistent.yaml --out " + out_).exit_code,
      2);
  EXPECT_EQ(RunCommand(FdiBinary() + " frobnicate").exit_code, 2);
  EXPECT_EQ(RunCommand(FdiBinary() + " simulate --scenario " + ScenarioPath("paper_a") +
                       " --vehicles 1 --out " + out_)
                .exit_code,
            2);
}

TEST_F(SimulateCommand, UnwritableOutputIsARuntimeFailure) {
  const CommandResult r = RunCommand(FdiBinary() + " simulate --scenario " +
                                     ScenarioPath("paper_a") + " --out /nonexistent-dir/run.csv");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("cannot write /nonexistent-dir/run.csv"), std::string::npos) << r.output;
}

TEST_F(SimulateCommand, HelpDescribesTheOptions) {
  const CommandResult r = RunCommand(FdiBinary() + " simulate --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* option : {"--scenario", "--out", "--seed", "--vehicles"}) {
    EXPECT_NE(r.output.find(option), std::string::npos) << option;
  }
}

}  // namespace
}  // namespace fdi::testing
