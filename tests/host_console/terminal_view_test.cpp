// The console's terminal (services/host_console/terminal_view.hpp): the lines of a change, an
// acknowledgement and the status, and how they are drawn on a terminal (the status line
// redrawn in place) and elsewhere (a line each).
#include "terminal_view.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace fdi::services {
namespace {

msg::Alarm Raised() {
  msg::Alarm a;
  a.alarm_id("p0/system/r1");
  a.event(msg::EVENT_ALARM_RAISED);
  a.level(msg::LEVEL_SYSTEM);
  a.state(msg::STATE_RAISED);
  a.t_s(28.88);
  a.message("r1 above its threshold (spacing d0)");
  return a;
}

TEST(TerminalView, AnAlarmChangeIsOneLineWithItsPaddedId) {
  EXPECT_EQ(DescribeChange(Raised()),
            "RAISED     t=   28.88 s  p0/system/r1                         system  r1 above its "
            "threshold (spacing d0)");
  msg::Alarm cleared = Raised();
  cleared.event(msg::EVENT_ALARM_CLEARED);
  cleared.state(msg::STATE_CLEARED);
  cleared.t_s(1234.5);
  cleared.message("r1 back");
  EXPECT_EQ(DescribeChange(cleared),
            "CLEARED    t= 1234.50 s  p0/system/r1                         system  r1 back");
}

TEST(TerminalView, ADiagnosisNamesTheVehicleAndComponent) {
  msg::Alarm d = Raised();
  d.event(msg::EVENT_DIAGNOSIS);
  d.level(msg::LEVEL_COMPONENT);
  d.vehicle(1);
  d.component_name("ir_front");
  d.message("vehicle 1 ir_front");
  EXPECT_EQ(DescribeChange(d), "DIAGNOSIS  t=   28.88 s  vehicle 1 ir_front  — vehicle 1 ir_front");
  d.event(msg::EVENT_DIAGNOSIS_CORRECTED);
  d.component_name("");
  EXPECT_EQ(DescribeChange(d).rfind("CORRECTED  t=   28.88 s  vehicle 1 (unmonitored)  — ", 0), 0u)
      << DescribeChange(d);
  // An undetermined one lists the components still open.
  d.event(msg::EVENT_DIAGNOSIS);
  d.component_name("undetermined");
  d.candidates({"ir_front", "ir_rear", "actuator"});
  EXPECT_EQ(
      DescribeChange(d).rfind(
          "DIAGNOSIS  t=   28.88 s  vehicle 1 undetermined (ir_front, ir_rear, actuator)  — ", 0),
      0u)
      << DescribeChange(d);
}

TEST(TerminalView, AnAcknowledgementSaysWhoAndWhetherOnTheWeb) {
  EXPECT_EQ(DescribeAck("p0/system/r1", "alice", false), "ACK        p0/system/r1 by alice");
  EXPECT_EQ(DescribeAck("p0/system/r1", "bob", true), "ACK        p0/system/r1 by bob (web)");
}

msg::FleetStatus Status() {
  msg::FleetStatus s;
  s.platoon_id(2);
  s.t_s(12.25);
  s.warmed_up(true);
  s.monitor_run("run7");
  msg::VehicleStatus v0, v1;
  v0.vehicle_id(0);
  v0.state(msg::VEHICLE_OK);
  v1.vehicle_id(1);
  v1.state(msg::VEHICLE_WARN);
  s.vehicles({v0, v1});
  s.residual({-0.5, 0.1, 9.0});
  s.threshold({1.0, 0.4});  // one threshold fewer: the ratios stop at the shorter
  s.frames(100);
  s.incomplete_frames(3);
  return s;
}

TEST(TerminalView, TheStatusLineOfAMonitorHeard) {
  EXPECT_EQ(StatusLine(Status(), 0.1, 5),
            "status platoon 2 t=  12.25 s | v0:OK v1:WARN | r/TA 0.50 0.25 | frames 100 "
            "(3 incomplete) | stored 5");
}

TEST(TerminalView, TheStatusLineSaysWarmingUpRejectedAndSilent) {
  msg::FleetStatus s = Status();
  s.warmed_up(false);
  s.late_samples(1);
  s.invalid_samples(2);
  const std::string heard = StatusLine(s, kMonitorSilentAfter_s, 0);
  EXPECT_NE(heard.find(" | warming up |"), std::string::npos) << heard;
  EXPECT_NE(heard.find(" rejected 3 | stored 0"), std::string::npos) << heard;
  EXPECT_EQ(heard.find("SILENT"), std::string::npos) << "silent only beyond 2 s: " << heard;
  const std::string silent = StatusLine(s, 7.4, 0);
  EXPECT_NE(silent.find("| MONITOR SILENT 7 s, the last figures of run run7 |"), std::string::npos)
      << silent;
}

// What a TerminalView wrote.
class Captured {
 public:
  Captured() : file_(open_memstream(&data_, &size_)) {}
  ~Captured() {
    std::fclose(file_);
    std::free(data_);
  }
  std::FILE* file() { return file_; }
  std::string text() {
    std::fflush(file_);
    return std::string(data_, size_);
  }

 private:
  char* data_ = nullptr;
  std::size_t size_ = 0;
  std::FILE* file_;
};

TEST(TerminalView, OnATerminalTheStatusLineIsRedrawnAndEachLineReplacesIt) {
  Captured out;
  TerminalView view(out.file(), /*tty=*/true, /*quiet=*/false);
  view.PrintStatus("status 1", false);
  view.PrintStatus("status 2", false);
  view.PrintEvent("RAISED x");
  view.PrintStatus("status 3", true);
  EXPECT_EQ(out.text(), "\r\033[Kstatus 1\r\033[Kstatus 2\r\033[KRAISED x\n\r\033[Kstatus 3\n");
}

TEST(TerminalView, ElsewhereEveryLineIsALineOfItsOwn) {
  Captured out;
  TerminalView view(out.file(), /*tty=*/false, /*quiet=*/false);
  view.PrintStatus("status 1", false);
  view.PrintEvent("ACK y");
  view.PrintStatus("status 2", true);
  EXPECT_EQ(out.text(), "status 1\nACK y\nstatus 2\n");
}

TEST(TerminalView, QuietItPrintsNothing) {
  Captured out;
  TerminalView view(out.file(), /*tty=*/true, /*quiet=*/true);
  view.PrintStatus("status 1", false);
  view.PrintEvent("RAISED x");
  EXPECT_EQ(out.text(), "");
}

}  // namespace
}  // namespace fdi::services
