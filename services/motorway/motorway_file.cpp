// Loads motorway files (schema: services/motorway/README.md). Every key is checked against the
// keys its section allows, and every problem names the file, the line and the key path.
#include "motorway_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>

#include "fdi/io/yaml_reader.hpp"
#include "fdi/scenario/radio_setting.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/sim/fault.hpp"

namespace fdi::motorway {
namespace {

class MotorwayReader : io::YamlReader {
 public:
  MotorwayReader(std::string source, std::string base_dir, ScenarioReader read)
      : io::YamlReader(std::move(source)), base_dir_(std::move(base_dir)), read_(read) {}

  using io::YamlReader::LoadFile;
  using io::YamlReader::Parse;
  Motorway Read(const YAML::Node& root);

 private:
  double Positive(const YAML::Node& node, const std::string& key) const;
  double OnRoad(const YAML::Node& node, const std::string& key, double length) const;
  Rsu ReadRsu(const YAML::Node& node, const std::string& path, double length);
  MotorwayPlatoon ReadPlatoon(const YAML::Node& node, const std::string& path, double length);
  std::vector<SpeedSegment> ReadSpeed(const YAML::Node& node, const std::string& path);
  MotorwayFault ReadFault(const YAML::Node& node, const std::string& path, const Motorway& m);

  std::string base_dir_;
  ScenarioReader read_;
};

double MotorwayReader::Positive(const YAML::Node& node, const std::string& key) const {
  const double v = Number(node, key);
  if (!(v > 0.0)) Fail(node, key, "must be > 0, got " + node.Scalar());
  return v;
}

double MotorwayReader::OnRoad(const YAML::Node& node, const std::string& key, double length) const {
  const double v = Number(node, key);
  if (v < 0.0 || v > length) {
    std::ostringstream range;
    range << "must be on the road (0.." << length << " m), got " << node.Scalar();
    Fail(node, key, range.str());
  }
  return v;
}

Rsu MotorwayReader::ReadRsu(const YAML::Node& node, const std::string& path, double length) {
  CheckMap(node, path, {"name", "position_m", "range_m", "host"},
           {"name", "position_m", "range_m"});
  static const std::regex kName("[a-z][a-z0-9_-]{0,30}");
  Rsu r;
  r.line = LineOf(node);
  r.name = NonEmptyString(node["name"], Join(path, "name"));
  if (!std::regex_match(r.name, kName)) {
    Fail(node["name"], Join(path, "name"),
         "must match [a-z][a-z0-9_-]* (at most 31 characters), got '" + r.name + "'");
  }
  r.position_m = OnRoad(node["position_m"], Join(path, "position_m"), length);
  r.range_m = Positive(node["range_m"], Join(path, "range_m"));
  r.host = node["host"] ? NonEmptyString(node["host"], Join(path, "host")) : r.name;
  return r;
}

std::vector<SpeedSegment> MotorwayReader::ReadSpeed(const YAML::Node& node,
                                                    const std::string& path) {
  std::vector<SpeedSegment> out;
  auto speed_of = [&](const YAML::Node& n, const std::string& key) {
    const double v = Number(n, key);
    if (v < 0.0) Fail(n, key, "must be ≥ 0 (the platoon drives one way), got " + n.Scalar());
    return v;
  };
  if (node.IsScalar()) {
    out.push_back({INFINITY, speed_of(node, path)});
    return out;
  }
  if (!node.IsSequence() || node.size() == 0) {
    Fail(node, path, "expected a speed [m/s] or a list of {until_s, speed_m_s}");
  }
  for (std::size_t k = 0; k < node.size(); ++k) {
    const std::string at = Index(path, k);
    const bool last = k + 1 == node.size();
    CheckMap(node[k], at, {"until_s", "speed_m_s"},
             last ? std::vector<std::string>{"speed_m_s"}
                  : std::vector<std::string>{"until_s", "speed_m_s"});
    SpeedSegment s;
    s.speed_m_s = speed_of(node[k]["speed_m_s"], Join(at, "speed_m_s"));
    s.until_s = node[k]["until_s"] ? Positive(node[k]["until_s"], Join(at, "until_s")) : INFINITY;
    if (!out.empty() && !(s.until_s > out.back().until_s)) {
      Fail(node[k]["until_s"], Join(at, "until_s"),
           "must be later than the segment before's until_s");
    }
    out.push_back(s);
  }
  out.back().until_s = INFINITY;  // the last segment lasts to the end
  return out;
}

MotorwayPlatoon MotorwayReader::ReadPlatoon(const YAML::Node& node, const std::string& path,
                                            double length) {
  CheckMap(node, path, {"platoon", "scenario", "start_m", "gap_m", "speed_m_s"},
           {"platoon", "scenario", "speed_m_s"});
  MotorwayPlatoon p;
  p.line = LineOf(node);
  p.platoon = static_cast<int>(Integer(node["platoon"], Join(path, "platoon"), 0, 1 << 30));
  const std::string scenario = NonEmptyString(node["scenario"], Join(path, "scenario"));
  const std::filesystem::path file(scenario);
  p.scenario = file.is_absolute()
                   ? scenario
                   : (std::filesystem::path(base_dir_) / file).lexically_normal().string();
  if (!std::filesystem::is_regular_file(p.scenario)) {
    Fail(node["scenario"], Join(path, "scenario"), "no such file: " + p.scenario);
  }
  ScenarioFacts facts;
  try {
    facts = read_(p.scenario);
  } catch (const InvalidArgument& e) {
    Fail(node["scenario"], Join(path, "scenario"), std::string("cannot be loaded: ") + e.what());
  }
  p.vehicles = facts.vehicles;
  p.start_m = node["start_m"] ? OnRoad(node["start_m"], Join(path, "start_m"), length) : 0.0;
  p.gap_m = node["gap_m"] ? Positive(node["gap_m"], Join(path, "gap_m")) : p.gap_m;
  p.speed = ReadSpeed(node["speed_m_s"], Join(path, "speed_m_s"));
  return p;
}

MotorwayFault MotorwayReader::ReadFault(const YAML::Node& node, const std::string& path,
                                        const Motorway& m) {
  CheckMap(node, path, {"platoon", "vehicle", "component", "kind", "value", "start_s", "at_m"},
           {"platoon", "vehicle", "component", "kind"});
  MotorwayFault f;
  f.line = LineOf(node);
  f.platoon = static_cast<int>(Integer(node["platoon"], Join(path, "platoon"), 0, 1 << 30));
  const auto p = std::find_if(m.platoons.begin(), m.platoons.end(),
                              [&](const MotorwayPlatoon& q) { return q.platoon == f.platoon; });
  if (p == m.platoons.end()) {
    Fail(node["platoon"], Join(path, "platoon"),
         "no such platoon in platoons: " + std::to_string(f.platoon));
  }
  f.vehicle = static_cast<int>(Integer(node["vehicle"], Join(path, "vehicle"), 0, p->vehicles - 1));
  f.component = NonEmptyString(node["component"], Join(path, "component"));
  if (!sim::ParseComponent(f.component)) {
    Fail(
        node["component"], Join(path, "component"),
        "unknown component '" + f.component + "' (expected one of: " + sim::ComponentNames() + ")");
  }
  f.kind = NonEmptyString(node["kind"], Join(path, "kind"));
  const auto kind = sim::ParseFaultKind(f.kind);
  if (!kind) Fail(node["kind"], Join(path, "kind"), "unknown fault kind '" + f.kind + "'");
  if (node["value"]) f.value = Number(node["value"], Join(path, "value"));
  const bool needs_value = *kind != sim::FaultKind::kStuck && *kind != sim::FaultKind::kDropout;
  if (needs_value && !f.value) Fail(node, Join(path, "value"), "a " + f.kind + " needs a value");
  if (static_cast<bool>(node["start_s"]) == static_cast<bool>(node["at_m"])) {
    Fail(node, path, "give exactly one of start_s and at_m");
  }
  if (node["start_s"]) {
    f.start_s = Number(node["start_s"], Join(path, "start_s"));
    if (f.start_s < 0.0 || f.start_s >= m.duration_s) {
      std::ostringstream range;
      range << "must be within the run (0.." << m.duration_s << " s), got "
            << node["start_s"].Scalar();
      Fail(node["start_s"], Join(path, "start_s"), range.str());
    }
  } else {
    f.at_m = OnRoad(node["at_m"], Join(path, "at_m"), m.road_length_m);
    f.start_s = p->LeaderReaches(*f.at_m);
    if (!(f.start_s < m.duration_s)) {
      Fail(node["at_m"], Join(path, "at_m"),
           "platoon " + std::to_string(f.platoon) + "'s leader does not reach it within the run");
    }
  }
  return f;
}

Motorway MotorwayReader::Read(const YAML::Node& root) {
  CheckMap(root, "",
           {"name", "road_length_m", "channel", "shadowing_db", "channel_seed", "duration_s",
            "rsus", "platoons", "faults"},
           {"name", "road_length_m", "channel", "rsus", "platoons"});
  Motorway m;
  m.source = file();
  m.name = NonEmptyString(root["name"], "name");
  m.road_length_m = Positive(root["road_length_m"], "road_length_m");
  m.channel = NonEmptyString(root["channel"], "channel");
  const std::vector<std::string> presets = scenario::RadioPresetNames();
  if (std::find(presets.begin(), presets.end(), m.channel) == presets.end()) {
    Fail(root["channel"], "channel",
         "unknown radio preset '" + m.channel + "' (expected one of: " + JoinNames(presets) + ")");
  }
  if (const YAML::Node sigma = root["shadowing_db"]) {
    const double v = Number(sigma, "shadowing_db");
    if (!(v >= 0.0 && v <= 20.0))
      Fail(sigma, "shadowing_db", "must be in 0..20 dB, got " + sigma.Scalar());
    m.shadowing_db = v;
  }
  if (const YAML::Node seed = root["channel_seed"]) {
    const double v = Number(seed, "channel_seed");
    if (!(v >= 0.0 && v <= 4294967295.0) || v != std::floor(v)) {
      Fail(seed, "channel_seed", "must be a whole number in 0..4294967295, got " + seed.Scalar());
    }
    m.channel_seed = static_cast<std::uint64_t>(v);
  }
  const YAML::Node rsus = root["rsus"];
  if (!rsus.IsSequence() || rsus.size() == 0) Fail(rsus, "rsus", "expected a list of RSUs");
  std::set<std::string> names;
  for (std::size_t k = 0; k < rsus.size(); ++k) {
    Rsu r = ReadRsu(rsus[k], Index("rsus", k), m.road_length_m);
    if (!names.insert(r.name).second) {
      Fail(rsus[k]["name"], Join(Index("rsus", k), "name"), "duplicated RSU name '" + r.name + "'");
    }
    m.rsus.push_back(std::move(r));
  }
  std::stable_sort(m.rsus.begin(), m.rsus.end(),
                   [](const Rsu& a, const Rsu& b) { return a.position_m < b.position_m; });
  const YAML::Node platoons = root["platoons"];
  if (!platoons.IsSequence() || platoons.size() == 0) {
    Fail(platoons, "platoons", "expected a list of platoons");
  }
  std::set<int> ids;
  double longest = 0.0;
  for (std::size_t k = 0; k < platoons.size(); ++k) {
    MotorwayPlatoon p = ReadPlatoon(platoons[k], Index("platoons", k), m.road_length_m);
    if (!ids.insert(p.platoon).second) {
      Fail(platoons[k]["platoon"], Join(Index("platoons", k), "platoon"),
           "duplicated platoon id " + std::to_string(p.platoon));
    }
    longest = std::max(longest, read_(p.scenario).duration_s);
    m.platoons.push_back(std::move(p));
  }
  m.duration_s = root["duration_s"] ? Positive(root["duration_s"], "duration_s") : longest;
  if (const YAML::Node faults = root["faults"]) {
    if (!faults.IsSequence()) Fail(faults, "faults", "expected a list of faults");
    for (std::size_t k = 0; k < faults.size(); ++k) {
      m.faults.push_back(ReadFault(faults[k], Index("faults", k), m));
    }
  }
  return m;
}

}  // namespace

double MotorwayPlatoon::PositionAt(int vehicle, double t_s) const {
  double s = start_m, from = 0.0;
  for (const SpeedSegment& seg : speed) {
    const double until = std::min(seg.until_s, t_s);
    if (until > from) s += seg.speed_m_s * (until - from);
    from = seg.until_s;
    if (from >= t_s) break;
  }
  return s - gap_m * vehicle;
}

double MotorwayPlatoon::LeaderReaches(double position_m) const {
  if (position_m <= start_m) return 0.0;
  double s = start_m, from = 0.0;
  for (const SpeedSegment& seg : speed) {
    // A stopped segment (speed 0, possibly to the end) moves the leader nowhere.
    const double end = seg.speed_m_s > 0.0 ? s + seg.speed_m_s * (seg.until_s - from) : s;
    if (seg.speed_m_s > 0.0 && end >= position_m) return from + (position_m - s) / seg.speed_m_s;
    s = end;
    from = seg.until_s;
  }
  return NAN;
}

const MotorwayPlatoon& Motorway::platoon(int id) const {
  for (const MotorwayPlatoon& p : platoons) {
    if (p.platoon == id) return p;
  }
  throw InvalidArgument("motorway " + name + " has no platoon " + std::to_string(id));
}

ScenarioFacts ReadScenarioFacts(const std::string& scenario_path) {
  const scenario::Scenario s = scenario::LoadScenarioFile(scenario_path);
  return {s.sim.platoon.vehicles(), s.sim.duration_s};
}

Motorway ParseMotorway(const std::string& yaml_text, const std::string& source,
                       const std::string& base_dir, ScenarioReader read) {
  MotorwayReader reader(source, base_dir, read);
  return reader.Read(reader.Parse(yaml_text));
}

Motorway LoadMotorway(const std::string& path, ScenarioReader read) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  MotorwayReader reader(path, dir.empty() ? "." : dir, read);
  return reader.Read(reader.LoadFile());
}

}  // namespace fdi::motorway
