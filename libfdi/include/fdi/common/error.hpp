#pragma once

#include <stdexcept>
#include <string>

namespace fdi {

/// Thrown when a caller passes a value outside a function's documented domain. The message
/// names the offending field and the value that was rejected.
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A named field of a configuration broke its rule. `field` is the scenario key path
/// ("platoon.gains[2]", "fdi.component.gps_filter_s"), so that a loader can point at its line
/// without reading the message; what() reads "<field> <problem>", e.g.
/// "platoon.gains[2] must be positive and finite (got -1)".
class FieldError : public InvalidArgument {
 public:
  FieldError(std::string field, std::string problem)
      : InvalidArgument(field + " " + problem),
        field_(std::move(field)),
        problem_(std::move(problem)) {}
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string field_;
  std::string problem_;
};

/// A file given as input cannot be used as it is (malformed CSV, wrong header, ...): bad
/// input, exit status 2. The message names the file and, where known, the line.
class InputError : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

}  // namespace fdi
