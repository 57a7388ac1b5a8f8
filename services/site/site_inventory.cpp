// Loads site inventories (schema: services/site/README.md). Every key is checked against the
// keys its section allows, and every problem names the file, the line and the key path.
#include "site_inventory.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "fdi/io/yaml_reader.hpp"
#include "fdi/scenario/scenario.hpp"

namespace fdi::site {
namespace {

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

class InventoryReader : io::YamlReader {
 public:
  InventoryReader(std::string source, std::string base_dir, VehicleCounter count_vehicles)
      : io::YamlReader(std::move(source), Throwing<SiteError>()),
        base_dir_(std::move(base_dir)),
        count_(count_vehicles) {}

  using io::YamlReader::Parse;
  SiteInventory Read(const YAML::Node& root);

 private:
  void ReadDiscovery(const YAML::Node& node, SiteInventory* s);
  void ReadRun(const YAML::Node& node, SiteInventory* s);
  SiteHost ReadHost(const YAML::Node& node, const std::string& path);
  void ReadRoles(const YAML::Node& node, const std::string& path, SiteHost* h);
  HostClock ReadClock(const YAML::Node& node, const std::string& path);
  double Within(const YAML::Node& node, const std::string& key, double limit, const char* unit);
  void CheckSite(const YAML::Node& hosts_node, SiteInventory* s);

  std::string base_dir_;
  VehicleCounter count_;
};

void InventoryReader::ReadDiscovery(const YAML::Node& node, SiteInventory* s) {
  CheckMap(node, "discovery", {"mode", "server"}, {"mode"});
  const std::string mode = NonEmptyString(node["mode"], "discovery.mode");
  if (mode == "multicast") {
    s->mode = DiscoveryMode::kMulticast;
  } else if (mode == "unicast") {
    s->mode = DiscoveryMode::kUnicast;
  } else if (mode == "server") {
    s->mode = DiscoveryMode::kServer;
  } else {
    Fail(node["mode"], "discovery.mode",
         "unknown mode '" + mode + "' (expected multicast, unicast or server)");
  }
  const YAML::Node server = node["server"];
  if (s->mode != DiscoveryMode::kServer) {
    if (server.IsDefined()) {
      Fail(server, "discovery.server", "is only for mode server (the mode is " + mode + ")");
    }
    return;
  }
  if (!server.IsDefined()) {
    Fail(node, "discovery.server",
         "mode server needs the server: discovery.server.host names the host that runs it");
  }
  CheckMap(server, "discovery.server", {"host", "port", "id"}, {"host"});
  DiscoveryServer ds;
  ds.host = NonEmptyString(server["host"], "discovery.server.host");
  if (server["port"].IsDefined()) {
    ds.port = static_cast<int>(Integer(server["port"], "discovery.server.port", 1, 65535));
  }
  if (server["id"].IsDefined()) {
    ds.id = static_cast<int>(Integer(server["id"], "discovery.server.id", 0, 255));
  }
  s->server = ds;
}

void InventoryReader::ReadRun(const YAML::Node& node, SiteInventory* s) {
  CheckMap(node, "run", {"scenario", "time_scale", "duration_s", "domain", "epoch_unix_ms"},
           {"scenario"});
  namespace fs = std::filesystem;
  fs::path scenario = NonEmptyString(node["scenario"], "run.scenario");
  if (scenario.is_relative()) scenario = fs::path(base_dir_) / scenario;
  scenario = scenario.lexically_normal();
  s->run.scenario = scenario.string();
  if (!std::ifstream(s->run.scenario).good()) {
    Fail(node["scenario"], "run.scenario",
         "cannot read the scenario file " + s->run.scenario +
             " (a relative path is taken from the inventory's folder)");
  }
  try {
    s->vehicles = count_(s->run.scenario);
  } catch (const std::exception& e) {
    Fail(node["scenario"], "run.scenario", std::string("the scenario is not valid: ") + e.what());
  }
  if (node["time_scale"].IsDefined()) {
    s->run.time_scale = Number(node["time_scale"], "run.time_scale");
    if (s->run.time_scale <= 0.0) Fail(node["time_scale"], "run.time_scale", "must be positive");
  }
  if (node["duration_s"].IsDefined()) {
    s->run.duration_s = Number(node["duration_s"], "run.duration_s");
    if (*s->run.duration_s <= 0.0) Fail(node["duration_s"], "run.duration_s", "must be positive");
  }
  if (node["domain"].IsDefined()) {
    s->run.domain = static_cast<int>(Integer(node["domain"], "run.domain", 0, 232));
  }
  if (node["epoch_unix_ms"].IsDefined()) {
    // 2001..2286: a value in seconds (or a typo) is refused rather than taken as 1970.
    s->run.epoch_unix_ms =
        Integer(node["epoch_unix_ms"], "run.epoch_unix_ms", 1000000000000, 9999999999999);
  }
}

void InventoryReader::ReadRoles(const YAML::Node& node, const std::string& path, SiteHost* h) {
  if (!node.IsSequence() || node.size() == 0) {
    Fail(node, path,
         "expected a list of roles: monitor, console, discovery_server, {agent: [ids]}");
  }
  std::set<std::string> seen;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node role = node[i];
    const std::string key = path + "[" + std::to_string(i) + "]";
    std::string name;
    if (role.IsScalar()) {
      name = role.Scalar();
      if (name == "monitor") {
        h->monitor = true;
      } else if (name == "console") {
        h->console = true;
      } else if (name == "discovery_server") {
        h->discovery_server = true;
      } else if (name == "agent") {
        Fail(role, key, "an agent role names its vehicles: agent: [0, 1]");
      } else {
        Fail(role, key,
             "unknown role '" + name +
                 "' (expected monitor, console, discovery_server or agent: [ids])");
      }
    } else if (role.IsMap()) {
      CheckMap(role, key, {"agent"}, {"agent"});
      name = "agent";
      const YAML::Node ids = role["agent"];
      const std::string ids_key = key + ".agent";
      if (ids.IsScalar()) {
        h->agents.push_back(static_cast<int>(Integer(ids, ids_key, 0, 100000)));
      } else if (ids.IsSequence() && ids.size() > 0) {
        for (std::size_t j = 0; j < ids.size(); ++j) {
          h->agents.push_back(static_cast<int>(
              Integer(ids[j], ids_key + "[" + std::to_string(j) + "]", 0, 100000)));
        }
      } else {
        Fail(ids, ids_key, "expected a vehicle index or a list of them");
      }
    } else {
      Fail(role, key, "expected a role name or agent: [ids]");
    }
    if (!seen.insert(name).second) Fail(role, key, "role " + name + " is given twice");
  }
}

// A number within ±limit: "must be within ±LIMIT UNIT, got X".
double InventoryReader::Within(const YAML::Node& node, const std::string& key, double limit,
                               const char* unit) {
  const double v = Number(node, key);
  if (std::fabs(v) > limit) {
    char bound[32];
    std::snprintf(bound, sizeof bound, "%.15g", limit);
    Fail(node, key,
         std::string("must be within ±") + bound + " " + unit + ", got " + node.Scalar());
  }
  return v;
}

HostClock InventoryReader::ReadClock(const YAML::Node& node, const std::string& path) {
  CheckMap(node, path, {"offset_ms", "drift_ppm", "step_ms", "step_at_s"});
  if (node.size() == 0) {
    Fail(node, path, "give offset_ms, drift_ppm and/or step_ms with step_at_s");
  }
  HostClock c;
  if (node["offset_ms"].IsDefined()) {
    c.offset_ms =
        Within(node["offset_ms"], path + ".offset_ms", HostClock::kMaxOffsetMs, "ms (1 day)");
  }
  if (node["drift_ppm"].IsDefined()) {
    c.drift_ppm = Within(node["drift_ppm"], path + ".drift_ppm", HostClock::kMaxDriftPpm, "ppm");
  }
  const YAML::Node step = node["step_ms"];
  const YAML::Node at = node["step_at_s"];
  if (step.IsDefined() != at.IsDefined()) {
    Fail(node, path + (step.IsDefined() ? ".step_at_s" : ".step_ms"),
         step.IsDefined() ? "a step needs its time: step_at_s (seconds after the lab is up)"
                          : "step_at_s needs the step: step_ms");
  }
  if (step.IsDefined()) {
    ClockStep s;
    s.ms = Within(step, path + ".step_ms", HostClock::kMaxOffsetMs, "ms (1 day)");
    s.at_s = Number(at, path + ".step_at_s");
    if (s.at_s < 0 || s.at_s > HostClock::kMaxStepAtS) {
      Fail(at, path + ".step_at_s", "must be in 0..86400 s (1 day), got " + at.Scalar());
    }
    c.step = s;
  }
  return c;
}

SiteHost InventoryReader::ReadHost(const YAML::Node& node, const std::string& path) {
  CheckMap(node, path, {"name", "address", "roles", "clock"}, {"name", "address", "roles"});
  SiteHost h;
  h.line = node.Mark().line + 1;
  h.name = NonEmptyString(node["name"], path + ".name");
  // It names a network namespace in the lab and a log folder: plain characters only.
  static const std::regex kName("[a-z][a-z0-9-]{0,30}");
  if (!std::regex_match(h.name, kName)) {
    Fail(node["name"], path + ".name",
         "'" + h.name +
             "' is not a host name here: 1-31 lowercase letters, digits or '-', starting with a "
             "letter");
  }
  h.address = NonEmptyString(node["address"], path + ".address");
  if (!IsHostIpv4(h.address)) {
    Fail(node["address"], path + ".address",
         "'" + h.address +
             "' is not a host's IPv4 address (dotted quad, not 0.0.0.0, multicast "
             "or broadcast)");
  }
  ReadRoles(node["roles"], path + ".roles", &h);
  std::sort(h.agents.begin(), h.agents.end());
  if (node["clock"].IsDefined()) h.clock = ReadClock(node["clock"], path + ".clock");
  return h;
}

void InventoryReader::CheckSite(const YAML::Node& hosts_node, SiteInventory* s) {
  std::map<std::string, int> names;      // name → index
  std::map<std::string, int> addresses;  // address → index
  std::map<int, int> vehicle_host;       // vehicle → host index
  int monitors = 0;
  for (std::size_t i = 0; i < s->hosts.size(); ++i) {
    const SiteHost& h = s->hosts[i];
    const std::string key = "hosts[" + std::to_string(i) + "]";
    const int index = static_cast<int>(i);
    if (auto [it, fresh] = names.emplace(h.name, index); !fresh) {
      FailAt(h.line, key + ".name",
             "host name '" + h.name + "' is given twice (hosts[" + std::to_string(it->second) +
                 "] has it too)");
    }
    if (auto [it, fresh] = addresses.emplace(h.address, index); !fresh) {
      FailAt(h.line, key + ".address",
             "address " + h.address + " is given twice (host " + s->hosts[it->second].name +
                 " has it too)");
    }
    for (int v : h.agents) {
      if (v >= s->vehicles) {
        FailAt(h.line, key + ".roles",
               "vehicle " + std::to_string(v) + " is not in the scenario (its vehicles are 0.." +
                   std::to_string(s->vehicles - 1) + ")");
      }
      if (auto [it, fresh] = vehicle_host.emplace(v, index); !fresh) {
        FailAt(h.line, key + ".roles",
               "vehicle " + std::to_string(v) + " is given twice (host " +
                   s->hosts[it->second].name +
                   (it->second == index ? " lists it twice)" : " has it too)"));
      }
    }
    if (h.monitor) ++monitors;
    if (h.discovery_server && s->mode != DiscoveryMode::kServer) {
      FailAt(h.line, key + ".roles",
             std::string("host ") + h.name +
                 " has the role discovery_server but the discovery "
                 "mode is " +
                 ToString(s->mode) + " (mode server uses it)");
    }
  }
  std::vector<std::string> missing;
  for (int v = 0; v < s->vehicles; ++v) {
    if (vehicle_host.count(v) == 0) missing.push_back(std::to_string(v));
  }
  if (!missing.empty()) {
    Fail(hosts_node, "hosts",
         std::string(missing.size() == 1 ? "vehicle " : "vehicles ") + JoinNames(missing) +
             " of the scenario's " + std::to_string(s->vehicles) +
             " run on no host (give each one an agent role)");
  }
  if (monitors != 1) {
    Fail(hosts_node, "hosts",
         "exactly one host must have the role monitor (" + std::to_string(monitors) + " have)");
  }
  if (s->mode == DiscoveryMode::kServer) {
    auto it = names.find(s->server->host);
    if (it == names.end()) {
      FailAt(0, "discovery.server.host", "no host named '" + s->server->host + "' in hosts");
    }
    const SiteHost& h = s->hosts[it->second];
    if (!h.discovery_server) {
      FailAt(h.line, "discovery.server.host",
             "host " + h.name + " is the discovery server but lacks the role discovery_server");
    }
    for (const SiteHost& other : s->hosts) {
      if (other.discovery_server && other.name != h.name) {
        FailAt(other.line, "hosts",
               "host " + other.name + " has the role discovery_server but the server is " + h.name +
                   " (one server per site)");
      }
    }
  }
}

SiteInventory InventoryReader::Read(const YAML::Node& root) {
  if (!root.IsDefined() || root.IsNull()) FailAt(0, "", "the file is empty");
  CheckMap(root, "", {"site", "discovery", "run", "hosts"}, {"site", "discovery", "run", "hosts"});
  SiteInventory s;
  s.source = file();
  s.site = NonEmptyString(root["site"], "site");
  ReadDiscovery(root["discovery"], &s);
  ReadRun(root["run"], &s);
  const YAML::Node hosts = root["hosts"];
  if (!hosts.IsSequence() || hosts.size() == 0) Fail(hosts, "hosts", "expected a list of hosts");
  for (std::size_t i = 0; i < hosts.size(); ++i) {
    s.hosts.push_back(ReadHost(hosts[i], "hosts[" + std::to_string(i) + "]"));
  }
  CheckSite(hosts, &s);
  return s;
}

}  // namespace

const char* ToString(DiscoveryMode mode) {
  switch (mode) {
    case DiscoveryMode::kMulticast:
      return "multicast";
    case DiscoveryMode::kUnicast:
      return "unicast";
    case DiscoveryMode::kServer:
      return "server";
  }
  return "?";
}

int SiteHost::participants() const {
  return static_cast<int>(agents.size()) + (monitor ? 1 : 0) + (console ? 1 : 0) +
         (discovery_server ? 1 : 0);
}

const SiteHost& SiteInventory::host(const std::string& name) const {
  std::vector<std::string> names;
  for (const SiteHost& h : hosts) {
    if (h.name == name) return h;
    names.push_back(h.name);
  }
  throw InvalidArgument(source + ": no host '" + name + "' in the site " + site +
                        " (hosts: " + JoinNames(names) + ")");
}

const SiteHost& SiteInventory::server_host() const {
  if (!server) throw InvalidArgument(source + ": the site has no discovery server");
  return host(server->host);
}

int SiteInventory::agent_hosts() const {
  return static_cast<int>(std::count_if(hosts.begin(), hosts.end(),
                                        [](const SiteHost& h) { return !h.agents.empty(); }));
}

SiteError::SiteError(std::string file, int line, std::string key, const std::string& problem)
    : InvalidArgument(io::FormatFileError(file, line, key, problem)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)) {}

int ScenarioVehicleCount(const std::string& scenario_path) {
  return scenario::LoadScenarioFile(scenario_path).sim.platoon.vehicles();
}

bool IsHostIpv4(const std::string& text) {
  static const std::regex kQuad(R"((\d{1,3})\.(\d{1,3})\.(\d{1,3})\.(\d{1,3}))");
  std::smatch m;
  if (!std::regex_match(text, m, kQuad)) return false;
  int octet[4];
  for (int i = 0; i < 4; ++i) {
    octet[i] = std::stoi(m[i + 1].str());
    if (octet[i] > 255) return false;
  }
  if (octet[0] == 0) return false;    // 0.0.0.0/8: "this network"
  if (octet[0] >= 224) return false;  // multicast, reserved, broadcast
  return true;
}

SiteInventory ParseSiteInventory(const std::string& yaml_text, const std::string& source,
                                 const std::string& base_dir, VehicleCounter count_vehicles) {
  InventoryReader reader(source, base_dir, count_vehicles);
  return reader.Read(reader.Parse(yaml_text));
}

SiteInventory LoadSiteInventory(const std::string& path, VehicleCounter count_vehicles) {
  std::ifstream in(path);
  if (!in) throw SiteError(path, 0, "", "cannot read the inventory file");
  std::stringstream text;
  text << in.rdbuf();
  const std::string dir = std::filesystem::absolute(path).parent_path().string();
  return ParseSiteInventory(text.str(), path, dir, count_vehicles);
}

}  // namespace fdi::site
