#pragma once

#include <string>
#include <vector>

#include "site_inventory.hpp"

namespace fdi::site {

/// The participant profile every service of a site host runs with (--profile).
inline constexpr const char* kSiteProfileName = "site";

/// The GUID prefix of fast-discovery-server -i `id`: 44.53.<id>.5f.45.50.52.4f.53.49.4d.41.
std::string DiscoveryServerPrefix(int id);

/// The Fast DDS XML profiles file for the services of `host` (profile kSiteProfileName):
/// UDPv4 only on the host's inventory address (no shared memory: the lab's namespaces would be
/// bypassed, and it is what crosses machines); discovery by the site's mode: multicast SPDP;
/// initial peers at every host's address (unicast; maxInitialPeersRange covers the host that
/// runs the most participants); or CLIENT of the site's Discovery Server at its address and
/// port (server). Lease 10 s, announcements every 1 s after 20 at 0.1 s, as the shipped
/// profiles. `profile_name` names the participant profile (and, with "_udp", its transport).
std::string ParticipantProfileXml(const SiteInventory& site, const SiteHost& host,
                                  const std::string& profile_name = kSiteProfileName);

/// The command line that starts the site's Discovery Server on its host:
/// fast-discovery-server -i ID -l ADDRESS -p PORT (the binary itself, not the `fastdds`
/// wrapper, which does not pass SIGTERM on). Mode server only.
std::vector<std::string> DiscoveryServerCommand(const SiteInventory& site);

/// What `host` runs, one line each, in start order: "discovery_server CMD...", "console",
/// "monitor", "agent I" (for launchers).
std::vector<std::string> HostProcesses(const SiteInventory& site, const SiteHost& host);

}  // namespace fdi::site
