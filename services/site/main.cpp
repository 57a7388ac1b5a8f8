// fdi_site: reads a site inventory (deploy/sites/*.yaml) for the launchers: checks it, lists
// its hosts, says what one host runs and writes that host's Fast DDS profile. See README.md.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "fdi/common/exit_status.hpp"
#include "site_inventory.hpp"
#include "site_profile.hpp"

namespace {

using fdi::site::SiteInventory;

std::string Number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.15g", v);
  return buffer;
}

int Check(const std::string& file) {
  const SiteInventory s = fdi::site::LoadSiteInventory(file);
  std::cout << "site " << s.site << ": " << s.hosts.size() << " hosts, " << s.vehicles
            << " vehicles, discovery " << ToString(s.mode);
  if (s.server) {
    std::cout << " (server on " << s.server->host << ", " << s.server_host().address << ":"
              << s.server->port << ")";
  }
  std::cout << "\n";
  for (const auto& h : s.hosts) {
    std::string roles;
    for (const std::string& p : fdi::site::HostProcesses(s, h)) {
      // "discovery_server fast-discovery-server ...": the role, not its command line.
      roles += (roles.empty() ? "" : ", ") + p.substr(0, p.find(" fast-discovery-server"));
    }
    std::cout << "  " << h.name << " " << h.address << ": " << roles << "\n";
  }
  return fdi::kExitOk;
}

int Hosts(const std::string& file) {
  const SiteInventory s = fdi::site::LoadSiteInventory(file);
  for (const auto& h : s.hosts) std::cout << h.name << " " << h.address << "\n";
  return fdi::kExitOk;
}

// The lab's clock faults: "NAME OFFSET_MS DRIFT_PPM STEP_MS STEP_AT_S" ("- -" without a step)
// per host that has one (deploy/netlab.sh up --site gives them to its hosts).
int Clocks(const std::string& file) {
  const SiteInventory s = fdi::site::LoadSiteInventory(file);
  for (const auto& h : s.hosts) {
    if (!h.clock) continue;
    std::cout << h.name << " " << Number(h.clock->offset_ms) << " " << Number(h.clock->drift_ppm)
              << " "
              << (h.clock->step ? Number(h.clock->step->ms) + " " + Number(h.clock->step->at_s)
                                : std::string("- -"))
              << "\n";
  }
  return fdi::kExitOk;
}

int Plan(const std::string& file, const std::string& host_name) {
  const SiteInventory s = fdi::site::LoadSiteInventory(file);
  const auto& h = s.host(host_name);
  std::cout << "site " << s.site << "\n"
            << "host " << h.name << " " << h.address << "\n"
            << "discovery " << ToString(s.mode);
  if (s.server) std::cout << " " << s.server_host().address << ":" << s.server->port;
  std::cout << "\n"
            << "scenario " << s.run.scenario << "\n"
            << "vehicles " << s.vehicles << "\n"
            << "time_scale " << Number(s.run.time_scale) << "\n"
            << "duration_s " << (s.run.duration_s ? Number(*s.run.duration_s) : "scenario") << "\n"
            << "domain " << s.run.domain << "\n"
            << "epoch_unix_ms "
            << (s.run.epoch_unix_ms ? std::to_string(*s.run.epoch_unix_ms) : "none") << "\n"
            << "agent_hosts " << s.agent_hosts() << "\n"
            << "profile " << fdi::site::kSiteProfileName << "\n";
  for (const std::string& p : fdi::site::HostProcesses(s, h)) std::cout << "process " << p << "\n";
  return fdi::kExitOk;
}

int Profile(const std::string& file, const std::string& host_name, const std::string& out) {
  const SiteInventory s = fdi::site::LoadSiteInventory(file);
  const std::string xml = fdi::site::ParticipantProfileXml(s, s.host(host_name));
  if (out.empty()) {
    std::cout << xml;
    return fdi::kExitOk;
  }
  std::ofstream f(out);
  f << xml;
  f.close();
  if (!f) throw std::runtime_error("cannot write " + out);
  return fdi::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "fdi_site: reads a site inventory (deploy/sites/*.yaml) for deploy/run.sh --site and\n"
      "deploy/netlab.sh up --site. Exit status 0, 1 failure, 2 bad input (the message names the\n"
      "file, the line and the key)."};
  app.require_subcommand(1);
  std::string file;
  std::string host;
  std::string out;
  int rc = fdi::kExitOk;
  const auto report = [](const std::string& m) { std::cerr << "fdi_site: " << m << "\n"; };

  CLI::App* check = app.add_subcommand("check", "check an inventory and print its hosts' roles");
  check->add_option("file", file, "inventory file")->required();
  check->callback([&] { rc = fdi::RunReportingErrors([&] { return Check(file); }, report); });

  CLI::App* hosts = app.add_subcommand("hosts", "print \"NAME ADDRESS\" for each host");
  hosts->add_option("file", file, "inventory file")->required();
  hosts->callback([&] { rc = fdi::RunReportingErrors([&] { return Hosts(file); }, report); });

  CLI::App* clocks = app.add_subcommand("clocks",
                                        "print \"NAME OFFSET_MS DRIFT_PPM STEP_MS STEP_AT_S\" (\"- "
                                        "-\": no step) for each host with a\n"
                                        "clock fault (the lab's, netlab.sh up --site)");
  clocks->add_option("file", file, "inventory file")->required();
  clocks->callback([&] { rc = fdi::RunReportingErrors([&] { return Clocks(file); }, report); });

  CLI::App* plan = app.add_subcommand(
      "plan",
      "print what one host runs, a \"key value...\" line each: site, host NAME ADDRESS,\n"
      "discovery MODE [ADDRESS:PORT], scenario, vehicles, time_scale, duration_s (or\n"
      "'scenario'), domain, epoch_unix_ms (or 'none'), agent_hosts, profile, then one\n"
      "'process ...' per process in start order (discovery_server CMD..., console, monitor,\n"
      "agent I)");
  plan->add_option("file", file, "inventory file")->required();
  plan->add_option("--host", host, "host name")->required();
  plan->callback([&] { rc = fdi::RunReportingErrors([&] { return Plan(file, host); }, report); });

  CLI::App* profile =
      app.add_subcommand("profile", "write the Fast DDS XML profile (profile 'site') of one host");
  profile->add_option("file", file, "inventory file")->required();
  profile->add_option("--host", host, "host name")->required();
  profile->add_option("--out", out, "output file (default: stdout)");
  profile->callback(
      [&] { rc = fdi::RunReportingErrors([&] { return Profile(file, host, out); }, report); });

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? fdi::kExitOk : fdi::kExitBadInput;
  }
  return rc;
}
