#pragma once

#include <chrono>

namespace fdi::services {

/// `s` seconds (an option's value, finite and ≥ 0 once checked) as a duration of the steady
/// clock the services time their waits and timeouts with, rounded toward zero to its tick.
inline std::chrono::steady_clock::duration SteadySeconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(s));
}

}  // namespace fdi::services
