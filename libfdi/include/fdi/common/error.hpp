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

}  // namespace fdi
