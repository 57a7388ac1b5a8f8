#include "fdi/scenario/fdi_params.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "fdi/common/error.hpp"

namespace fdi::scenario {
namespace {

const char* RuleText(ValueRule r) {
  switch (r) {
    case ValueRule::kNegative:
      return "negative (a stable pole)";
    case ValueRule::kPositive:
      return "positive";
    case ValueRule::kNonNegative:
      return "non-negative";
  }
  return "valid";
}

bool Obeys(ValueRule r, double v) {
  if (!std::isfinite(v)) return false;
  switch (r) {
    case ValueRule::kNegative:
      return v < 0.0;
    case ValueRule::kPositive:
      return v > 0.0;
    case ValueRule::kNonNegative:
      return v >= 0.0;
  }
  return false;
}

}  // namespace

void FdiParams::Validate() const {
  for (const FdiKey& k : kFdiKeys) {
    const std::string key = std::string(k.section) + "." + k.name;
    const double v = k.field ? this->*k.field : static_cast<double>(confirm_samples);
    const bool ok = k.field ? Obeys(k.rule, v) : confirm_samples >= 1 && confirm_samples <= 100000;
    if (ok) continue;
    std::ostringstream problem;
    problem << "must be " << (k.field ? RuleText(k.rule) : "in [1, 100000]") << " (got " << v
            << ")";
    throw FieldError(key, problem.str());
  }
}

}  // namespace fdi::scenario
