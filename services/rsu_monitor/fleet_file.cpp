#include "fleet_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "fdi/common/error.hpp"
#include "fdi/io/yaml_scalars.hpp"

namespace fdi::services {

namespace {

class FleetReader {
 public:
  explicit FleetReader(std::string path) : path_(std::move(path)) {}

  std::vector<RunSelection> Read() {
    const YAML::Node root = io::LoadYamlFile<InvalidArgument>(path_);
    if (!root.IsMap()) Fail(root, "", "a fleet file is a map with the key platoons");
    for (const auto& kv : root) {
      if (kv.first.as<std::string>() != "platoons") {
        Fail(kv.first, kv.first.as<std::string>(), "unknown key (the one key is platoons)");
      }
    }
    const YAML::Node list = root["platoons"];
    if (!list || !list.IsSequence() || list.size() == 0) {
      Fail(list ? list : root, "platoons", "a list of one platoon or more is required");
    }
    std::vector<RunSelection> runs;
    std::set<std::int64_t> ids;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string at = "platoons[" + std::to_string(i) + "]";
      RunSelection r = ReadPlatoon(list[i], at);
      if (!ids.insert(r.platoon).second) {
        Fail(list[i]["platoon"], at + ".platoon",
             "platoon " + std::to_string(r.platoon) + " is listed twice");
      }
      runs.push_back(std::move(r));
    }
    return runs;
  }

 private:
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key,
                         const std::string& problem) const {
    const int line = node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    throw InvalidArgument(path_ + (line > 0 ? ":" + std::to_string(line) : "") +
                          (key.empty() ? "" : ": " + key) + ": " + problem);
  }

  template <class T>
  T Scalar(const YAML::Node& node, const std::string& key, const char* what) const {
    if (!node.IsScalar()) Fail(node, key, std::string("must be ") + what);
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      Fail(node, key, std::string("must be ") + what + ", not '" + node.Scalar() + "'");
    }
  }

  std::int64_t Integer(const YAML::Node& node, const std::string& key, std::int64_t min,
                       std::int64_t max) const {
    const double x = Scalar<double>(node, key, "a whole number");
    if (!(x >= static_cast<double>(min) && x <= static_cast<double>(max)) || std::floor(x) != x) {
      Fail(node, key,
           "must be a whole number in " + std::to_string(min) + " … " + std::to_string(max) +
               ", not '" + node.Scalar() + "'");
    }
    return static_cast<std::int64_t>(x);
  }

  RunSelection ReadPlatoon(const YAML::Node& node, const std::string& at) const {
    if (!node.IsMap()) Fail(node, at, "each platoon is a map (platoon, scenario, ...)");
    static const std::set<std::string> kKeys{"platoon", "scenario", "duration_s", "seed",
                                             "vehicles"};
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      if (kKeys.count(key) == 0) {
        Fail(kv.first, at + "." + key,
             "unknown key (platoon, scenario, duration_s, seed, vehicles)");
      }
    }
    for (const char* required : {"platoon", "scenario"}) {
      if (!node[required]) Fail(node, at + "." + required, "is required");
    }
    RunSelection r;
    r.platoon = static_cast<int>(Integer(node["platoon"], at + ".platoon", 0, 2147483647));
    const std::string scenario = Scalar<std::string>(node["scenario"], at + ".scenario", "a path");
    namespace fs = std::filesystem;
    fs::path p(scenario);
    if (p.is_relative()) p = fs::path(path_).parent_path() / p;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) {
      Fail(node["scenario"], at + ".scenario", "no such file: " + p.string());
    }
    r.scenario = p.lexically_normal().string();
    if (node["duration_s"]) {
      const double d = Scalar<double>(node["duration_s"], at + ".duration_s", "a number");
      if (!(std::isfinite(d) && d > 0)) {
        Fail(node["duration_s"], at + ".duration_s", "must be finite and > 0");
      }
      r.duration_s = d;
    }
    if (node["seed"]) {
      r.seed =
          static_cast<std::uint64_t>(Integer(node["seed"], at + ".seed", 0, std::int64_t{1} << 53));
    }
    if (node["vehicles"]) {
      r.vehicles = static_cast<int>(Integer(node["vehicles"], at + ".vehicles", 2, 100000));
    }
    return r;
  }

  std::string path_;
};

}  // namespace

std::vector<RunSelection> LoadFleetFile(const std::string& path) {
  return FleetReader(path).Read();
}

}  // namespace fdi::services
