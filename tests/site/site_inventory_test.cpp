// The site inventory's checks: each bad input is refused with a message that names the line,
// the key and what is wrong (what the operator reads), and good ones give the hosts' roles.
#include "site_inventory.hpp"

#include <gtest/gtest.h>

#include <string>

#include "replace_first.hpp"

namespace fdi::site {
namespace {

int ThreeVehicles(const std::string&) { return 3; }

// A valid server-mode site; the tests break one thing at a time.
const std::string kSite = R"(site: test-site
discovery:
  mode: server
  server:
    host: rsu
    port: 11811
run:
  scenario: ../scenarios/paper_c.yaml
  time_scale: 10
  domain: 7
hosts:
  - name: rsu
    address: 192.168.10.2
    roles: [monitor, discovery_server]
  - name: office
    address: 192.168.10.3
    roles: [console]
  - name: car0
    address: 192.168.10.10
    roles:
      - agent: [1, 0]
  - name: car2
    address: 192.168.10.12
    roles: [{agent: 2}]
)";

std::string SitesDir() { return std::string(FDI_SOURCE_DIR) + "/deploy/sites"; }

SiteInventory Parse(const std::string& text) {
  return ParseSiteInventory(text, "site.yaml", SitesDir(), &ThreeVehicles);
}

// `text` with the first occurrence of `from` replaced by `to` (which must be there).
std::string With(const std::string& from, const std::string& to, std::string text = kSite) {
  return test::ReplaceFirst(std::move(text), from, to);
}

// The message of the SiteError that parsing `text` throws ("" if none).
std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const SiteError& e) {
    return e.what();
  }
  return "";
}

TEST(SiteInventory, ReadsHostsRolesAndRun) {
  const SiteInventory s = Parse(kSite);
  EXPECT_EQ(s.site, "test-site");
  EXPECT_EQ(s.mode, DiscoveryMode::kServer);
  ASSERT_TRUE(s.server.has_value());
  EXPECT_EQ(s.server->host, "rsu");
  EXPECT_EQ(s.server->port, 11811);
  EXPECT_EQ(s.server->id, 0);
  EXPECT_EQ(s.run.scenario, std::string(FDI_SOURCE_DIR) + "/deploy/scenarios/paper_c.yaml");
  EXPECT_DOUBLE_EQ(s.run.time_scale, 10.0);
  EXPECT_FALSE(s.run.duration_s.has_value());
  EXPECT_EQ(s.run.domain, 7);
  EXPECT_FALSE(s.run.epoch_unix_ms.has_value());
  EXPECT_EQ(s.vehicles, 3);
  ASSERT_EQ(s.hosts.size(), 4u);
  EXPECT_TRUE(s.host("rsu").monitor);
  EXPECT_TRUE(s.host("rsu").discovery_server);
  EXPECT_FALSE(s.host("rsu").console);
  EXPECT_TRUE(s.host("office").console);
  EXPECT_EQ(s.host("car0").agents, (std::vector<int>{0, 1}));
  EXPECT_EQ(s.host("car2").agents, (std::vector<int>{2}));
  EXPECT_EQ(s.host("car0").participants(), 2);
  EXPECT_EQ(s.agent_hosts(), 2);
  EXPECT_EQ(&s.server_host(), &s.host("rsu"));
}

TEST(SiteInventory, AnUnknownHostNameListsTheHosts) {
  const SiteInventory s = Parse(kSite);
  try {
    s.host("car9");
    FAIL() << "no error";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("no host 'car9'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rsu, office, car0, car2"), std::string::npos);
  }
}

TEST(SiteInventory, UnknownKeysAreRefusedWithTheirLine) {
  EXPECT_EQ(ErrorOf(With("run:", "colour: red\nrun:")),
            "site.yaml:7: colour: unknown key (expected one of: site, discovery, run, hosts)");
  EXPECT_EQ(ErrorOf(With("    roles: [console]", "    roles: [console]\n    port: 1")),
            "site.yaml:18: hosts[1].port: unknown key (expected one of: name, address, roles, "
            "clock)");
  EXPECT_EQ(ErrorOf(With("  domain: 7", "  domain: 7\n  speed: 3")),
            "site.yaml:11: run.speed: unknown key (expected one of: scenario, time_scale, "
            "duration_s, domain, epoch_unix_ms)");
  EXPECT_EQ(ErrorOf(With("    port: 11811", "    port: 11811\n    prefix: 1")),
            "site.yaml:7: discovery.server.prefix: unknown key (expected one of: host, port, id)");
}

TEST(SiteInventory, ReadsAHostsClock) {
  const SiteInventory s = Parse(With("      - agent: [1, 0]\n",
                                     "      - agent: [1, 0]\n    clock: {offset_ms: -300.5, "
                                     "drift_ppm: 200, step_ms: 1000, step_at_s: 2}\n"));
  ASSERT_TRUE(s.host("car0").clock.has_value());
  const HostClock& c = *s.host("car0").clock;
  EXPECT_DOUBLE_EQ(c.offset_ms, -300.5);
  EXPECT_DOUBLE_EQ(c.drift_ppm, 200);
  ASSERT_TRUE(c.step.has_value());
  EXPECT_DOUBLE_EQ(c.step->ms, 1000);
  EXPECT_DOUBLE_EQ(c.step->at_s, 2);
  EXPECT_FALSE(s.host("rsu").clock.has_value());
  // Each key is optional; an offset alone has no drift and no step.
  const SiteInventory o = Parse(With("    roles: [console]\n",
                                     "    roles: [console]\n    clock:\n"
                                     "      offset_ms: 50\n"));
  ASSERT_TRUE(o.host("office").clock.has_value());
  EXPECT_DOUBLE_EQ(o.host("office").clock->offset_ms, 50);
  EXPECT_DOUBLE_EQ(o.host("office").clock->drift_ppm, 0);
  EXPECT_FALSE(o.host("office").clock->step.has_value());
}

TEST(SiteInventory, BadClocksAreRefusedWithTheirKey) {
  const auto clock_error = [](const std::string& clock) {
    return ErrorOf(
        With("    roles: [console]\n", "    roles: [console]\n    clock: " + clock + "\n"));
  };
  EXPECT_EQ(clock_error("{offset_ms: 86400001}"),
            "site.yaml:18: hosts[1].clock.offset_ms: must be within ±86400000 ms (1 day), got "
            "86400001");
  EXPECT_EQ(clock_error("{offset_ms: soon}"),
            "site.yaml:18: hosts[1].clock.offset_ms: expected a number, got 'soon'");
  EXPECT_EQ(clock_error("{drift_ppm: -10001}"),
            "site.yaml:18: hosts[1].clock.drift_ppm: must be within ±10000 ppm, got -10001");
  EXPECT_EQ(clock_error("{step_ms: 1000}"),
            "site.yaml:18: hosts[1].clock.step_at_s: a step needs its time: step_at_s (seconds "
            "after the lab is up)");
  EXPECT_EQ(clock_error("{step_at_s: 2}"),
            "site.yaml:18: hosts[1].clock.step_ms: step_at_s needs the step: step_ms");
  EXPECT_EQ(clock_error("{step_ms: 5, step_at_s: -1}"),
            "site.yaml:18: hosts[1].clock.step_at_s: must be in 0..86400 s (1 day), got -1");
  EXPECT_EQ(clock_error("{}"),
            "site.yaml:18: hosts[1].clock: give offset_ms, drift_ppm and/or step_ms with "
            "step_at_s");
  EXPECT_EQ(clock_error("{offset: 3}"),
            "site.yaml:18: hosts[1].clock.offset: unknown key (expected one of: offset_ms, "
            "drift_ppm, step_ms, step_at_s)");
  EXPECT_EQ(clock_error("300"), "site.yaml:18: hosts[1].clock: expected a map of keys");
}

TEST(SiteInventory, RequiredKeysAreNamed) {
  EXPECT_EQ(ErrorOf(With("site: test-site\n", "")), "site.yaml:1: site: required key is missing");
  EXPECT_EQ(ErrorOf(With("    address: 192.168.10.3\n", "")),
            "site.yaml:15: hosts[1].address: required key is missing");
}

TEST(SiteInventory, DuplicateHostNamesAndAddresses) {
  EXPECT_EQ(ErrorOf(With("name: car2", "name: car0")),
            "site.yaml:22: hosts[3].name: host name 'car0' is given twice (hosts[2] has it too)");
  EXPECT_EQ(ErrorOf(With("192.168.10.12", "192.168.10.2")),
            "site.yaml:22: hosts[3].address: address 192.168.10.2 is given twice (host rsu has "
            "it too)");
}

TEST(SiteInventory, EveryVehicleOnExactlyOneHost) {
  EXPECT_EQ(ErrorOf(With("{agent: 2}", "{agent: 1}")),
            "site.yaml:22: hosts[3].roles: vehicle 1 is given twice (host car0 has it too)");
  EXPECT_EQ(ErrorOf(With("[1, 0]", "[1, 0, 1]")),
            "site.yaml:18: hosts[2].roles: vehicle 1 is given twice (host car0 lists it twice)");
  EXPECT_EQ(ErrorOf(With("[1, 0]", "[1]")),
            "site.yaml:12: hosts: vehicle 0 of the scenario's 3 run on no host (give each one an "
            "agent role)");
  EXPECT_EQ(ErrorOf(With("{agent: 2}", "console")),
            "site.yaml:12: hosts: vehicle 2 of the scenario's 3 run on no host (give each one an "
            "agent role)");
  EXPECT_EQ(ErrorOf(With("{agent: 2}", "{agent: 3}")),
            "site.yaml:22: hosts[3].roles: vehicle 3 is not in the scenario (its vehicles are "
            "0..2)");
  EXPECT_EQ(ErrorOf(With("{agent: 2}", "{agent: -1}")),
            "site.yaml:24: hosts[3].roles[0].agent: must be in 0..100000, got -1");
}

TEST(SiteInventory, BadAddressesAreRefused) {
  for (const char* bad : {"192.168.10", "192.168.10.300", "224.0.0.1", "0.0.0.0", "255.255.255.255",
                          "car2.lan", "192.168.10.12/24"}) {
    const std::string message = ErrorOf(With("192.168.10.12", bad));
    EXPECT_EQ(message, std::string("site.yaml:23: hosts[3].address: '") + bad +
                           "' is not a host's IPv4 address (dotted quad, not 0.0.0.0, multicast "
                           "or broadcast)")
        << bad;
  }
  EXPECT_TRUE(IsHostIpv4("10.0.0.1"));
  EXPECT_TRUE(IsHostIpv4("127.0.0.1"));
  EXPECT_FALSE(IsHostIpv4("01.2.3"));
}

TEST(SiteInventory, BadHostNamesAreRefused) {
  EXPECT_EQ(ErrorOf(With("name: car2", "name: Car_2")),
            "site.yaml:22: hosts[3].name: 'Car_2' is not a host name here: 1-31 lowercase "
            "letters, digits or '-', starting with a letter");
}

TEST(SiteInventory, DiscoveryServerModeNeedsItsServer) {
  EXPECT_EQ(ErrorOf(With("  server:\n    host: rsu\n    port: 11811\n", "")),
            "site.yaml:3: discovery.server: mode server needs the server: discovery.server.host "
            "names the host that runs it");
  EXPECT_EQ(ErrorOf(With("host: rsu", "host: tower")),
            "site.yaml: discovery.server.host: no host named 'tower' in hosts");
  EXPECT_EQ(ErrorOf(With("[monitor, discovery_server]", "[monitor]")),
            "site.yaml:12: discovery.server.host: host rsu is the discovery server but lacks the "
            "role discovery_server");
  EXPECT_EQ(ErrorOf(With("[console]", "[console, discovery_server]")),
            "site.yaml:15: hosts: host office has the role discovery_server but the server is rsu "
            "(one server per site)");
  EXPECT_EQ(ErrorOf(With("port: 11811", "port: 70000")),
            "site.yaml:6: discovery.server.port: must be in 1..65535, got 70000");
}

TEST(SiteInventory, OtherModesTakeNoServer) {
  EXPECT_EQ(ErrorOf(With("mode: server", "mode: unicast")),
            "site.yaml:5: discovery.server: is only for mode server (the mode is unicast)");
  const std::string multicast = With("  server:\n    host: rsu\n    port: 11811\n", "",
                                     With("mode: server", "mode: multicast"));
  EXPECT_EQ(ErrorOf(multicast),
            "site.yaml:9: hosts[0].roles: host rsu has the role discovery_server but the "
            "discovery mode is multicast (mode server uses it)");
  const SiteInventory s = Parse(With("[monitor, discovery_server]", "[monitor]", multicast));
  EXPECT_EQ(s.mode, DiscoveryMode::kMulticast);
  EXPECT_FALSE(s.server.has_value());
  EXPECT_EQ(ErrorOf(With("mode: server", "mode: broadcast")),
            "site.yaml:3: discovery.mode: unknown mode 'broadcast' (expected multicast, unicast "
            "or server)");
}

TEST(SiteInventory, RolesAreKnownAndGivenOnce) {
  EXPECT_EQ(ErrorOf(With("[console]", "[console, printer]")),
            "site.yaml:17: hosts[1].roles[1]: unknown role 'printer' (expected monitor, console, "
            "discovery_server or agent: [ids])");
  EXPECT_EQ(ErrorOf(With("[console]", "[console, console]")),
            "site.yaml:17: hosts[1].roles[1]: role console is given twice");
  EXPECT_EQ(ErrorOf(With("[console]", "[agent]")),
            "site.yaml:17: hosts[1].roles[0]: an agent role names its vehicles: agent: [0, 1]");
  EXPECT_EQ(ErrorOf(With("[console]", "[]")),
            "site.yaml:17: hosts[1].roles: expected a list of roles: monitor, console, "
            "discovery_server, {agent: [ids]}");
}

TEST(SiteInventory, ExactlyOneMonitor) {
  EXPECT_EQ(ErrorOf(With("[monitor, discovery_server]", "[discovery_server]")),
            "site.yaml:12: hosts: exactly one host must have the role monitor (0 have)");
  EXPECT_EQ(ErrorOf(With("[console]", "[console, monitor]")),
            "site.yaml:12: hosts: exactly one host must have the role monitor (2 have)");
}

TEST(SiteInventory, RunOptionsAreChecked) {
  EXPECT_EQ(ErrorOf(With("time_scale: 10", "time_scale: 0")),
            "site.yaml:9: run.time_scale: must be positive");
  EXPECT_EQ(ErrorOf(With("domain: 7", "domain: 300")),
            "site.yaml:10: run.domain: must be in 0..232, got 300");
  // Seconds instead of milliseconds.
  EXPECT_EQ(ErrorOf(With("domain: 7", "domain: 7\n  epoch_unix_ms: 1767225600")),
            "site.yaml:11: run.epoch_unix_ms: must be in 1000000000000..9999999999999, got "
            "1767225600");
  EXPECT_EQ(
      *Parse(With("domain: 7", "domain: 7\n  epoch_unix_ms: 1767225600000")).run.epoch_unix_ms,
      1767225600000);
  const std::string missing = ErrorOf(With("paper_c.yaml", "paper_z.yaml"));
  EXPECT_NE(missing.find("site.yaml:8: run.scenario: cannot read the scenario file "),
            std::string::npos)
      << missing;
  EXPECT_NE(missing.find("/deploy/scenarios/paper_z.yaml"), std::string::npos) << missing;
}

TEST(SiteInventory, MalformedYamlNamesTheLine) {
  const std::string message = ErrorOf(With("roles: [console]", "roles: [console"));
  EXPECT_NE(message.find("site.yaml:"), std::string::npos) << message;
  EXPECT_NE(message.find("malformed YAML"), std::string::npos) << message;
  EXPECT_EQ(ErrorOf(""), "site.yaml: the file is empty");
}

// The checked-in examples load with the real scenario (its vehicle count).
TEST(SiteInventory, CheckedInExamplesAreValid) {
  for (const char* name : {"example_lan.yaml", "example_discovery_server.yaml"}) {
    const SiteInventory s = LoadSiteInventory(SitesDir() + "/" + name);
    EXPECT_EQ(s.vehicles, 3) << name;
    EXPECT_EQ(s.agent_hosts(), 3) << name;
  }
}

}  // namespace
}  // namespace fdi::site
