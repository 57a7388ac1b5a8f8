#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "fdi/io/file_error.hpp"

namespace fdi::io {

/// What the loaders of YAML files (scenarios, site inventories, campaigns, fleet files) share:
/// parsing, the typed reads of scalars, the checks of a map's keys, and every mistake reported
/// with the file, the line of its node and the key path ("FILE:LINE: KEY: problem"), as the
/// loader's own error type.
class YamlReader {
 public:
  /// Throws the loader's error for a mistake of `file` at `line` (0: none) of `key` (empty:
  /// the whole file). It must throw.
  using Thrower = std::function<void(const std::string& file, int line, const std::string& key,
                                     const std::string& problem)>;
  /// A Thrower of `Error`, constructed as Error(file, line, key, problem).
  template <class Error>
  static Thrower Throwing() {
    return [](const std::string& file, int line, const std::string& key,
              const std::string& problem) { throw Error(file, line, key, problem); };
  }

  explicit YamlReader(std::string file, Thrower thrower = Throwing<FileError>());

  const std::string& file() const { return file_; }

  /// Parses `text` (the file's, read by the loader). YAML that is not: "malformed YAML: ..."
  /// at the line of the mistake.
  YAML::Node Parse(const std::string& text) const;
  /// Reads and parses the file itself: "cannot be read" for a file that cannot be opened,
  /// "not YAML (...)" at its line for one that does not parse.
  YAML::Node LoadFile() const;

  /// Reports `problem` of `key` at the line of `node` (none for a node the file lacks).
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key,
                         const std::string& problem) const;
  [[noreturn]] void FailAt(int line, const std::string& key, const std::string& problem) const;
  /// The 1-based line of `node`; 0 for a node the file lacks.
  static int LineOf(const YAML::Node& node);

  /// "path.key" (just "key" at the top).
  static std::string Join(const std::string& path, const std::string& key);
  /// "path[index]".
  static std::string Index(const std::string& path, std::size_t index);
  /// "a, b, c".
  static std::string JoinNames(const std::vector<std::string>& names);

  /// `map` is a map whose keys are all in `allowed` ("unknown key (expected one of: ...)"),
  /// plain names ("a key must be a plain name"), none twice ("duplicated key"), those of
  /// `required` present ("required key is missing", at the map's line). Records the line of
  /// each key (KeyLine).
  void CheckMap(const YAML::Node& map, const std::string& path,
                const std::vector<std::string>& allowed,
                const std::vector<std::string>& required = {});
  /// map[key], which must be there: "required key is missing" at the map's line.
  YAML::Node Required(const YAML::Node& map, const std::string& path, const char* key) const;
  /// The line of `key_path` or of its longest prefix whose line CheckMap recorded
  /// ("platoon.gains[2]" → the line of "platoon.gains"); 0 if none. For checks made after
  /// reading (a Validate() naming a field).
  int KeyLine(const std::string& key_path) const;

  /// A finite number: "expected a number[, got 'x']", "must be finite, got 'x'".
  double Number(const YAML::Node& node, const std::string& key) const;
  /// A whole number: "expected an integer[, got 'x']".
  std::int64_t Integer(const YAML::Node& node, const std::string& key) const;
  /// A whole number within [min, max]: "must be in MIN..MAX, got x" besides.
  std::int64_t Integer(const YAML::Node& node, const std::string& key, std::int64_t min,
                       std::int64_t max) const;
  /// A scalar's text: "expected a string".
  std::string String(const YAML::Node& node, const std::string& key) const;
  /// A scalar's text, not empty: "expected a non-empty string".
  std::string NonEmptyString(const YAML::Node& node, const std::string& key) const;

 private:
  std::string file_;
  Thrower thrower_;
  std::map<std::string, int> key_lines_;  // key path → 1-based line
};

}  // namespace fdi::io
