// The fdi_motorway tool as a user runs it: the shipped motorway checked and planned (text and
// JSON), exit status 2 and the file's line and key for a bad file, 2 for a bad option.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "run_command.hpp"

namespace {

using fdi::testing::RunCommand;

std::string Tool() { return std::string(FDI_BINARY_DIR) + "/bin/fdi_motorway"; }
std::string Shipped() { return std::string(FDI_SOURCE_DIR) + "/deploy/motorways/three_rsus.yaml"; }

TEST(FdiMotorwayCommand, TheShippedMotorwayChecksAndPlans) {
  const auto check = RunCommand(Tool() + " check " + Shipped());
  ASSERT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("motorway three_rsus: 2000 m, 3 RSUs, 2 platoons, 2 faults"),
            std::string::npos)
      << check.output;
  EXPECT_NE(check.output.find("from 24.00 s (its leader at 580 m)"), std::string::npos)
      << check.output;
  const auto plan = RunCommand(Tool() + " plan " + Shipped());
  ASSERT_EQ(plan.exit_code, 0) << plan.output;
  EXPECT_NE(plan.output.find("handover rsu_a -> rsu_b at 25.00 s, overlap 2.5"), std::string::npos)
      << plan.output;
  EXPECT_NE(plan.output.find("(gap: no RSU hears every vehicle)"), std::string::npos)
      << plan.output;
  const auto json = RunCommand(Tool() + " plan --json " + Shipped(), false);
  ASSERT_EQ(json.exit_code, 0) << json.output;
  const nlohmann::json j = nlohmann::json::parse(json.output);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["platoon"], 0);
  EXPECT_EQ(j[0]["handovers"][0]["to"], "rsu_b");
}

TEST(FdiMotorwayCommand, ABadFileOrOptionExitsWithStatus2AndSaysWhy) {
  const std::string path = ::testing::TempDir() + "/motorway_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << "name: x\nroad_length_m: -3\nchannel: 802.11p-highway\nrsus: []\n"
                         "platoons: []\n";
  const auto bad = RunCommand(Tool() + " check " + path);
  std::remove(path.c_str());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("fdi_motorway: " + path + ":2: road_length_m: must be > 0"),
            std::string::npos)
      << bad.output;
  const auto missing = RunCommand(Tool() + " check /nonexistent/road.yaml");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("/nonexistent/road.yaml: cannot be read"), std::string::npos)
      << missing.output;
  std::ofstream(path) << "name: [unclosed\n";
  const auto not_yaml = RunCommand(Tool() + " check " + path);
  std::remove(path.c_str());
  EXPECT_EQ(not_yaml.exit_code, 2);
  EXPECT_NE(not_yaml.output.find("fdi_motorway: " + path + ":"), std::string::npos)
      << not_yaml.output;
  EXPECT_NE(not_yaml.output.find(": not YAML ("), std::string::npos) << not_yaml.output;
  EXPECT_EQ(RunCommand(Tool() + " plan --step 0 " + Shipped()).exit_code, 2);
  EXPECT_EQ(RunCommand(Tool()).exit_code, 2) << "a subcommand is required";
}

}  // namespace
