#include "fdi/decision/data_fault_diagnoser.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fdi/common/error.hpp"

namespace fdi::decision {
namespace {

using residual::DataStatus;

constexpr double kT = 0.01;  // frame period [s]
constexpr int kGps = 6;      // kMonitoredSensorTable: ir_front, ir_rear, encoders, gyro, accel, gps

SensorStatuses AllValid() {
  SensorStatuses s;
  s.fill(DataStatus::kValid);
  return s;
}

// Runs vehicle 1 of 3 from t0 for `frames` frames with `status` (its samples arrive unless
// `arrived` is false); returns what it emitted.
std::vector<FdiEvent> Frames(DataFaultDiagnoser* d, double t0, int frames,
                             const SensorStatuses& status, bool arrived = true) {
  std::vector<FdiEvent> events;
  for (int k = 0; k < frames; ++k) d->Step(1, t0 + k * kT, arrived, status, &events);
  return events;
}

TEST(DataFaultDiagnoser, ASensorRefusedForConfirmSecondsIsDiagnosedOnce) {
  DataFaultDiagnoser d(3, 1.0);
  SensorStatuses gps_missing = AllValid();
  gps_missing[kGps] = DataStatus::kMissing;
  EXPECT_TRUE(Frames(&d, 0.0, 500, AllValid()).empty());
  // Refused from t = 5 s: nothing for 1 s, then one diagnosis, then nothing more.
  const std::vector<FdiEvent> before = Frames(&d, 5.0, 100, gps_missing);
  EXPECT_TRUE(before.empty());
  const std::vector<FdiEvent> after = Frames(&d, 6.0, 300, gps_missing);
  ASSERT_EQ(after.size(), 1u);
  const FdiEvent& e = after[0];
  EXPECT_EQ(e.type, EventType::kDiagnosis);
  EXPECT_EQ(e.level, EventLevel::kData);
  EXPECT_EQ(e.vehicle, 1);
  EXPECT_EQ(e.component, "gps");
  EXPECT_EQ(e.reason, "missing");
  EXPECT_DOUBLE_EQ(e.onset_s, 5.0);
  EXPECT_NEAR(e.t_s, 6.0, 1e-9);
  EXPECT_NE(e.message.find("gps faulty"), std::string::npos) << e.message;
}

TEST(DataFaultDiagnoser, AValidReadingRestartsTheClock) {
  DataFaultDiagnoser d(3, 1.0);
  SensorStatuses stuck = AllValid();
  stuck[0] = DataStatus::kStuck;
  // 0.9 s refused, one valid frame, 0.9 s refused: never 1 s in a row.
  EXPECT_TRUE(Frames(&d, 0.0, 90, stuck).empty());
  EXPECT_TRUE(Frames(&d, 0.9, 1, AllValid()).empty());
  EXPECT_TRUE(Frames(&d, 0.91, 90, stuck).empty());
  // Then long enough: diagnosed, with the onset of this episode.
  const std::vector<FdiEvent> events = Frames(&d, 1.81, 20, stuck);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NEAR(events[0].onset_s, 0.91, 1e-9);
  EXPECT_EQ(events[0].component, "ir_front");
  EXPECT_EQ(events[0].reason, "stuck");
}

TEST(DataFaultDiagnoser, ASilentVehicleIsNotAFaultySensor) {
  DataFaultDiagnoser d(3, 1.0);
  SensorStatuses silent;
  silent.fill(DataStatus::kMissing);
  // Samples without any reading (the leader's absent front IR stays "valid").
  silent[0] = DataStatus::kValid;
  EXPECT_TRUE(Frames(&d, 0.0, 500, silent, /*arrived=*/false).empty());
  // Back, but its gps still gives nothing: the clock starts at the return.
  SensorStatuses gps_missing = AllValid();
  gps_missing[kGps] = DataStatus::kMissing;
  EXPECT_TRUE(Frames(&d, 5.0, 99, gps_missing).empty());
  const std::vector<FdiEvent> events = Frames(&d, 5.99, 5, gps_missing);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NEAR(events[0].onset_s, 5.0, 1e-9);
}

TEST(DataFaultDiagnoser, ALaterLossIsDiagnosedAgainAndVehiclesAreApart) {
  DataFaultDiagnoser d(3, 0.5);
  SensorStatuses accel_bad = AllValid();
  accel_bad[5] = DataStatus::kOutOfRange;
  EXPECT_EQ(Frames(&d, 0.0, 100, accel_bad).size(), 1u);
  EXPECT_TRUE(Frames(&d, 1.0, 10, AllValid()).empty());
  const std::vector<FdiEvent> again = Frames(&d, 1.1, 100, accel_bad);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].component, "accelerometer");
  // Vehicle 2 has its own clocks: nothing of vehicle 1's carries over.
  std::vector<FdiEvent> other;
  for (int k = 0; k < 40; ++k) d.Step(2, 2.0 + k * kT, true, accel_bad, &other);
  EXPECT_TRUE(other.empty());
}

TEST(DataFaultDiagnoser, RefusesBadOptions) {
  EXPECT_THROW(DataFaultDiagnoser(0, 1.0), InvalidArgument);
  EXPECT_THROW(DataFaultDiagnoser(3, 0.0), InvalidArgument);
  EXPECT_THROW(DataFaultDiagnoser(3, NAN), InvalidArgument);
}

}  // namespace
}  // namespace fdi::decision
