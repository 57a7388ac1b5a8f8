#include "campaign.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <set>
#include <sstream>
#include <tuple>

#include "diagnosis_run.hpp"
#include "evaluation.hpp"
#include "fdi/common/error.hpp"
#include "fdi/io/yaml_scalars.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/sim/simulation_config.hpp"

namespace fdi::cli {

namespace {

std::string Number(double x) {
  if (std::isnan(x)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

// The campaign file's reader: every mistake names the file, the line and the key.
class CampaignReader {
 public:
  explicit CampaignReader(std::string path) : path_(std::move(path)) {}

  Campaign Read() {
    YAML::Node root;
    try {
      root = YAML::LoadFile(path_);
    } catch (const YAML::BadFile&) {
      throw InvalidArgument(path_ + ": cannot be read");
    } catch (const YAML::Exception& e) {
      throw InvalidArgument(
          io::FormatFileError(path_, e.mark.line + 1, "", "not YAML (" + e.msg + ")"));
    }
    if (!root.IsMap()) Fail(root, "", "a campaign is a map (scenarios, faults, seeds, ...)");
    static const std::set<std::string> kKeys{
        "name",         "scenarios",   "vehicles",   "detectors", "threshold_scales",
        "gain_spreads", "seeds",       "duration_s", "horizon_s", "faults",
        "sample",       "sample_seed", "comment"};
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      if (kKeys.count(key) == 0) {
        Fail(kv.first, key,
             "unknown key (name, scenarios, vehicles, detectors, threshold_scales, "
             "gain_spreads, seeds, duration_s, horizon_s, faults, sample, sample_seed, comment)");
      }
    }
    Campaign c;
    c.file = path_;
    c.name =
        root["name"] ? Text(root["name"], "name") : std::filesystem::path(path_).stem().string();
    if (root["duration_s"]) c.duration_s = Positive(root["duration_s"], "duration_s");
    if (root["horizon_s"]) c.horizon_s = Positive(root["horizon_s"], "horizon_s");
    for (const char* required : {"scenarios", "faults", "seeds"}) {
      if (!root[required]) Fail(root, required, "is required");
    }
    const std::vector<std::string> scenarios =
        List<std::string>(root["scenarios"], "scenarios",
                          [&](const YAML::Node& n, auto& at) { return ScenarioPath(n, at); });
    std::vector<int> sizes;
    if (root["vehicles"]) {
      sizes = List<int>(root["vehicles"], "vehicles", [&](const YAML::Node& n, auto& at) {
        return static_cast<int>(Integer(n, at, 2, 1000));
      });
    }
    std::vector<std::string> detectors{"adaptive"};
    if (root["detectors"]) {
      detectors =
          List<std::string>(root["detectors"], "detectors", [&](const YAML::Node& n, auto& at) {
            const std::string d = Text(n, at);
            if (!decision::ParseDetectorKind(d)) Fail(n, at, "adaptive, fixed, cusum or glr");
            return d;
          });
    }
    std::vector<double> scales{1.0};
    if (root["threshold_scales"]) {
      scales =
          List<double>(root["threshold_scales"], "threshold_scales",
                       [&](const YAML::Node& n, const std::string& at) { return Positive(n, at); });
    }
    // Unequal gains: each run's k_i spread by ± this share (model::SpreadGains).
    std::vector<double> spreads{0.0};
    if (root["gain_spreads"]) {
      spreads = List<double>(root["gain_spreads"], "gain_spreads",
                             [&](const YAML::Node& n, const std::string& at) {
                               const double x = Real(n, at);
                               if (!(x >= 0.0 && x < 1.0)) Fail(n, at, "a share within [0, 1)");
                               return x;
                             });
    }
    std::vector<std::uint64_t> seeds;
    const YAML::Node s = root["seeds"];
    if (s.IsScalar()) {
      const auto count = Integer(s, "seeds", 1, 1000000);
      for (std::int64_t k = 1; k <= count; ++k) seeds.push_back(static_cast<std::uint64_t>(k));
    } else {
      seeds = List<std::uint64_t>(s, "seeds", [&](const YAML::Node& n, auto& at) {
        return static_cast<std::uint64_t>(Integer(n, at, 0, std::int64_t{1} << 53));
      });
    }
    const YAML::Node faults = root["faults"];
    if (!faults.IsSequence() || faults.size() == 0) {
      Fail(faults, "faults", "a list of fault classes (or none, for fault-free runs)");
    }
    std::vector<std::optional<sim::FaultSpec>> fault_grid;
    for (std::size_t i = 0; i < faults.size(); ++i) {
      ReadFaults(faults[i], "faults[" + std::to_string(i) + "]", &fault_grid);
    }

    for (const std::string& scenario : scenarios) {
      // The base scenario is read here, at each size: its mistakes (a per-vehicle list of
      // another length than a size of the grid) are told before anything runs.
      const scenario::Scenario own = scenario::LoadScenarioFile(scenario);
      const std::vector<int> ns =
          sizes.empty() ? std::vector<int>{own.sim.platoon.vehicles()} : sizes;
      for (int n : ns) {
        scenario::ScenarioOverrides size;
        size.vehicles = n;
        const scenario::Scenario base = scenario::LoadScenarioFile(scenario, size);
        const double duration = c.duration_s.value_or(base.sim.duration_s);
        std::vector<std::optional<sim::FaultSpec>> faults_here;
        for (const std::optional<sim::FaultSpec>& f : fault_grid) {
          if (f &&
              (f->vehicle >= n || (f->component == sim::Component::kIrFront && f->vehicle == 0) ||
               (f->component == sim::Component::kIrRear && f->vehicle == n - 1))) {
            // Vehicle 4 of a grid of sizes 3 and 5 (in 5 only), the leader's front IR, the
            // last vehicle's rear IR: no such sensor in this platoon.
            ++c.skipped_combinations;
            continue;
          }
          if (f) {
            if (f->start_s >= duration) {
              throw InvalidArgument(io::FormatFileError(path_, 0, "faults",
                                                        "a fault from " + Number(f->start_s) +
                                                            " s is beyond the " + Number(duration) +
                                                            " s of " + scenario + " (duration_s)"));
            }
            sim::SimulationConfig check = base.sim;
            check.duration_s = duration;
            check.faults = {*f};
            try {
              check.Validate();
            } catch (const InvalidArgument& e) {
              throw InvalidArgument(
                  io::FormatFileError(path_, 0, "faults", sim::Describe(*f) + ": " + e.what()));
            }
          }
          faults_here.push_back(f);
        }
        for (double g : spreads) {
          for (const std::string& d : detectors) {
            for (double x : scales) {
              for (const std::optional<sim::FaultSpec>& f : faults_here) {
                for (std::uint64_t seed : seeds) {
                  CampaignRun r;
                  r.scenario = scenario;
                  r.scenario_name = std::filesystem::path(scenario).stem().string();
                  r.vehicles = n;
                  r.gain_spread = g;
                  r.detector = d;
                  r.threshold_scale = x;
                  r.fault = f;
                  r.seed = seed;
                  c.runs.push_back(std::move(r));
                }
              }
            }
          }
        }
      }
    }
    if (root["sample"]) {
      const auto k = static_cast<std::size_t>(Integer(root["sample"], "sample", 1, 100000000));
      const auto seed = root["sample_seed"]
                            ? static_cast<std::uint64_t>(Integer(root["sample_seed"], "sample_seed",
                                                                 0, std::int64_t{1} << 53))
                            : std::uint64_t{1};
      std::mt19937_64 rng(seed);
      std::shuffle(c.runs.begin(), c.runs.end(), rng);
      if (k < c.runs.size()) c.runs.resize(k);
    } else if (root["sample_seed"]) {
      Fail(root["sample_seed"], "sample_seed", "only with sample");
    }
    std::set<std::string> keys;
    for (const CampaignRun& r : c.runs) {
      if (!keys.insert(r.Key()).second) {
        Fail(root, "", "the run " + r.Key() + " is in the grid twice (a value listed twice?)");
      }
    }
    if (c.runs.empty()) Fail(root, "faults", "no run: every fault's vehicle is beyond the sizes");
    return c;
  }

 private:
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key,
                         const std::string& problem) const {
    const int line = node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    throw InvalidArgument(io::FormatFileError(path_, line, key, problem));
  }

  // A scalar or a list of them: the values of one axis of the grid.
  template <class T, class Read>
  std::vector<T> List(const YAML::Node& node, const std::string& key, Read&& read) const {
    std::vector<T> out;
    if (node.IsSequence()) {
      if (node.size() == 0) Fail(node, key, "an empty list");
      for (std::size_t i = 0; i < node.size(); ++i) {
        const std::string at = key + "[" + std::to_string(i) + "]";
        out.push_back(read(node[i], at));
      }
    } else {
      out.push_back(read(node, key));
    }
    return out;
  }

  std::string Text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar() || node.Scalar().empty()) Fail(node, key, "expected a word");
    const std::string t = node.Scalar();
    if (t.find_first_of(",\"\n\r|") != std::string::npos) {
      Fail(node, key, "no commas, quotes, | or line breaks (it goes into CSV rows and keys)");
    }
    return t;
  }

  double Real(const YAML::Node& node, const std::string& key) const {
    return io::YamlNumber(node, [&](const std::string& p) { Fail(node, key, p); });
  }

  double Positive(const YAML::Node& node, const std::string& key) const {
    const double x = Real(node, key);
    if (!(x > 0)) Fail(node, key, "must be > 0");
    return x;
  }

  std::int64_t Integer(const YAML::Node& node, const std::string& key, std::int64_t min,
                       std::int64_t max) const {
    const std::int64_t x = io::YamlInteger(node, [&](const std::string& p) { Fail(node, key, p); });
    if (x < min || x > max) {
      Fail(node, key,
           "must be within " + std::to_string(min) + " … " + std::to_string(max) + ", not " +
               std::to_string(x));
    }
    return x;
  }

  std::string ScenarioPath(const YAML::Node& node, const std::string& key) const {
    namespace fs = std::filesystem;
    fs::path p(Text(node, key));
    if (p.is_relative()) p = fs::path(path_).parent_path() / p;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) Fail(node, key, "no such file: " + p.string());
    return p.lexically_normal().string();
  }

  // One entry of `faults`: `none`, or a map whose every list is an axis.
  void ReadFaults(const YAML::Node& node, const std::string& at,
                  std::vector<std::optional<sim::FaultSpec>>* out) const {
    if (node.IsScalar() && node.Scalar() == "none") {
      out->push_back(std::nullopt);
      return;
    }
    if (!node.IsMap())
      Fail(node, at, "none, or a map (component, kind, magnitude, vehicle, start_s)");
    static const std::set<std::string> kKeys{"component", "kind",    "magnitude",
                                             "vehicle",   "start_s", "end_s"};
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      if (kKeys.count(key) == 0) {
        Fail(kv.first, at + "." + key,
             "unknown key (component, kind, magnitude, vehicle, start_s, end_s)");
      }
    }
    for (const char* required : {"component", "kind", "vehicle", "start_s"}) {
      if (!node[required]) Fail(node, at + "." + required, "is required");
    }
    const auto components = List<sim::Component>(node["component"], at + ".component",
                                                 [&](const YAML::Node& n, const std::string& k) {
                                                   const auto c = sim::ParseComponent(Text(n, k));
                                                   if (!c)
                                                     Fail(n, k, "one of " + sim::ComponentNames());
                                                   return *c;
                                                 });
    const auto kinds = List<sim::FaultKind>(node["kind"], at + ".kind",
                                            [&](const YAML::Node& n, const std::string& k) {
                                              const auto f = sim::ParseFaultKind(Text(n, k));
                                              if (!f) Fail(n, k, "one of " + sim::FaultKindNames());
                                              return *f;
                                            });
    std::vector<std::optional<double>> magnitudes{std::nullopt};
    if (node["magnitude"]) {
      magnitudes = List<std::optional<double>>(
          node["magnitude"], at + ".magnitude",
          [&](const YAML::Node& n, const std::string& k) { return std::optional(Real(n, k)); });
    }
    const auto vehicles =
        List<int>(node["vehicle"], at + ".vehicle", [&](const YAML::Node& n, const std::string& k) {
          return static_cast<int>(Integer(n, k, 0, 999));
        });
    const auto starts = List<double>(node["start_s"], at + ".start_s",
                                     [&](const YAML::Node& n, const std::string& k) {
                                       const double t = Real(n, k);
                                       if (t < 0) Fail(n, k, "must be ≥ 0");
                                       return t;
                                     });
    std::optional<double> end;
    if (node["end_s"]) end = Real(node["end_s"], at + ".end_s");
    for (sim::FaultKind kind : kinds) {
      const bool needs_value = kind != sim::FaultKind::kStuck && kind != sim::FaultKind::kDropout;
      if (needs_value && !node["magnitude"]) {
        Fail(node, at + ".magnitude",
             std::string("is required for a ") + std::string(sim::FaultKindName(kind)) + " fault");
      }
      if (kind == sim::FaultKind::kDropout && node["magnitude"]) {
        Fail(node["magnitude"], at + ".magnitude", "a dropout has none");
      }
    }
    for (sim::Component component : components) {
      for (sim::FaultKind kind : kinds) {
        for (const std::optional<double>& m : magnitudes) {
          for (int v : vehicles) {
            for (double start : starts) {
              if (end && !(*end > start)) Fail(node["end_s"], at + ".end_s", "must be > start_s");
              sim::FaultSpec f;
              f.vehicle = v;
              f.component = component;
              f.kind = kind;
              f.value = m;
              f.start_s = start;
              f.end_s = end.value_or(sim::kForever);
              out->push_back(f);
            }
          }
        }
      }
    }
  }

  std::string path_;
};

const char* const kColumns[] = {"key",
                                "scenario",
                                "vehicles",
                                "detector",
                                "threshold_scale",
                                "component",
                                "kind",
                                "magnitude",
                                "fault_vehicle",
                                "onset_s",
                                "seed",
                                "duration_s",
                                "fault_free_s",
                                "false_alarms",
                                "system_false_alarms",
                                "detected",
                                "detection_delay_s",
                                "system_detected",
                                "system_detection_delay_s",
                                "diagnosed_vehicle",
                                "diagnosed_component",
                                "isolation_delay_s",
                                "outcome",
                                "wall_s",
                                "gain_spread"};
constexpr std::size_t kColumnCount = sizeof kColumns / sizeof kColumns[0];

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

std::string CampaignRun::Key() const {
  std::string f = "none";
  if (fault) {
    f = std::string(sim::ComponentName(fault->component)) + "/" +
        std::string(sim::FaultKindName(fault->kind)) + "/" +
        (fault->value ? Number(*fault->value) : std::string("-")) + "/v" +
        std::to_string(fault->vehicle) + "/" + Number(fault->start_s) + "-" +
        (std::isfinite(fault->end_s) ? Number(fault->end_s) : std::string("inf"));
  }
  const std::string scale = threshold_scale == 1.0 ? "" : "|x=" + Number(threshold_scale);
  const std::string spread = gain_spread == 0.0 ? "" : "|g=" + Number(gain_spread);
  return scenario_name + "|n=" + std::to_string(vehicles) + spread + "|" + detector + scale + "|" +
         f + "|seed=" + std::to_string(seed);
}

Campaign LoadCampaign(const std::string& path) { return CampaignReader(path).Read(); }

CampaignRow RunCampaignRun(const Campaign& campaign, const CampaignRun& run) {
  const auto t0 = std::chrono::steady_clock::now();
  DiagnosisSource source;
  source.scenario = run.scenario;
  source.seed = run.seed;
  source.detector = *decision::ParseDetectorKind(run.detector);
  source.threshold_scale = run.threshold_scale;
  source.gain_spread = run.gain_spread;
  source.vehicles = run.vehicles;
  source.duration_s = campaign.duration_s;
  source.faults =
      run.fault ? std::vector<sim::FaultSpec>{*run.fault} : std::vector<sim::FaultSpec>{};
  const DiagnosisResult result = RunDiagnosis(source);

  CampaignRow row;
  row.key = run.Key();
  row.scenario = run.scenario_name;
  row.vehicles = run.vehicles;
  row.detector = run.detector;
  row.threshold_scale = run.threshold_scale;
  row.gain_spread = run.gain_spread;
  row.seed = run.seed;
  row.duration_s = result.duration_s;
  const FaultFreeTime fault_free(result.faults, result.duration_s, campaign.horizon_s);
  row.fault_free_s = fault_free.seconds;
  for (const decision::FdiEvent& e : result.events) {
    if (IsAlarm(e) && fault_free.Contains(e.t_s)) {
      ++row.false_alarms;
      row.system_false_alarms += e.level == decision::EventLevel::kSystem;
    }
  }
  if (!run.fault) {
    row.outcome = "fault_free";
  } else {
    const sim::FaultSpec& f = *run.fault;
    row.component = sim::ComponentName(f.component);
    row.kind = sim::FaultKindName(f.kind);
    row.magnitude = f.value.value_or(std::numeric_limits<double>::quiet_NaN());
    row.fault_vehicle = f.vehicle;
    row.onset_s = f.start_s;
    const double window_end = f.start_s + campaign.horizon_s;
    const FaultScore s = ScoreFault(result.events, f, window_end);
    const FaultScore system =
        ScoreFault(result.events, f, window_end, decision::EventLevel::kSystem);
    row.system_detected = system.detected;
    row.system_detection_delay_s = system.detection_delay_s;
    row.detected = s.detected;
    row.detection_delay_s = s.detection_delay_s;
    row.diagnosed_vehicle = s.diagnosed_vehicle;
    row.diagnosed_component = s.diagnosed_component;
    if (!s.diagnosed) {
      row.outcome = "none";
    } else if (s.correct(f)) {
      row.outcome = "correct";
      row.isolation_delay_s = s.isolation_delay_s;
    } else {
      row.outcome = s.diagnosed_vehicle == f.vehicle ? "wrong_component" : "wrong_vehicle";
    }
  }
  row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return row;
}

std::string CampaignCsvHeader() {
  std::string h;
  for (std::size_t k = 0; k < kColumnCount; ++k) h += (k ? "," : "") + std::string(kColumns[k]);
  return h;
}

std::string CampaignCsvLine(const CampaignRow& r) {
  std::ostringstream o;
  o << r.key << ',' << r.scenario << ',' << r.vehicles << ',' << r.detector << ','
    << Number(r.threshold_scale) << ',' << r.component << ',' << r.kind << ','
    << Number(r.magnitude) << ',' << r.fault_vehicle << ',' << Number(r.onset_s) << ',' << r.seed
    << ',' << Number(r.duration_s) << ',' << Number(r.fault_free_s) << ',' << r.false_alarms << ','
    << r.system_false_alarms << ',' << (r.detected ? 1 : 0) << ',' << Number(r.detection_delay_s)
    << ',' << (r.system_detected ? 1 : 0) << ',' << Number(r.system_detection_delay_s) << ','
    << r.diagnosed_vehicle << ',' << r.diagnosed_component << ',' << Number(r.isolation_delay_s)
    << ',' << r.outcome << ',' << Number(r.wall_s) << ',' << Number(r.gain_spread);
  return o.str();
}

std::vector<CampaignRow> ReadCampaignRows(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidArgument(path + ": cannot be read");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<CampaignRow> rows;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // a row cut short by an interruption: not done
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (line_no == 1) {
      if (line != CampaignCsvHeader()) {
        throw InvalidArgument(path + ":1: not a campaign's rows (expected the header " +
                              CampaignCsvHeader() + ")");
      }
      continue;
    }
    const std::vector<std::string> c = Split(line);
    const auto bad = [&](const std::string& why) {
      return InvalidArgument(path + ":" + std::to_string(line_no) + ": malformed row (" + why +
                             ")");
    };
    if (c.size() != kColumnCount) {
      throw bad(std::to_string(c.size()) + " fields, expected " + std::to_string(kColumnCount));
    }
    const auto real = [&](std::size_t k) {
      if (c[k].empty()) return std::numeric_limits<double>::quiet_NaN();
      char* stop = nullptr;
      const double x = std::strtod(c[k].c_str(), &stop);
      if (stop == c[k].c_str() || *stop != '\0')
        throw bad(std::string(kColumns[k]) + " '" + c[k] + "'");
      return x;
    };
    const auto integer = [&](std::size_t k) {
      const double x = real(k);
      if (!std::isfinite(x) || std::floor(x) != x)
        throw bad(std::string(kColumns[k]) + " '" + c[k] + "'");
      return static_cast<long long>(x);
    };
    CampaignRow r;
    r.key = c[0];
    r.scenario = c[1];
    r.vehicles = static_cast<int>(integer(2));
    r.detector = c[3];
    r.threshold_scale = real(4);
    if (!(r.threshold_scale > 0)) throw bad("threshold_scale '" + c[4] + "'");
    r.component = c[5];
    r.kind = c[6];
    r.magnitude = real(7);
    r.fault_vehicle = static_cast<int>(integer(8));
    r.onset_s = real(9);
    r.seed = static_cast<std::uint64_t>(integer(10));
    r.duration_s = real(11);
    r.fault_free_s = real(12);
    r.false_alarms = static_cast<int>(integer(13));
    r.system_false_alarms = static_cast<int>(integer(14));
    r.detected = integer(15) != 0;
    r.detection_delay_s = real(16);
    r.system_detected = integer(17) != 0;
    r.system_detection_delay_s = real(18);
    r.diagnosed_vehicle = static_cast<int>(integer(19));
    r.diagnosed_component = c[20];
    r.isolation_delay_s = real(21);
    r.outcome = c[22];
    r.wall_s = real(23);
    r.gain_spread = real(24);
    if (!(r.gain_spread >= 0.0 && r.gain_spread < 1.0)) throw bad("gain_spread '" + c[24] + "'");
    static const std::set<std::string> kOutcomes{"correct", "wrong_vehicle", "wrong_component",
                                                 "none", "fault_free"};
    if (kOutcomes.count(r.outcome) == 0) throw bad("outcome '" + r.outcome + "'");
    rows.push_back(std::move(r));
  }
  return rows;
}

double CampaignClassSummary::missed_rate() const {
  const int faulty = fault_class == "none" ? 0 : runs;
  return faulty > 0 ? static_cast<double>(missed) / faulty
                    : std::numeric_limits<double>::quiet_NaN();
}

double CampaignClassSummary::false_alarms_per_hour() const {
  return fault_free_hours > 0 ? false_alarms / fault_free_hours
                              : std::numeric_limits<double>::quiet_NaN();
}

std::vector<CampaignClassSummary> SummarizeCampaign(const std::vector<CampaignRow>& rows) {
  std::map<std::tuple<std::string, double, std::string>, CampaignClassSummary> by;
  for (const CampaignRow& r : rows) {
    CampaignClassSummary& s = by[{r.detector, r.threshold_scale, r.FaultClass()}];
    s.detector = r.detector;
    s.threshold_scale = r.threshold_scale;
    s.fault_class = r.FaultClass();
    ++s.runs;
    s.false_alarms += r.false_alarms;
    s.fault_free_hours += r.fault_free_s / 3600.0;
    if (r.component == "none") continue;
    if (r.detected) {
      s.detection_delays_s.push_back(r.detection_delay_s);
    } else {
      ++s.missed;
    }
    const std::string truth = "vehicle " + std::to_string(r.fault_vehicle) + " " + r.component;
    if (r.outcome == "none") {
      ++s.undiagnosed;
      ++s.confusion[truth]["none"];
      continue;
    }
    ++s.confusion[truth]
                 ["vehicle " + std::to_string(r.diagnosed_vehicle) + " " + r.diagnosed_component];
    if (r.outcome == "correct") {
      ++s.correct;
      s.isolation_delays_s.push_back(r.isolation_delay_s);
    } else if (r.outcome == "wrong_vehicle") {
      ++s.wrong_vehicle;
    } else {
      ++s.wrong_component;
    }
  }
  std::vector<CampaignClassSummary> out;
  for (auto& [key, s] : by) out.push_back(std::move(s));
  return out;
}

double FaultSize(const std::string& kind, double magnitude) {
  if (std::isnan(magnitude)) return std::numeric_limits<double>::quiet_NaN();
  return kind == "gain" ? std::abs(magnitude - 1.0) : std::abs(magnitude);
}

std::vector<CampaignSensitivityPoint> CampaignSensitivity(const std::vector<CampaignRow>& rows) {
  // Keyed by |magnitude| so that the points of a class come in order of size; a kind without a
  // magnitude (stuck, dropout) has one point, NaN.
  std::map<std::tuple<std::string, double, std::string, double, double>, CampaignSensitivityPoint>
      by;
  for (const CampaignRow& r : rows) {
    if (r.component == "none") continue;
    const double size = std::isnan(r.magnitude) ? -1.0 : FaultSize(r.kind, r.magnitude);
    const double signed_m = std::isnan(r.magnitude) ? 0.0 : r.magnitude;
    CampaignSensitivityPoint& p =
        by[{r.detector, r.threshold_scale, r.FaultClass(), size, signed_m}];
    p.detector = r.detector;
    p.threshold_scale = r.threshold_scale;
    p.fault_class = r.FaultClass();
    p.magnitude = r.magnitude;
    p.kind = r.kind;
    ++p.runs;
    if (r.detected) {
      ++p.detected;
      p.detection_delays_s.push_back(r.detection_delay_s);
    }
    if (r.outcome == "correct") {
      ++p.correct;
      p.isolation_delays_s.push_back(r.isolation_delay_s);
    }
  }
  std::vector<CampaignSensitivityPoint> out;
  for (auto& [key, p] : by) out.push_back(std::move(p));
  return out;
}

double SmallestReliablyDetected(const std::vector<CampaignSensitivityPoint>& points,
                                const std::string& detector, double threshold_scale,
                                const std::string& fault_class, double rate) {
  // From the largest magnitude down, while every one so far is detected often enough.
  double smallest = std::numeric_limits<double>::quiet_NaN();
  for (auto it = points.rbegin(); it != points.rend(); ++it) {
    if (it->detector != detector || it->threshold_scale != threshold_scale ||
        it->fault_class != fault_class) {
      continue;
    }
    if (std::isnan(it->magnitude)) continue;
    if (it->detected_rate() < rate) break;
    smallest = it->size();
  }
  return smallest;
}

double CampaignRocPoint::false_alarms_per_hour() const {
  return fault_free_hours > 0 ? false_alarms / fault_free_hours
                              : std::numeric_limits<double>::quiet_NaN();
}

double CampaignRocPoint::missed_rate() const {
  return faulty_runs > 0 ? static_cast<double>(missed) / faulty_runs
                         : std::numeric_limits<double>::quiet_NaN();
}

std::vector<CampaignRocPoint> CampaignRoc(const std::vector<CampaignRow>& rows) {
  std::map<std::pair<std::string, double>, CampaignRocPoint> by;
  for (const CampaignRow& r : rows) {
    CampaignRocPoint& p = by[{r.detector, r.threshold_scale}];
    p.detector = r.detector;
    p.threshold_scale = r.threshold_scale;
    // Every run's fault-free time counts (before a fault's onset too), as in SummarizeCampaign;
    // the system level's alarms only.
    p.false_alarms += r.system_false_alarms;
    p.fault_free_hours += r.fault_free_s / 3600.0;
    if (r.component == "none") continue;
    ++p.faulty_runs;
    if (r.system_detected) {
      p.detection_delays_s.push_back(r.system_detection_delay_s);
    } else {
      ++p.missed;
    }
  }
  std::vector<CampaignRocPoint> out;
  for (auto& [key, p] : by) out.push_back(std::move(p));
  return out;
}

}  // namespace fdi::cli
