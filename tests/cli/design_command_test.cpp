// Runs the built `fdi design` and checks its output.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

struct Result {
  int status = -1;
  std::string out, err;
};

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Result RunFdi(const std::string& args) {
  // Unique per process: CTest may run these tests in parallel.
  const std::string stem = ::testing::TempDir() + "/fdi_design_" + std::to_string(getpid());
  const std::string out = stem + ".out", err = stem + ".err";
  const std::string cmd =
      std::string(FDI_BINARY_DIR) + "/bin/fdi design " + args + " >" + out + " 2>" + err;
  const int raw = std::system(cmd.c_str());
  Result r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = Slurp(out);
  r.err = Slurp(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

nlohmann::json Json(const std::string& args) {
  const Result r = RunFdi(args + " --json");
  EXPECT_EQ(r.status, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(DesignCommand, ThreeVehiclesJsonMatchesDesign) {
  const nlohmann::json j = Json("--vehicles 3");
  EXPECT_EQ(j["vehicles"], 3);
  ASSERT_EQ(j["channels"].size(), 2u);
  for (int c = 0; c < 2; ++c) {
    const auto& ch = j["channels"][c];
    EXPECT_EQ(ch["residual"], "r" + std::to_string(c + 1));
    EXPECT_EQ(ch["vehicle"], c + 1);
    EXPECT_EQ(ch["isolable"], true);
    EXPECT_EQ(ch["dim_W"], 1);
    EXPECT_EQ(ch["dim_S"], 2);
    ASSERT_EQ(ch["poles"].size(), 1u);
    EXPECT_NEAR(ch["poles"][0].get<double>(), std::exp(-2.0 * 0.01), 1e-9);
    EXPECT_TRUE(ch["reason"].is_string());
  }
  // DESIGN §4: signed DC gains (−1, 1, 0) and (−1, 0, 1).
  const double want[2][3] = {{-1, 1, 0}, {-1, 0, 1}};
  ASSERT_EQ(j["dc_gain"].size(), 2u);
  for (int r = 0; r < 2; ++r) {
    ASSERT_EQ(j["dc_gain"][r].size(), 3u);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(j["dc_gain"][r][i].get<double>(), want[r][i], 1e-9);
  }
  for (const auto& f : j["faults"]) EXPECT_EQ(f["isolability"], "isolable");
}

TEST(DesignCommand, PoleGainsAndContinuousOptionsAreApplied) {
  const nlohmann::json j = Json("--vehicles 4 --gains 1,2,0.5,3 --pole -5 --period 0.02");
  EXPECT_NEAR(j["channels"][0]["poles"][0].get<double>(), std::exp(-5.0 * 0.02), 1e-9);
  EXPECT_NEAR(j["dc_gain"][2][3].get<double>(), 1.0, 1e-9);
  const nlohmann::json c = Json("--vehicles 4 --continuous --pole -3");
  EXPECT_EQ(c["discrete"], false);
  EXPECT_NEAR(c["channels"][1]["poles"][0].get<double>(), -3.0, 1e-9);
}

TEST(DesignCommand, AllChannelsAreReportedNotIsolableWithNullGains) {
  const nlohmann::json j = Json("--vehicles 3 --channels all");
  ASSERT_EQ(j["channels"].size(), 3u);
  for (const auto& ch : j["channels"]) {
    EXPECT_EQ(ch["isolable"], false);
    EXPECT_NE(ch["reason"].get<std::string>().find("Theorem 1"), std::string::npos);
  }
  for (const auto& row : j["dc_gain"]) {
    for (const auto& v : row) EXPECT_TRUE(v.is_null());
  }
}

TEST(DesignCommand, PaperModelLastResidualHasZeroDcGain) {
  const nlohmann::json j = Json("--vehicles 3 --model paper");
  EXPECT_NEAR(j["dc_gain"][1][2].get<double>(), 0.0, 1e-9);
  EXPECT_NE(j["channels"][1]["reason"].get<std::string>().find("zero DC gain"), std::string::npos);
}

TEST(DesignCommand, TableIsPrintedWithoutJson) {
  const Result r = RunFdi("--vehicles 3");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("r1"), std::string::npos);
  EXPECT_NE(r.out.find("isolable"), std::string::npos);
  EXPECT_NE(r.out.find("DC gain"), std::string::npos);
}

TEST(DesignCommand, BadInputExitsWithStatus2AndAMessage) {
  const struct {
    const char* args;
    const char* message;
  } cases[] = {
      {"--vehicles 1", "--vehicles must be at least 2"},
      {"--vehicles 3 --gains 1,2", "--gains needs one gain per vehicle"},
      {"--vehicles 3 --gains 1,-2,1", "must be positive"},
      {"--vehicles 3 --pole 0", "--pole must be negative"},
      {"--vehicles 3 --pole 1", "--pole must be negative"},
      {"--vehicles 3 --pole inf", "--pole must be negative"},
      {"--vehicles 3 --period 0", "--period must be positive"},
      {"--vehicles 3 --period -1", "--period must be positive"},
      {"--vehicles 3 --channels some", "channels"},
  };
  for (const auto& c : cases) {
    const Result r = RunFdi(c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
  }
}

TEST(DesignCommand, HelpListsTheOptions) {
  const Result r = RunFdi("--help");
  EXPECT_EQ(r.status, 0);
  for (const char* opt : {"--vehicles", "--gains", "--pole", "--period", "--continuous",
                          "--channels", "--model", "--json"}) {
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
  }
}

}  // namespace
