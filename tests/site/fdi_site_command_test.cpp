// The fdi_site tool as the launchers call it: exit status 2 and the specific message on stderr
// for a bad inventory or host, the plan of a host, and its profile written to a file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "run_command.hpp"

namespace {

using fdi::testing::RunCommand;

std::string Tool() { return std::string(FDI_BINARY_DIR) + "/bin/fdi_site"; }
std::string Example(const std::string& name) {
  return std::string(FDI_SOURCE_DIR) + "/deploy/sites/" + name;
}

// An inventory file in the test's temporary folder, removed at the end of the test.
class TempInventory {
 public:
  explicit TempInventory(const std::string& text)
      : path_(::testing::TempDir() + "/inventory_" + std::to_string(getpid()) + ".yaml") {
    std::ofstream(path_) << text;
  }
  ~TempInventory() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Replaces the first `from` in *text by `to`.
void Replace(std::string* text, const std::string& from, const std::string& to) {
  const auto at = text->find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text->replace(at, from.size(), to);
}

// The LAN example (its scenario path made absolute) with the first `from` replaced by `to`.
std::string LanWith(const std::string& from, const std::string& to) {
  std::string text = ReadFile(Example("example_lan.yaml"));
  Replace(&text, "../scenarios/", std::string(FDI_SOURCE_DIR) + "/deploy/scenarios/");
  Replace(&text, from, to);
  return text;
}

TEST(FdiSiteCommand, ChecksTheExamples) {
  for (const char* name : {"example_lan.yaml", "example_discovery_server.yaml"}) {
    const auto r = RunCommand(Tool() + " check " + Example(name));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("car2 "), std::string::npos) << r.output;
  }
}

TEST(FdiSiteCommand, BadInventoriesExitTwoWithTheReason) {
  struct Case {
    std::string from, to, message;
  };
  const Case cases[] = {
      {"name: car2", "name: car1", "hosts[3].name: host name 'car1' is given twice"},
      {"192.168.10.12", "192.168.10.11", "hosts[3].address: address 192.168.10.11 is given twice"},
      {"{agent: 2}", "{agent: 1}",
       "hosts[3].roles: vehicle 1 is given twice (host car1 has it too)"},
      {"{agent: 2}", "console", "hosts: vehicle 2 of the scenario's 3 run on no host"},
      {"mode: multicast ", "mode: server ", "discovery.server: mode server needs the server"},
      {"192.168.10.12", "192.168.10.312", "'192.168.10.312' is not a host's IPv4 address"},
      {"  domain: 0", "  domain: 0\n  colour: red", "run.colour: unknown key"},
  };
  for (const Case& c : cases) {
    TempInventory file(LanWith(c.from, c.to));
    for (const char* command : {" check ", " hosts "}) {
      const auto r = RunCommand(Tool() + command + file.path());
      EXPECT_EQ(r.exit_code, 2) << c.message << "\n" << r.output;
      EXPECT_NE(r.output.find("fdi_site: " + file.path() + ":"), std::string::npos) << r.output;
      EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
    }
  }
}

TEST(FdiSiteCommand, MissingFileOrHostExitsTwo) {
  auto r = RunCommand(Tool() + " check /nonexistent/site.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("/nonexistent/site.yaml: cannot read the inventory file"),
            std::string::npos)
      << r.output;
  r = RunCommand(Tool() + " plan " + Example("example_lan.yaml") + " --host car7");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no host 'car7' in the site example-lan (hosts: rsu, car0, car1, car2)"),
            std::string::npos)
      << r.output;
  r = RunCommand(Tool() + " plan " + Example("example_lan.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

TEST(FdiSiteCommand, ClocksListsTheHostsWithAClock) {
  const std::string rsu = "    roles: [monitor, console]\n";
  // clocks FILE's output for the LAN example with `clock` on its rsu host.
  const auto clocks_with = [&](const std::string& clock) {
    TempInventory file(LanWith(rsu, rsu + "    clock: " + clock + "\n"));
    return RunCommand(Tool() + " clocks " + file.path(), false);
  };
  auto r = clocks_with("{offset_ms: -300.25, drift_ppm: 200, step_ms: 1000, step_at_s: 2.5}");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "rsu -300.25 200 1000 2.5\n");
  r = clocks_with("{offset_ms: 40}");
  EXPECT_EQ(r.output, "rsu 40 0 - -\n");
  r = RunCommand(Tool() + " clocks " + Example("example_lan.yaml"), false);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, "");
  TempInventory bad(LanWith(rsu, rsu + "    clock: {drift_ppm: 20000}\n"));
  r = RunCommand(Tool() + " clocks " + bad.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("clock.drift_ppm: must be within ±10000 ppm, got 20000"),
            std::string::npos)
      << r.output;
}

TEST(FdiSiteCommand, PlanSaysWhatAHostRuns) {
  const auto r = RunCommand(
      Tool() + " plan " + Example("example_discovery_server.yaml") + " --host rsu", false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* line :
       {"site example-discovery-server\n", "host rsu 10.20.0.2\n",
        "discovery server 10.20.0.2:11811\n", "vehicles 3\n", "time_scale 1\n",
        "duration_s scenario\n", "domain 0\n", "epoch_unix_ms none\n", "agent_hosts 3\n",
        "profile site\n",
        "process discovery_server fast-discovery-server -i 0 -l 10.20.0.2 -p 11811\n"
        "process monitor\n"}) {
    EXPECT_NE(r.output.find(line), std::string::npos) << line << " in\n" << r.output;
  }
  EXPECT_NE(
      r.output.find("scenario " + std::string(FDI_SOURCE_DIR) + "/deploy/scenarios/paper_c.yaml\n"),
      std::string::npos)
      << r.output;
}

TEST(FdiSiteCommand, ProfileIsWrittenToTheFile) {
  const std::string out =
      ::testing::TempDir() + "/site_profile_" + std::to_string(getpid()) + ".xml";
  const auto r = RunCommand(Tool() + " profile " + Example("example_discovery_server.yaml") +
                            " --host car1 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string xml = ReadFile(out);
  std::remove(out.c_str());
  EXPECT_NE(xml.find("<participant profile_name=\"site\">"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<discoveryProtocol>CLIENT</discoveryProtocol>"), std::string::npos);
  EXPECT_NE(xml.find("<address>10.40.0.11</address>"), std::string::npos);
  EXPECT_NE(xml.find("<port>11811</port>"), std::string::npos);
}

}  // namespace
