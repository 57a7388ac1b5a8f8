#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fdi/common/error.hpp"

namespace fdi::site {

/// How the participants of a site find each other (docs/NETWORK.md, "Many machines").
enum class DiscoveryMode {
  kMulticast,  ///< SPDP multicast (239.255.0.1): one LAN that passes multicast.
  kUnicast,    ///< Initial peers: every host's address, no multicast needed.
  kServer,     ///< A Fast DDS Discovery Server (fast-discovery-server); clients need no multicast.
};

/// "multicast", "unicast", "server".
const char* ToString(DiscoveryMode mode);

/// The Discovery Server of a site in mode kServer. Defaults: port 11811, id 0.
struct DiscoveryServer {
  std::string host;  ///< The inventory host that runs it (role discovery_server).
  int port = 11811;  ///< UDP port it listens on.
  int id =
      0;  ///< fast-discovery-server -i: its GUID prefix is 44.53.<id>.5f.45.50.52.4f.53.49.4d.41.
};

/// A step of a host's clock: `ms` added at `at_s` seconds after the clock was set.
struct ClockStep {
  double ms = 0;
  double at_s = 0;
};

/// A clock fault of a host, for the lab only (`deploy/netlab.sh up --site` gives it to the
/// emulated host before anything runs there; docs/NETWORK.md, "Clock faults in the lab"); real
/// machines have their own clocks and deploy/run.sh ignores it. The limits are netlab.sh clock's.
struct HostClock {
  static constexpr double kMaxOffsetMs = 86400000;  ///< One day.
  static constexpr double kMaxDriftPpm = 10000;
  static constexpr double kMaxStepAtS = 86400;
  double offset_ms = 0;           ///< Ahead (> 0) or behind (< 0) the kernel's clock.
  double drift_ppm = 0;           ///< The offset grows by drift_ppm·1e-6 s per second.
  std::optional<ClockStep> step;  ///< An NTP-like step mid-run.
};

/// One machine of a site and the processes it runs.
struct SiteHost {
  std::string name;         ///< [a-z][a-z0-9-]*, at most 31 characters.
  std::string address;      ///< IPv4, the address the others reach it at.
  std::vector<int> agents;  ///< Vehicle indices of the vehicle_agents it runs (sorted).
  bool monitor = false;
  bool console = false;
  bool discovery_server = false;
  std::optional<HostClock> clock;  ///< The lab's clock fault of the host, if any.
  int line = 0;                    ///< Line of the host's entry in the file (1-based).

  /// The number of DDS participants it runs (the discovery server counted).
  int participants() const;
};

/// What every host runs with, so that they agree. Defaults: time_scale 1, duration the
/// scenario's, domain 0, no epoch (the launcher picks one when a single host runs agents).
struct SiteRun {
  std::string scenario;  ///< Absolute path (relative ones are taken from the inventory's folder).
  double time_scale = 1.0;
  std::optional<double> duration_s;
  int domain = 0;
  std::optional<std::int64_t> epoch_unix_ms;  ///< Tick 0, Unix ms, on every host.
};

/// A site inventory file (deploy/sites/*.yaml), loaded and checked.
struct SiteInventory {
  std::string site;
  std::string source;  ///< The file it came from.
  DiscoveryMode mode = DiscoveryMode::kMulticast;
  std::optional<DiscoveryServer> server;  ///< Set exactly in mode kServer.
  SiteRun run;
  int vehicles = 0;  ///< The scenario's vehicle count.
  std::vector<SiteHost> hosts;

  /// The host named `name`. @throws fdi::InvalidArgument naming the hosts there are.
  const SiteHost& host(const std::string& name) const;
  /// The host that runs the discovery server (mode kServer only).
  const SiteHost& server_host() const;
  /// How many hosts run at least one vehicle_agent.
  int agent_hosts() const;
};

/// An inventory that cannot be used as it is. what() reads "FILE:LINE: KEY: problem" (LINE is
/// omitted when unknown, KEY when the problem is the whole file's). Bad input: exit status 2.
class SiteError : public InvalidArgument {
 public:
  SiteError(std::string file, int line, std::string key, const std::string& problem);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

/// Counts the vehicles of a scenario file (the site's loader takes it from here so that tests
/// can stand in for it). @throws fdi::InvalidArgument (a scenario error).
using VehicleCounter = int (*)(const std::string& scenario_path);
int ScenarioVehicleCount(const std::string& scenario_path);

/// Reads and checks an inventory file. Every host name and address once, a known role list,
/// each of the scenario's vehicles 0..n-1 on exactly one host, one monitor, a discovery server
/// host exactly in mode server, known keys only.
/// @throws SiteError naming the file, the line and the key.
SiteInventory LoadSiteInventory(const std::string& path,
                                VehicleCounter count_vehicles = &ScenarioVehicleCount);

/// The same from YAML text; `source` names it in messages and relative scenario paths are taken
/// from `base_dir`.
SiteInventory ParseSiteInventory(const std::string& yaml_text, const std::string& source,
                                 const std::string& base_dir,
                                 VehicleCounter count_vehicles = &ScenarioVehicleCount);

/// Whether `text` is a dotted-quad IPv4 address usable as a host's (not 0.0.0.0, multicast or
/// broadcast).
bool IsHostIpv4(const std::string& text);

}  // namespace fdi::site
