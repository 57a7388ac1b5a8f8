#include "lab_clock.hpp"

#include <cmath>
#include <cstdio>

namespace fdi::lab {

bool StepDone(const ClockFault& fault, double elapsed_s) {
  return fault.step_at_s >= 0 && elapsed_s >= fault.step_at_s;
}

double OffsetMsAt(const ClockFault& fault, double elapsed_s) {
  // ppm·1e-6 s per s is ppm·1e-3 ms per s.
  double ms = fault.offset_ms + fault.drift_ppm * 1e-3 * elapsed_s;
  if (StepDone(fault, elapsed_s)) ms += fault.step_ms;
  return ms;
}

std::string FaketimeSpec(double offset_ms) {
  // Whole nanoseconds, so that "-0.0000000001" does not print as "-0.000000000".
  const long long ns = std::llround(offset_ms * 1e6);
  const unsigned long long mag = static_cast<unsigned long long>(ns < 0 ? -ns : ns);
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%c%llu.%09llu", ns < 0 ? '-' : '+', mag / 1000000000ULL,
                mag % 1000000000ULL);
  return buffer;
}

}  // namespace fdi::lab
