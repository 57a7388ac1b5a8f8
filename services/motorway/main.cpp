// fdi_motorway: reads a motorway file (deploy/motorways/*.yaml): checks it and prints, per
// platoon, which RSU hears it and which is responsible for it, its handovers and its coverage
// gaps. See README.md.
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "fdi/common/exit_status.hpp"
#include "fdi/io/file_error.hpp"
#include "motorway_file.hpp"
#include "motorway_plan.hpp"

namespace {

using fdi::motorway::Motorway;

std::string Seconds(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

int Check(const std::string& file) {
  const Motorway m = fdi::motorway::LoadMotorway(file);
  std::cout << "motorway " << m.name << ": " << m.road_length_m << " m, " << m.rsus.size()
            << " RSUs, " << m.platoons.size() << " platoons, " << m.faults.size()
            << " faults, channel " << m.channel << ", " << m.duration_s << " s\n";
  for (const auto& r : m.rsus) {
    std::cout << "  rsu " << r.name << " at " << r.position_m << " m, range " << r.range_m
              << " m, host " << r.host << "\n";
  }
  for (const auto& p : m.platoons) {
    std::cout << "  platoon " << p.platoon << ": " << p.vehicles << " vehicles from " << p.start_m
              << " m, " << p.scenario << "\n";
  }
  for (const auto& f : m.faults) {
    std::cout << "  fault platoon " << f.platoon << " vehicle " << f.vehicle << " " << f.component
              << " " << f.kind << " from " << Seconds(f.start_s) << " s";
    if (f.at_m) std::cout << " (its leader at " << *f.at_m << " m)";
    std::cout << "\n";
  }
  return fdi::kExitOk;
}

int Plan(const std::string& file, bool json, double step_s) {
  const Motorway m = fdi::motorway::LoadMotorway(file);
  const auto plans = fdi::motorway::PlanMotorway(m, step_s);
  if (json) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& p : plans) {
      nlohmann::json j{{"platoon", p.platoon}};
      for (const auto& r : p.timeline) {
        j["timeline"].push_back({{"rsu", r.rsu}, {"from_s", r.when.from_s}, {"to_s", r.when.to_s}});
      }
      j["handovers"] = nlohmann::json::array();
      for (const auto& h : p.handovers) {
        j["handovers"].push_back({{"from", h.from},
                                  {"to", h.to},
                                  {"t_s", h.t_s},
                                  {"overlap_s", h.overlap_s},
                                  {"gap_s", h.gap_s}});
      }
      j["gaps"] = nlohmann::json::array();
      for (const auto& g : p.gaps) j["gaps"].push_back({{"from_s", g.from_s}, {"to_s", g.to_s}});
      out.push_back(j);
    }
    std::cout << out.dump(2) << "\n";
    return fdi::kExitOk;
  }
  for (const auto& p : plans) {
    std::cout << "platoon " << p.platoon << ":\n";
    for (const auto& r : p.timeline) {
      std::cout << "  " << Seconds(r.when.from_s) << "-" << Seconds(r.when.to_s) << " s  "
                << (r.rsu.empty() ? "(gap: no RSU hears every vehicle)" : r.rsu) << "\n";
    }
    for (const auto& h : p.handovers) {
      std::cout << "  handover " << h.from << " -> " << h.to << " at " << Seconds(h.t_s) << " s";
      if (h.gap_s > 0.0) {
        std::cout << " after a gap of " << Seconds(h.gap_s) << " s\n";
      } else {
        std::cout << ", overlap " << Seconds(h.overlap_s) << " s\n";
      }
    }
  }
  return fdi::kExitOk;
}

// Per platoon, its scenario with the motorway's faults instead of its own and the motorway's
// duration (what its agents run), as DIR/platoon_P.yaml; one line per platoon and RSU for
// launchers: "platoon P VEHICLES FILE" and "rsu NAME HOST".
int Scenarios(const std::string& file, const std::string& out_dir) {
  const Motorway m = fdi::motorway::LoadMotorway(file);
  std::filesystem::create_directories(out_dir);
  for (const auto& p : m.platoons) {
    YAML::Node scenario = YAML::LoadFile(p.scenario);
    scenario["duration_s"] = m.duration_s;
    YAML::Node faults(YAML::NodeType::Sequence);
    for (const auto& f : m.faults) {
      if (f.platoon != p.platoon) continue;
      YAML::Node n;
      n["vehicle"] = f.vehicle;
      n["component"] = f.component;
      n["kind"] = f.kind;
      if (f.value) n["value"] = *f.value;
      n["start_s"] = f.start_s;
      faults.push_back(n);
    }
    scenario["faults"] = faults;
    const std::string path = out_dir + "/platoon_" + std::to_string(p.platoon) + ".yaml";
    std::ofstream out(path);
    out << "# " << p.scenario << " on motorway " << m.name << " (" << file
        << "): its faults are the motorway's\n"
        << YAML::Dump(scenario) << "\n";
    if (!out) throw fdi::io::FileError(path, 0, "", "cannot be written");
    std::cout << "platoon " << p.platoon << " " << p.vehicles << " " << path << "\n";
  }
  for (const auto& r : m.rsus) std::cout << "rsu " << r.name << " " << r.host << "\n";
  return fdi::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "fdi_motorway: reads a motorway file (deploy/motorways/*.yaml): a road, its roadside\n"
      "units and the platoons that drive it. Exit status 0, 1 failure, 2 bad input (the message\n"
      "names the file, the line and the key)."};
  app.require_subcommand(1);
  std::string file;
  bool json = false;
  double step_s = 0.01;
  int rc = fdi::kExitOk;
  const auto report = [](const std::string& m) { std::cerr << "fdi_motorway: " << m << "\n"; };

  CLI::App* check = app.add_subcommand("check", "check a motorway file and print what it holds");
  check->add_option("file", file, "motorway file")->required();
  check->callback([&] { rc = fdi::RunReportingErrors([&] { return Check(file); }, report); });

  CLI::App* plan = app.add_subcommand(
      "plan",
      "print per platoon who is responsible for it over the run (the RSU that began to hear\n"
      "every vehicle last, kept while it hears them all; a gap where none does), its handovers\n"
      "with their overlap and the gaps");
  plan->add_option("file", file, "motorway file")->required();
  plan->add_flag("--json", json, "the plan as JSON");
  plan->add_option("--step", step_s, "sampling step of the road positions [s] (default 0.01)")
      ->check(CLI::PositiveNumber);
  plan->callback(
      [&] { rc = fdi::RunReportingErrors([&] { return Plan(file, json, step_s); }, report); });

  std::string out_dir;
  CLI::App* scenarios = app.add_subcommand(
      "scenarios",
      "write each platoon's scenario with the motorway's faults (instead of its own) and\n"
      "duration, DIR/platoon_P.yaml, and print for launchers one line per platoon\n"
      "(platoon P VEHICLES FILE) and per RSU (rsu NAME HOST)");
  scenarios->add_option("file", file, "motorway file")->required();
  scenarios->add_option("--out", out_dir, "folder of the scenarios")->required();
  scenarios->callback(
      [&] { rc = fdi::RunReportingErrors([&] { return Scenarios(file, out_dir); }, report); });

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? fdi::kExitOk : fdi::kExitBadInput;
  }
  return rc;
}
