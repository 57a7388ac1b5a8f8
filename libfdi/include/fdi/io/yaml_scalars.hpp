#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "fdi/io/file_error.hpp"
#include "fdi/io/yaml_reader.hpp"

namespace fdi::io {

/// Typed reads of YAML scalars (what YamlReader's Number and Integer report through).
/// `fail(problem)` throws the loader's own error, which names the file, the line and the key;
/// it must not return.

/// Parses the YAML file `path` (YamlReader::LoadFile). @throws Error (the loader's: constructed
/// from one message) for a file that cannot be read ("PATH: cannot be read") or is not YAML
/// ("PATH:LINE: not YAML (...)").
template <class Error>
YAML::Node LoadYamlFile(const std::string& path) {
  return YamlReader(path,
                    [](const std::string& file, int line, const std::string& key,
                       const std::string& problem) {
                      throw Error(FormatFileError(file, line, key, problem));
                    })
      .LoadFile();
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
