// A campaign file (docs/EVALUATION.md "Campaigns"): read, checked and expanded into its runs.
#include "campaign_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <set>

#include "campaign_number.hpp"
#include "fdi/common/error.hpp"
#include "fdi/decision/residual_evaluator.hpp"
#include "fdi/io/yaml_reader.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/sim/simulation_config.hpp"

namespace fdi::cli {

namespace {

// The campaign file's reader: every mistake names the file, the line and the key.
class CampaignReader : io::YamlReader {
 public:
  explicit CampaignReader(const std::string& path) : io::YamlReader(path) {}

  Campaign Read() {
    const YAML::Node root = LoadFile();
    if (!root.IsMap()) Fail(root, "", "a campaign is a map (scenarios, faults, seeds, ...)");
    static const std::vector<std::string> kKeys{
        "name",         "scenarios",   "vehicles",   "detectors", "threshold_scales",
        "gain_spreads", "seeds",       "duration_s", "horizon_s", "faults",
        "sample",       "sample_seed", "comment"};
    CheckKeys(root, "", kKeys);
    Campaign c;
    c.file = file();
    c.name =
        root["name"] ? Text(root["name"], "name") : std::filesystem::path(file()).stem().string();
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
        return static_cast<int>(IntegerWithin(n, at, 2, 1000));
      });
    }
    std::vector<std::string> detectors{"adaptive"};
    if (root["detectors"]) {
      detectors =
          List<std::string>(root["detectors"], "detectors", [&](const YAML::Node& n, auto& at) {
            const std::string d = Text(n, at);
            if (!decision::ParseDetectorKind(d)) Fail(n, at, decision::DetectorNameList());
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
                               const double x = Number(n, at);
                               if (!(x >= 0.0 && x < 1.0)) Fail(n, at, "a share within [0, 1)");
                               return x;
                             });
    }
    std::vector<std::uint64_t> seeds;
    const YAML::Node s = root["seeds"];
    if (s.IsScalar()) {
      const auto count = IntegerWithin(s, "seeds", 1, 1000000);
      for (std::int64_t k = 1; k <= count; ++k) seeds.push_back(static_cast<std::uint64_t>(k));
    } else {
      seeds = List<std::uint64_t>(s, "seeds", [&](const YAML::Node& n, auto& at) {
        return static_cast<std::uint64_t>(IntegerWithin(n, at, 0, std::int64_t{1} << 53));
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
              FailAt(0, "faults",
                     "a fault from " + CampaignNumber(f->start_s) + " s is beyond the " +
                         CampaignNumber(duration) + " s of " + scenario + " (duration_s)");
            }
            sim::SimulationConfig check = base.sim;
            check.duration_s = duration;
            check.faults = {*f};
            try {
              check.Validate();
            } catch (const InvalidArgument& e) {
              FailAt(0, "faults", sim::Describe(*f) + ": " + e.what());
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
      const auto k =
          static_cast<std::size_t>(IntegerWithin(root["sample"], "sample", 1, 100000000));
      const auto seed = root["sample_seed"]
                            ? static_cast<std::uint64_t>(IntegerWithin(
                                  root["sample_seed"], "sample_seed", 0, std::int64_t{1} << 53))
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
  // Every key of `map` is one of `allowed` (a campaign's own wording: the list without
  // "expected one of").
  void CheckKeys(const YAML::Node& map, const std::string& path,
                 const std::vector<std::string>& allowed) const {
    for (const auto& kv : map) {
      const std::string key = String(kv.first, path);
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        Fail(kv.first, Join(path, key), "unknown key (" + JoinNames(allowed) + ")");
      }
    }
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

  double Positive(const YAML::Node& node, const std::string& key) const {
    const double x = Number(node, key);
    if (!(x > 0)) Fail(node, key, "must be > 0");
    return x;
  }

  // A whole number within [min, max] (a campaign's own wording).
  std::int64_t IntegerWithin(const YAML::Node& node, const std::string& key, std::int64_t min,
                             std::int64_t max) const {
    const std::int64_t x = Integer(node, key);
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
    if (p.is_relative()) p = fs::path(file()).parent_path() / p;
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
    static const std::vector<std::string> kKeys{"component", "kind",    "magnitude",
                                                "vehicle",   "start_s", "end_s"};
    CheckKeys(node, at, kKeys);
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
          [&](const YAML::Node& n, const std::string& k) { return std::optional(Number(n, k)); });
    }
    const auto vehicles =
        List<int>(node["vehicle"], at + ".vehicle", [&](const YAML::Node& n, const std::string& k) {
          return static_cast<int>(IntegerWithin(n, k, 0, 999));
        });
    const auto starts = List<double>(node["start_s"], at + ".start_s",
                                     [&](const YAML::Node& n, const std::string& k) {
                                       const double t = Number(n, k);
                                       if (t < 0) Fail(n, k, "must be ≥ 0");
                                       return t;
                                     });
    std::optional<double> end;
    if (node["end_s"]) end = Number(node["end_s"], at + ".end_s");
    for (sim::FaultKind kind : kinds) {
      if (sim::NeedsValue(kind) && !node["magnitude"]) {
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
};

}  // namespace

std::string CampaignRun::Key() const {
  std::string f = "none";
  if (fault) {
    f = std::string(sim::ComponentName(fault->component)) + "/" +
        std::string(sim::FaultKindName(fault->kind)) + "/" +
        (fault->value ? CampaignNumber(*fault->value) : std::string("-")) + "/v" +
        std::to_string(fault->vehicle) + "/" + CampaignNumber(fault->start_s) + "-" +
        (std::isfinite(fault->end_s) ? CampaignNumber(fault->end_s) : std::string("inf"));
  }
  const std::string scale = threshold_scale == 1.0 ? "" : "|x=" + CampaignNumber(threshold_scale);
  const std::string spread = gain_spread == 0.0 ? "" : "|g=" + CampaignNumber(gain_spread);
  return scenario_name + "|n=" + std::to_string(vehicles) + spread + "|" + detector + scale + "|" +
         f + "|seed=" + std::to_string(seed);
}

Campaign LoadCampaign(const std::string& path) { return CampaignReader(path).Read(); }

}  // namespace fdi::cli
