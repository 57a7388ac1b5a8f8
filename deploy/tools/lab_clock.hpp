#pragma once
// A clock fault of an emulated host of the lab (deploy/netlab.sh clock, docs/NETWORK.md "Clock
// faults in the lab"): the offset of the host's CLOCK_REALTIME at a time since the fault was set,
// and libfaketime's spelling of it (its FAKETIME_TIMESTAMP_FILE holds "+S.NNNNNNNNN", seconds).
#include <string>

namespace fdi::lab {

struct ClockFault {
  double offset_ms = 0;   // at the time it was set
  double drift_ppm = 0;   // the offset grows by drift_ppm·1e-6 s per elapsed second
  double step_ms = 0;     // added once, at step_at_s after it was set
  double step_at_s = -1;  // < 0: no step
};

/// The offset [ms] `elapsed_s` seconds after the fault was set:
/// offset + drift·1e-6·elapsed·1000 + (elapsed ≥ step_at ? step : 0).
double OffsetMsAt(const ClockFault& fault, double elapsed_s);

/// Whether the step has happened `elapsed_s` seconds after the fault was set.
bool StepDone(const ClockFault& fault, double elapsed_s);

/// libfaketime's relative offset for `offset_ms`: "+0.300000000", "-1.250000000" (seconds, ns
/// digits, never an exponent: libfaketime reads a letter m/h/d/y in it as a unit).
std::string FaketimeSpec(double offset_ms);

}  // namespace fdi::lab
