#include "event_format.hpp"

#include <cmath>
#include <cstdio>

namespace fdi::cli {

std::string FormatEvent(const decision::FdiEvent& e) {
  char head[96];
  std::snprintf(head, sizeof head, "%8.2f s  %-9s  %-19s ", e.t_s,
                std::string(decision::ToString(e.level)).c_str(),
                std::string(decision::ToString(e.type)).c_str());
  std::string line = head;
  if (decision::IsDiagnosis(e.type)) {
    line += ">> " + e.message;
    if (std::isfinite(e.onset_s)) {
      char onset[48];
      std::snprintf(onset, sizeof onset, " [first alarm %.2f s]", e.onset_s);
      line += onset;
    }
    return line;
  }
  line += e.message;
  if (std::isfinite(e.value) && std::isfinite(e.threshold)) {
    char values[80];
    std::snprintf(values, sizeof values, "  (value %.4g, threshold %.4g)", e.value, e.threshold);
    line += values;
  }
  return line;
}

}  // namespace fdi::cli
