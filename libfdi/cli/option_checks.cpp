#include "fdi/cli/option_checks.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace fdi::cli {
namespace {

std::string Number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

std::string CheckFiniteRange(const std::string& text, double min, double max, bool min_exclusive) {
  // No upper bound but the largest double: say "> min" rather than print 1.79769e+308.
  const std::string range =
      max == std::numeric_limits<double>::max()
          ? std::string(min_exclusive ? "> " : ">= ") + Number(min)
          : "in " + std::string(min_exclusive ? "(" : "[") + Number(min) + ", " + Number(max) + "]";
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0') {
    return "expected a number " + range + ", got '" + text + "'";
  }
  const bool below = min_exclusive ? !(v > min) : !(v >= min);
  if (!std::isfinite(v) || errno == ERANGE || below || !(v <= max)) {
    return "must be a finite number " + range + ", got '" + text + "'";
  }
  return "";
}

std::string CheckSeed(const std::string& text) {
  const std::string problem =
      "must be an integer in [0, 18446744073709551615] (2^64 - 1), got '" + text + "'";
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return problem;
  errno = 0;
  (void)std::strtoull(text.c_str(), nullptr, 10);
  return errno == ERANGE ? problem : "";
}

CLI::Validator FiniteRange(double min, double max) {
  return CLI::Validator(
      [min, max](std::string& text) { return CheckFiniteRange(text, min, max, false); },
      "FINITE in [" + Number(min) + ", " + Number(max) + "]");
}

CLI::Validator PositiveFinite() {
  return CLI::Validator(
      [](std::string& text) {
        return CheckFiniteRange(text, 0.0, std::numeric_limits<double>::max(), true);
      },
      "FINITE > 0");
}

CLI::Validator PositiveSeconds() {
  return CLI::Validator(
      [](std::string& text) { return CheckFiniteRange(text, 0.0, kMaxOptionSeconds, true); },
      "SECONDS > 0");
}

CLI::Validator NonNegativeSeconds() {
  return CLI::Validator(
      [](std::string& text) { return CheckFiniteRange(text, 0.0, kMaxOptionSeconds, false); },
      "SECONDS >= 0");
}

CLI::Validator SeedValue() {
  return CLI::Validator([](std::string& text) { return CheckSeed(text); }, "UINT64");
}

CLI::Validator LogLevelName() {
  return CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"});
}

}  // namespace fdi::cli
