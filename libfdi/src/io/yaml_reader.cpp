#include "fdi/io/yaml_reader.hpp"

#include <algorithm>
#include <set>
#include <utility>

#include "fdi/io/yaml_scalars.hpp"

namespace fdi::io {

YamlReader::YamlReader(std::string file, Thrower thrower)
    : file_(std::move(file)), thrower_(std::move(thrower)) {}

YAML::Node YamlReader::Parse(const std::string& text) const {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    FailAt(e.mark.is_null() ? 0 : e.mark.line + 1, "", "malformed YAML: " + e.msg);
  }
}

YAML::Node YamlReader::LoadFile() const {
  try {
    return YAML::LoadFile(file_);
  } catch (const YAML::BadFile&) {
    FailAt(0, "", "cannot be read");
  } catch (const YAML::Exception& e) {
    FailAt(e.mark.line + 1, "", "not YAML (" + e.msg + ")");
  }
}

void YamlReader::Fail(const YAML::Node& node, const std::string& key,
                      const std::string& problem) const {
  FailAt(LineOf(node), key, problem);
}

void YamlReader::FailAt(int line, const std::string& key, const std::string& problem) const {
  thrower_(file_, line, key, problem);
  throw FileError(file_, line, key, problem);  // a Thrower that did not throw
}

int YamlReader::LineOf(const YAML::Node& node) {
  return node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
}

std::string YamlReader::Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string YamlReader::Index(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

std::string YamlReader::JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

void YamlReader::CheckMap(const YAML::Node& map, const std::string& path,
                          const std::vector<std::string>& allowed,
                          const std::vector<std::string>& required) {
  if (!map.IsMap()) Fail(map, path, "expected a map of keys");
  if (!path.empty()) key_lines_.emplace(path, LineOf(map));
  std::set<std::string> seen;
  for (const auto& entry : map) {
    if (!entry.first.IsScalar()) Fail(entry.first, path, "a key must be a plain name");
    const std::string key = entry.first.Scalar();
    const std::string full = Join(path, key);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      Fail(entry.first, full, "unknown key (expected one of: " + JoinNames(allowed) + ")");
    }
    if (!seen.insert(key).second) Fail(entry.first, full, "duplicated key");
    key_lines_[full] = LineOf(entry.first);
  }
  for (const std::string& r : required) {
    if (seen.count(r) == 0) Fail(map, Join(path, r), "required key is missing");
  }
}

YAML::Node YamlReader::Required(const YAML::Node& map, const std::string& path,
                                const char* key) const {
  YAML::Node child = map[key];
  if (!child.IsDefined()) Fail(map, Join(path, key), "required key is missing");
  return child;
}

int YamlReader::KeyLine(const std::string& key_path) const {
  std::string probe = key_path;
  while (!probe.empty()) {
    const auto it = key_lines_.find(probe);
    if (it != key_lines_.end()) return it->second;
    const std::size_t cut = probe.find_last_of(".[");
    if (cut == std::string::npos) break;
    probe = probe.substr(0, cut);
  }
  return 0;
}

double YamlReader::Number(const YAML::Node& node, const std::string& key) const {
  return YamlNumber(node, [&](const std::string& problem) { Fail(node, key, problem); });
}

std::int64_t YamlReader::Integer(const YAML::Node& node, const std::string& key) const {
  return YamlInteger(node, [&](const std::string& problem) { Fail(node, key, problem); });
}

std::int64_t YamlReader::Integer(const YAML::Node& node, const std::string& key, std::int64_t min,
                                 std::int64_t max) const {
  const std::int64_t v = Integer(node, key);
  if (v < min || v > max) {
    Fail(node, key,
         "must be in " + std::to_string(min) + ".." + std::to_string(max) + ", got " +
             node.Scalar());
  }
  return v;
}

std::string YamlReader::String(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) Fail(node, key, "expected a string");
  return node.Scalar();
}

std::string YamlReader::NonEmptyString(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar() || node.Scalar().empty()) Fail(node, key, "expected a non-empty string");
  return node.Scalar();
}

}  // namespace fdi::io
