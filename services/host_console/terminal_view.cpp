#include "terminal_view.hpp"

#include <cmath>
#include <sstream>

#include "fdi/services/conversions.hpp"

namespace fdi::services {

namespace {

// Erases the line the cursor is on (the status line being redrawn) and goes to its start.
constexpr char kEraseLine[] = "\r\033[K";

}  // namespace

std::string DescribeChange(const msg::Alarm& a) {
  char t[32];
  std::snprintf(t, sizeof t, "t=%8.2f s", a.t_s());
  std::ostringstream o;
  if (decision::IsDiagnosis(ToEventType(a.event()))) {
    o << (a.event() == msg::EVENT_DIAGNOSIS ? "DIAGNOSIS  " : "CORRECTED  ") << t << "  vehicle "
      << a.vehicle() << " " << (a.component_name().empty() ? "(unmonitored)" : a.component_name());
    if (!a.candidates().empty()) {
      o << " (";
      for (size_t k = 0; k < a.candidates().size(); ++k) o << (k ? ", " : "") << a.candidates()[k];
      o << ")";
    }
    o << "  — " << a.message();
    return o.str();
  }
  o << (a.state() == msg::STATE_RAISED ? "RAISED     " : "CLEARED    ") << t << "  " << std::left;
  o.width(36);
  o << a.alarm_id() << " " << LevelName(a.level()) << "  " << a.message();
  return o.str();
}

std::string DescribeAck(const std::string& alarm_id, const std::string& operator_name, bool web) {
  return "ACK        " + alarm_id + " by " + operator_name + (web ? " (web)" : "");
}

std::string StatusLine(const msg::FleetStatus& s, double age_s, std::int64_t stored) {
  std::ostringstream o;
  char t[32];
  std::snprintf(t, sizeof t, "t=%7.2f s", s.t_s());
  o << "status platoon " << s.platoon_id() << " " << t << " |";
  // A monitor gone silent: its last status is not news.
  if (age_s > kMonitorSilentAfter_s) {
    char b[96];
    std::snprintf(b, sizeof b, " MONITOR SILENT %.0f s, the last figures of run %s |", age_s,
                  s.monitor_run().c_str());
    o << b;
  }
  if (!s.warmed_up()) o << " warming up |";
  for (const msg::VehicleStatus& v : s.vehicles())
    o << " v" << v.vehicle_id() << ":" << VehicleStateName(v.state());
  o << " | r/TA";
  for (std::size_t j = 0; j < s.residual().size() && j < s.threshold().size(); ++j) {
    char b[24];
    std::snprintf(b, sizeof b, " %.2f", std::abs(s.residual()[j]) / s.threshold()[j]);
    o << b;
  }
  o << " | frames " << s.frames() << " (" << s.incomplete_frames() << " incomplete)";
  const auto bad = s.late_samples() + s.duplicate_samples() + s.unknown_samples() +
                   s.foreign_writer_samples() + s.invalid_samples();
  if (bad) o << " rejected " << bad;
  o << " | stored " << stored;
  return o.str();
}

void TerminalView::PrintEvent(const std::string& line) {
  if (quiet_) return;
  if (tty_) std::fputs(kEraseLine, out_);
  std::fprintf(out_, "%s\n", line.c_str());
  std::fflush(out_);
}

void TerminalView::PrintStatus(const std::string& line, bool final_line) {
  if (quiet_) return;
  if (tty_) std::fputs(kEraseLine, out_);
  // On a terminal the line stays open, to be redrawn; the last one (and elsewhere each) ends.
  std::fprintf(out_, tty_ && !final_line ? "%s" : "%s\n", line.c_str());
  std::fflush(out_);
}

}  // namespace fdi::services
