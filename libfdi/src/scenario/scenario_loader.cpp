// Loads scenario files (schema: docs/FORMATS.md, "Scenario files"). Every value is read through
// ScenarioReader (an io::YamlReader), which records the line of each key, so that both
// parse-time errors and the range checks of SimulationConfig::Validate() can name the file, the
// line and the key.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "fdi/io/yaml_reader.hpp"
#include "fdi/scenario/scenario.hpp"

namespace fdi::scenario {
namespace {

using sim::Component;
using sim::FaultKind;
using sim::FaultSpec;
using sim::SpeedProfileSegment;

// The plain numeric keys of each section, with the field each sets: read from these tables
// and nowhere else (the allowed keys of a section are these plus the ones read on their own).
template <class T>
struct NumberKey {
  const char* name;
  double T::*field;
};
constexpr NumberKey<model::PlatoonParams> kPlatoonNumbers[] = {
    {"headway_s", &model::PlatoonParams::headway_s},
    {"min_gap_m", &model::PlatoonParams::min_gap_m},
    {"cruise_speed_m_s", &model::PlatoonParams::cruise_speed_m_s},
    {"wheel_radius_m", &model::PlatoonParams::wheel_radius_m},
    {"wheelbase_m", &model::PlatoonParams::wheelbase_m},
};
// Per-vehicle lists: a scalar stands for every vehicle.
constexpr struct {
  const char* name;
  std::vector<double> model::PlatoonParams::*field;
} kPlatoonLists[] = {
    {"length_m", &model::PlatoonParams::length_m},
    {"gains", &model::PlatoonParams::gains},
    {"engine_tau_s", &model::PlatoonParams::engine_tau_s},
};
constexpr NumberKey<model::GeoOrigin> kOriginNumbers[] = {
    {"lat_deg", &model::GeoOrigin::lat_deg},
    {"lon_deg", &model::GeoOrigin::lon_deg},
    {"heading_deg", &model::GeoOrigin::heading_deg},
};
constexpr NumberKey<sim::NoiseParams> kNoiseNumbers[] = {
    {"ir_m", &sim::NoiseParams::ir_m},
    {"wheel_rad_s", &sim::NoiseParams::wheel_rad_s},
    {"gyro_rad_s", &sim::NoiseParams::gyro_rad_s},
    {"accel_m_s2", &sim::NoiseParams::accel_m_s2},
    {"roadside_m", &sim::NoiseParams::roadside_m},
    {"gps_speed_m_s", &sim::NoiseParams::gps_speed_m_s},
    {"gps_rate_hz", &sim::NoiseParams::gps_rate_hz},
};

template <class Table>
std::vector<std::string> NamesOf(const Table& table, std::vector<std::string> more = {}) {
  for (const auto& k : table) more.emplace_back(k.name);
  return more;
}

// The keys of one section of kFdiKeys.
std::vector<std::string> FdiNames(const std::string& section, std::vector<std::string> more) {
  for (const FdiKey& k : kFdiKeys) {
    if (section == k.section) more.emplace_back(k.name);
  }
  return more;
}

class ScenarioReader : io::YamlReader {
 public:
  ScenarioReader(std::string source, const ScenarioOverrides& overrides)
      : io::YamlReader(std::move(source), Throwing<ScenarioError>()), overrides_(overrides) {}

  using io::YamlReader::Parse;
  Scenario Read(const YAML::Node& root);
  /// Re-raises a FieldError of a Validate() as a ScenarioError with the key's line.
  [[noreturn]] void RethrowWithLine(const FieldError& e) const;

 private:
  /// Reads the keys of `table` present in `map` into `target`.
  template <class T, class Table>
  void ReadNumbers(const YAML::Node& map, const std::string& path, const Table& table, T* target);

  void OptionalNumber(const YAML::Node& map, const std::string& path, const char* key, double* out);
  /// A scalar stands for every entry; a list must have exactly `count` entries.
  std::vector<double> PerEntry(const YAML::Node& node, const std::string& key, int count,
                               const std::string& what) const;

  void ReadPlatoon(const YAML::Node& node, Scenario* s);
  void ReadNoise(const YAML::Node& node, Scenario* s);
  void ReadLeader(const YAML::Node& node, Scenario* s);
  void ReadRoad(const YAML::Node& node, Scenario* s);
  void ReadInitial(const YAML::Node& node, Scenario* s);
  void ReadFaults(const YAML::Node& node, Scenario* s);
  void ReadFdi(const YAML::Node& node, Scenario* s);
  void ReadRadio(const YAML::Node& node, Scenario* s);

  ScenarioOverrides overrides_;
};

template <class T, class Table>
void ScenarioReader::ReadNumbers(const YAML::Node& map, const std::string& path, const Table& table,
                                 T* target) {
  for (const auto& k : table) OptionalNumber(map, path, k.name, &(target->*k.field));
}

void ScenarioReader::OptionalNumber(const YAML::Node& map, const std::string& path, const char* key,
                                    double* out) {
  const YAML::Node n = map[key];
  if (n.IsDefined()) *out = Number(n, Join(path, key));
}

std::vector<double> ScenarioReader::PerEntry(const YAML::Node& node, const std::string& key,
                                             int count, const std::string& what) const {
  if (node.IsScalar()) return std::vector<double>(count, Number(node, key));
  if (!node.IsSequence()) Fail(node, key, "expected a number or a list of numbers");
  if (static_cast<int>(node.size()) != count) {
    std::ostringstream os;
    os << "has " << node.size() << " entries but there are " << count << " " << what;
    if (overrides_.vehicles) os << " (--vehicles " << *overrides_.vehicles << ")";
    Fail(node, key, os.str());
  }
  std::vector<double> out;
  for (size_t i = 0; i < node.size(); ++i) {
    out.push_back(Number(node[i], key + "[" + std::to_string(i) + "]"));
  }
  return out;
}

void ScenarioReader::ReadPlatoon(const YAML::Node& node, Scenario* s) {
  CheckMap(node, "platoon",
           NamesOf(kPlatoonNumbers, NamesOf(kPlatoonLists, {"vehicles", "origin"})));
  const YAML::Node vehicles = Required(node, "platoon", "vehicles");
  std::int64_t n = Integer(vehicles, "platoon.vehicles");
  if (overrides_.vehicles) n = *overrides_.vehicles;
  if (n < 2 || n > 10000) {
    std::string from = overrides_.vehicles ? " (--vehicles)" : "";
    Fail(vehicles, "platoon.vehicles",
         "must be between 2 and 10000" + from + ", got " + std::to_string(n));
  }
  model::PlatoonParams& p = s->sim.platoon;
  p = model::PlatoonParams::Uniform(static_cast<int>(n));
  const int count = static_cast<int>(n);
  for (const auto& list : kPlatoonLists) {
    if (const YAML::Node v = node[list.name]) {
      p.*list.field = PerEntry(v, Join("platoon", list.name), count, "vehicles");
    }
  }
  ReadNumbers(node, "platoon", kPlatoonNumbers, &p);
  if (const YAML::Node o = node["origin"]) {
    CheckMap(o, "platoon.origin", NamesOf(kOriginNumbers));
    ReadNumbers(o, "platoon.origin", kOriginNumbers, &p.origin);
  }
}

void ScenarioReader::ReadNoise(const YAML::Node& node, Scenario* s) {
  CheckMap(node, "noise", NamesOf(kNoiseNumbers));
  ReadNumbers(node, "noise", kNoiseNumbers, &s->sim.noise);
}

void ScenarioReader::ReadLeader(const YAML::Node& node, Scenario* s) {
  CheckMap(node, "leader", {"profile"});
  const YAML::Node profile = node["profile"];
  if (!profile) return;
  if (!profile.IsSequence()) Fail(profile, "leader.profile", "expected a list of segments");
  for (size_t i = 0; i < profile.size(); ++i) {
    const std::string path = "leader.profile[" + std::to_string(i) + "]";
    const YAML::Node seg = profile[i];
    if (!seg.IsMap()) Fail(seg, path, "expected a map with a 'kind'");
    const std::string kind = String(Required(seg, path, "kind"), path + ".kind");
    SpeedProfileSegment out;
    if (kind == "speed_dip") {
      CheckMap(seg, path, {"kind", "start_s", "duration_s", "depth_m_s"});
      out.kind = SpeedProfileSegment::Kind::kSpeedDip;
      out.duration_s = Number(Required(seg, path, "duration_s"), path + ".duration_s");
      out.magnitude = Number(Required(seg, path, "depth_m_s"), path + ".depth_m_s");
    } else if (kind == "step") {
      CheckMap(seg, path, {"kind", "start_s", "delta_m_s"});
      out.kind = SpeedProfileSegment::Kind::kStep;
      out.magnitude = Number(Required(seg, path, "delta_m_s"), path + ".delta_m_s");
    } else if (kind == "sinusoid") {
      CheckMap(seg, path, {"kind", "start_s", "duration_s", "amplitude_m_s", "period_s"});
      out.kind = SpeedProfileSegment::Kind::kSinusoid;
      out.duration_s = Number(Required(seg, path, "duration_s"), path + ".duration_s");
      out.magnitude = Number(Required(seg, path, "amplitude_m_s"), path + ".amplitude_m_s");
      out.period_s = Number(Required(seg, path, "period_s"), path + ".period_s");
    } else {
      Fail(seg["kind"], path + ".kind",
           "unknown profile kind '" + kind + "' (expected speed_dip, step or sinusoid)");
    }
    out.start_s = Number(Required(seg, path, "start_s"), path + ".start_s");
    s->sim.leader_profile.push_back(out);
  }
}

void ScenarioReader::ReadRoad(const YAML::Node& node, Scenario* s) {
  if (!node.IsSequence()) Fail(node, "road", "expected a list of arcs");
  for (size_t i = 0; i < node.size(); ++i) {
    const std::string path = "road[" + std::to_string(i) + "]";
    CheckMap(node[i], path, {"start_m", "length_m", "curvature_1_m"});
    sim::RoadArc arc;
    arc.start_m = Number(Required(node[i], path, "start_m"), path + ".start_m");
    arc.length_m = Number(Required(node[i], path, "length_m"), path + ".length_m");
    arc.curvature_1_m = Number(Required(node[i], path, "curvature_1_m"), path + ".curvature_1_m");
    s->sim.road.push_back(arc);
  }
}

void ScenarioReader::ReadInitial(const YAML::Node& node, Scenario* s) {
  CheckMap(node, "initial", {"gap_error_m", "speed_error_m_s"});
  const int n = s->sim.platoon.vehicles();
  if (node["gap_error_m"]) {
    s->sim.initial_gap_error_m =
        PerEntry(node["gap_error_m"], "initial.gap_error_m", n - 1, "spacings");
  }
  if (node["speed_error_m_s"]) {
    s->sim.initial_speed_error_m_s =
        PerEntry(node["speed_error_m_s"], "initial.speed_error_m_s", n, "vehicles");
  }
}

void ScenarioReader::ReadFaults(const YAML::Node& node, Scenario* s) {
  if (!node.IsSequence()) Fail(node, "faults", "expected a list of faults");
  for (size_t i = 0; i < node.size(); ++i) {
    const std::string path = "faults[" + std::to_string(i) + "]";
    const YAML::Node f = node[i];
    CheckMap(f, path, {"vehicle", "component", "kind", "value", "start_s", "end_s"});
    FaultSpec spec;
    spec.vehicle = static_cast<int>(Integer(Required(f, path, "vehicle"), path + ".vehicle"));
    const YAML::Node comp = Required(f, path, "component");
    const auto component = sim::ParseComponent(String(comp, path + ".component"));
    if (!component) {
      Fail(comp, path + ".component",
           "unknown component '" + comp.Scalar() + "' (expected one of: " + sim::ComponentNames() +
               ")");
    }
    spec.component = *component;
    const YAML::Node kind_node = Required(f, path, "kind");
    const auto kind = sim::ParseFaultKind(String(kind_node, path + ".kind"));
    if (!kind) {
      Fail(kind_node, path + ".kind",
           "unknown fault kind '" + kind_node.Scalar() +
               "' (expected one of: " + sim::FaultKindNames() + ")");
    }
    spec.kind = *kind;
    if (f["value"]) spec.value = Number(f["value"], path + ".value");
    spec.start_s = Number(Required(f, path, "start_s"), path + ".start_s");
    if (f["end_s"]) spec.end_s = Number(f["end_s"], path + ".end_s");
    s->sim.faults.push_back(spec);
  }
}

void ScenarioReader::ReadFdi(const YAML::Node& node, Scenario* s) {
  CheckMap(node, "fdi", FdiNames("fdi", {"component"}));
  FdiParams& p = s->fdi;
  const YAML::Node component = node["component"];
  if (component) CheckMap(component, "fdi.component", FdiNames("fdi.component", {}));
  for (const FdiKey& k : kFdiKeys) {
    const YAML::Node map = std::string(k.section) == "fdi" ? node : component;
    if (!map || !map[k.name]) continue;
    const std::string key = Join(k.section, k.name);
    if (k.field != nullptr) {
      p.*k.field = Number(map[k.name], key);
    } else {  // confirm_samples, the one integer
      const std::int64_t c = Integer(map[k.name], key);
      if (c < 1 || c > 100000) Fail(map[k.name], key, "must be in [1, 100000]");
      p.confirm_samples = static_cast<int>(c);
    }
  }
}

void ScenarioReader::ReadRadio(const YAML::Node& node, Scenario* s) {
  CheckMap(node, "radio", {"preset", "rsu", "range_m", "shadowing_db", "seed"});
  RadioSetting r;
  const YAML::Node preset = Required(node, "radio", "preset");
  r.preset = String(preset, "radio.preset");
  const std::vector<std::string> presets = RadioPresetNames();
  if (std::find(presets.begin(), presets.end(), r.preset) == presets.end()) {
    std::string known;
    for (const std::string& p : presets) known += (known.empty() ? "" : ", ") + p;
    Fail(preset, "radio.preset",
         "unknown preset '" + r.preset + "' (expected one of: " + known + ")");
  }
  const YAML::Node rsu = Required(node, "radio", "rsu");
  CheckMap(rsu, "radio.rsu", {"x_m", "y_m"});
  r.rsu_x_m = Number(Required(rsu, "radio.rsu", "x_m"), "radio.rsu.x_m");
  r.rsu_y_m = Number(Required(rsu, "radio.rsu", "y_m"), "radio.rsu.y_m");
  for (const auto& [key, value] : {std::pair{"x_m", r.rsu_x_m}, std::pair{"y_m", r.rsu_y_m}}) {
    if (std::abs(value) > 1e7) Fail(rsu[key], Join("radio.rsu", key), "must be within ±1e7 m");
  }
  if (const YAML::Node range = node["range_m"]) {
    r.range_m = Number(range, "radio.range_m");
    if (!(*r.range_m > 0.0 && *r.range_m <= 1e5)) {
      Fail(range, "radio.range_m", "must be in (0, 100000] m");
    }
  }
  if (const YAML::Node sigma = node["shadowing_db"]) {
    r.shadowing_db = Number(sigma, "radio.shadowing_db");
    if (!(*r.shadowing_db >= 0.0 && *r.shadowing_db <= 20.0)) {
      Fail(sigma, "radio.shadowing_db", "must be in [0, 20] dB");
    }
  }
  if (const YAML::Node seed = node["seed"]) {
    const std::int64_t v = Integer(seed, "radio.seed");
    if (v < 0) Fail(seed, "radio.seed", "must be non-negative");
    r.seed = static_cast<std::uint64_t>(v);
  }
  s->radio = r;
}

Scenario ScenarioReader::Read(const YAML::Node& root) {
  if (!root.IsDefined() || root.IsNull()) FailAt(0, "", "the scenario is empty");
  CheckMap(root, "",
           {"name", "duration_s", "period_s", "seed", "platoon", "noise", "leader", "road",
            "initial", "faults", "fdi", "radio"});
  Scenario s;
  s.source = file();
  s.name = String(Required(root, "", "name"), "name");
  s.sim.duration_s = Number(Required(root, "", "duration_s"), "duration_s");
  s.sim.period_s = Number(Required(root, "", "period_s"), "period_s");
  const YAML::Node seed = Required(root, "", "seed");
  const std::int64_t seed_value = Integer(seed, "seed");
  if (seed_value < 0) Fail(seed, "seed", "must be non-negative");
  s.sim.seed = overrides_.seed ? *overrides_.seed : static_cast<std::uint64_t>(seed_value);
  ReadPlatoon(Required(root, "", "platoon"), &s);
  if (root["noise"]) ReadNoise(root["noise"], &s);
  if (root["leader"]) ReadLeader(root["leader"], &s);
  if (root["road"]) ReadRoad(root["road"], &s);
  if (root["initial"]) ReadInitial(root["initial"], &s);
  if (root["faults"]) ReadFaults(root["faults"], &s);
  if (root["fdi"]) ReadFdi(root["fdi"], &s);
  if (root["radio"]) ReadRadio(root["radio"], &s);
  return s;
}

void ScenarioReader::RethrowWithLine(const FieldError& e) const {
  // The line of the longest recorded prefix of the field's path ("platoon.gains[2]" →
  // "platoon.gains").
  FailAt(KeyLine(e.field()), e.field(), e.problem());
}

Scenario ParseWith(ScenarioReader& reader, const YAML::Node& root, const std::string& source) {
  Scenario s;
  try {
    s = reader.Read(root);
  } catch (const YAML::Exception& e) {
    // What the reader's own checks did not foresee (a conversion of an odd node): still bad
    // input, with the line yaml-cpp knows.
    throw ScenarioError(source, e.mark.is_null() ? 0 : e.mark.line + 1, "", e.msg);
  }
  try {
    s.sim.Validate();
    s.fdi.Validate();
  } catch (const FieldError& e) {
    reader.RethrowWithLine(e);
  }
  return s;
}

}  // namespace

Scenario ParseScenario(const std::string& yaml_text, const std::string& source,
                       const ScenarioOverrides& overrides) {
  ScenarioReader reader(source, overrides);
  const YAML::Node root = reader.Parse(yaml_text);
  return ParseWith(reader, root, source);
}

Scenario LoadScenarioFile(const std::string& path, const ScenarioOverrides& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ScenarioError(path, 0, "", "is a directory, not a scenario file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, 0, "", "cannot open the scenario file");
  // Read at most one byte more than the limit: the size of a pipe or a device is unknown.
  std::string text(kMaxScenarioFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw ScenarioError(path, 0, "", "cannot read the scenario file");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxScenarioFileBytes) {
    throw ScenarioError(path, 0, "",
                        "the scenario file is larger than 1 MiB (" +
                            std::to_string(kMaxScenarioFileBytes) +
                            " bytes), the most a scenario may have");
  }
  return ParseScenario(text, path, overrides);
}

}  // namespace fdi::scenario
