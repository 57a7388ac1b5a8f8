#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "fdiPubSubTypes.h"
#include "monitor_silence.hpp"

namespace fdi::services {

/// An alarm change as the terminal shows it (live, and in `host_console history`'s text):
/// "RAISED     t=   28.88 s  p0/system/r1 ... system  <message>" (the alarm id padded to 36),
/// "CLEARED    ...", or a diagnosis: "DIAGNOSIS  t=... s  vehicle 1 gps  — <message>"
/// ("CORRECTED  " for a corrected one; "(unmonitored)" for no component).
std::string DescribeChange(const msg::Alarm& a);

/// An acknowledgement as the terminal shows it: "ACK        <alarm id> by <operator>", and
/// " (web)" if it was given on the web console.
std::string DescribeAck(const std::string& alarm_id, const std::string& operator_name, bool web);

/// The live status line of platoon `s.platoon_id()`: its time, MONITOR SILENT with the last
/// run if `age_s` (since the status was received) is beyond kMonitorSilentAfter_s, warming
/// up, each vehicle's state, |r_j|/TA_j, frames (incomplete), the rejected samples if any,
/// and the `stored` changes.
std::string StatusLine(const msg::FleetStatus& s, double age_s, std::int64_t stored);

/// The console's terminal: event lines (changes, acknowledgements) and the status line, on
/// `out`. On a terminal (`tty`) the status line is redrawn in place, and every line printed
/// replaces it (an event line: the next status draws it again); otherwise every line is a line
/// of its own. Quiet, it prints nothing.
class TerminalView {
 public:
  TerminalView(std::FILE* out, bool tty, bool quiet) : out_(out), tty_(tty), quiet_(quiet) {}

  /// Prints an event line (DescribeChange, DescribeAck).
  void PrintEvent(const std::string& line);
  /// Prints the status line: redrawn in place on a terminal, left open for the next one unless
  /// `final_line` (elsewhere always a line of its own).
  void PrintStatus(const std::string& line, bool final_line);
  bool tty() const { return tty_; }
  bool quiet() const { return quiet_; }

 private:
  std::FILE* out_;
  bool tty_;
  bool quiet_;
};

}  // namespace fdi::services
