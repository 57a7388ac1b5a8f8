#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>

namespace fdi::io {

/// Typed reads of YAML scalars, shared by the loaders of YAML files (scenarios, site
/// inventories). `fail(problem)` throws the loader's own error, which names the file, the line
/// and the key; it must not return.

/// "FILE:LINE: KEY: problem" (no line where it is 0, no key where it is empty): the message of
/// a loader's error.
inline std::string FormatFileError(const std::string& file, int line, const std::string& key,
                                   const std::string& problem) {
  std::ostringstream os;
  os << file;
  if (line > 0) os << ":" << line;
  os << ": ";
  if (!key.empty()) os << key << ": ";
  os << problem;
  return os.str();
}

/// Parses the YAML file `path`. @throws Error (the loader's: constructed from one message) for
/// a file that cannot be read ("PATH: cannot be read") or is not YAML ("PATH:LINE: not YAML
/// (...)").
template <class Error>
YAML::Node LoadYamlFile(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error(path + ": cannot be read");
  } catch (const YAML::Exception& e) {
    throw Error(FormatFileError(path, e.mark.line + 1, "", "not YAML (" + e.msg + ")"));
  }
}

/// A finite number.
template <class Fail>
double YamlNumber(const YAML::Node& node, Fail&& fail) {
  if (!node.IsScalar()) fail("expected a number");
  double v = 0.0;
  try {
    v = node.as<double>();
  } catch (const YAML::BadConversion&) {
    fail("expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail("must be finite, got '" + node.Scalar() + "'");
  return v;
}

/// A whole number.
template <class Fail>
std::int64_t YamlInteger(const YAML::Node& node, Fail&& fail) {
  if (!node.IsScalar()) fail("expected an integer");
  std::int64_t v = 0;
  try {
    v = node.as<std::int64_t>();
  } catch (const YAML::BadConversion&) {
    fail("expected an integer, got '" + node.Scalar() + "'");
  }
  return v;
}

}  // namespace fdi::io
