// Invalid data (NaN, ±Inf, absurd values, stuck readings, dropouts) in any field never crashes
// the pipeline, never raises a fault alarm on another vehicle, and is reported.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pipeline_runner.hpp"

namespace fdi::testing {
namespace {

enum class Field {
  kIrFront,
  kIrRear,
  kWheelLeft,
  kWheelRight,
  kGyro,
  kAccel,
  kGps,
  kRoadside,
  kVRef
};
enum class Corruption { kNaN, kInf, kAbsurd, kStuck };

struct Case {
  Field field;
  Corruption corruption;
};

const char* FieldName(Field f) {
  switch (f) {
    case Field::kIrFront:
      return "ir_front";
    case Field::kIrRear:
      return "ir_rear";
    case Field::kWheelLeft:
      return "encoder_left";
    case Field::kWheelRight:
      return "encoder_right";
    case Field::kGyro:
      return "gyro";
    case Field::kAccel:
      return "accelerometer";
    case Field::kGps:
      return "gps";
    case Field::kRoadside:
      return "roadside";
    case Field::kVRef:
      return "v_ref";
  }
  return "";
}

const char* CorruptionName(Corruption c) {
  switch (c) {
    case Corruption::kNaN:
      return "nan";
    case Corruption::kInf:
      return "inf";
    case Corruption::kAbsurd:
      return "absurd";
    case Corruption::kStuck:
      return "stuck";
  }
  return "";
}

constexpr int kVehicle = 1;
constexpr double kFrom = 20.0, kTo = 23.0;

class InvalidData : public ::testing::TestWithParam<Case> {};

TEST_P(InvalidData, IsReportedAndBlamesNoOtherVehicle) {
  const Case c = GetParam();
  sim::SimulationConfig cfg;
  cfg.platoon = model::PlatoonParams::Uniform(3);
  cfg.duration_s = 35.0;
  cfg.seed = 5;
  std::vector<double> frozen;
  auto corrupt = [&](double* x, int slot) {
    if (static_cast<int>(frozen.size()) <= slot) frozen.resize(slot + 1, NAN);
    switch (c.corruption) {
      case Corruption::kNaN:
        *x = std::numeric_limits<double>::quiet_NaN();
        break;
      case Corruption::kInf:
        *x = slot % 2 ? -INFINITY : INFINITY;
        break;
      case Corruption::kAbsurd:
        *x = 1e9;
        break;
      case Corruption::kStuck:
        if (std::isnan(frozen[slot])) frozen[slot] = *x;
        *x = frozen[slot];
        break;
    }
  };
  const auto events = RunPipeline(cfg, OptionsFor(cfg), [&](pipeline::MonitorFrame* f) {
    if (f->t_s < kFrom || f->t_s >= kTo) return;
    sim::SensorSample& s = f->samples[kVehicle];
    switch (c.field) {
      case Field::kIrFront:
        corrupt(&s.ir_front_m, 0);
        break;
      case Field::kIrRear:
        corrupt(&s.ir_rear_m, 0);
        break;
      case Field::kWheelLeft:
        corrupt(&s.wheel_left_rad_s, 0);
        break;
      case Field::kWheelRight:
        corrupt(&s.wheel_right_rad_s, 0);
        break;
      case Field::kGyro:
        corrupt(&s.gyro_rad_s, 0);
        break;
      case Field::kAccel:
        corrupt(&s.accel_m_s2, 0);
        break;
      case Field::kGps:
        if (s.gps_fresh || c.corruption != Corruption::kStuck) {
          corrupt(&s.gps_lat_deg, 0);
          corrupt(&s.gps_lon_deg, 1);
        }
        break;
      case Field::kRoadside:
        corrupt(&f->roadside_gap_m[kVehicle - 1], 0);
        break;
      case Field::kVRef:
        for (sim::SensorSample& each : f->samples) corrupt(&each.v_ref_m_s, 0);
        break;
    }
  });
  bool reported = false, restored = false;
  int data_diagnoses = 0;
  for (const FdiEvent& e : events) {
    if (e.type == EventType::kDiagnosis && e.level == EventLevel::kData) {
      // Refused for the whole 3 s while the vehicle's other sensors are valid: the sensor is
      // diagnosed once, pipeline::PipelineOptions::data_fault_s after its first refusal.
      ++data_diagnoses;
      EXPECT_EQ(e.vehicle, kVehicle) << Describe(events);
      EXPECT_EQ(e.component, FieldName(c.field)) << Describe(events);
      EXPECT_GE(e.onset_s, kFrom);
      EXPECT_NEAR(e.t_s - e.onset_s, 1.0, 0.011);
      EXPECT_LT(e.t_s, kTo + 0.2);
      EXPECT_FALSE(e.reason.empty());
      continue;
    }
    const bool about_field =
        e.component == FieldName(c.field) &&
        (c.field == Field::kRoadside ? e.spacing == kVehicle - 1 : e.vehicle == kVehicle);
    if (e.type == EventType::kInvalidData && about_field) {
      reported = true;
      EXPECT_GE(e.t_s, kFrom);
      EXPECT_FALSE(e.reason.empty());
    }
    if (e.type == EventType::kDataRestored && about_field) restored = true;
    if (e.type == EventType::kAlarmRaised || e.type == EventType::kDiagnosis) {
      // A stuck reading looks valid until it is recognised: only then may the vehicle's own
      // residuals see it, and never another vehicle's.
      EXPECT_TRUE(c.corruption == Corruption::kStuck && e.vehicle == kVehicle &&
                  e.level == EventLevel::kComponent)
          << Describe(events);
    }
  }
  if (c.field != Field::kVRef) {  // v_ref is a broadcast value, held silently
    EXPECT_TRUE(reported) << Describe(events);
    EXPECT_TRUE(restored) << Describe(events);
  }
  // A vehicle's own sensor is diagnosed; the roadside sensor is the RSU's (its data events
  // say it) and v_ref no sensor's.
  const bool vehicle_sensor = c.field != Field::kVRef && c.field != Field::kRoadside;
  EXPECT_EQ(data_diagnoses, vehicle_sensor ? 1 : 0) << Describe(events);
}

std::vector<Case> AllCases() {
  std::vector<Case> cases;
  for (Field f : {Field::kIrFront, Field::kIrRear, Field::kWheelLeft, Field::kWheelRight,
                  Field::kGyro, Field::kAccel, Field::kGps, Field::kRoadside, Field::kVRef}) {
    for (Corruption c :
         {Corruption::kNaN, Corruption::kInf, Corruption::kAbsurd, Corruption::kStuck}) {
      cases.push_back({f, c});
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(EveryFieldEveryCorruption, InvalidData, ::testing::ValuesIn(AllCases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return std::string(FieldName(info.param.field)) + "_" +
                                  CorruptionName(info.param.corruption);
                         });

TEST(InvalidData, WrongFrameShapeIsRejectedWithAMessage) {
  sim::SimulationConfig cfg;
  cfg.platoon = model::PlatoonParams::Uniform(3);
  pipeline::FdiPipeline fdi(OptionsFor(cfg));
  pipeline::MonitorFrame frame;
  frame.samples.resize(2);
  frame.roadside_gap_m.resize(1);
  std::vector<FdiEvent> events;
  try {
    fdi.Step(frame, &events);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("the platoon has 3 vehicles"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace fdi::testing
