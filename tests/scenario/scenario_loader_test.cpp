#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "fdi/scenario/scenario.hpp"

namespace fdi::scenario {
namespace {

const char* kMinimal = R"(name: t
duration_s: 10
period_s: 0.01
seed: 3
platoon:
  vehicles: 3
)";

std::string With(const std::string& extra) { return std::string(kMinimal) + extra; }

// Parses `text` and returns the error (fails the test if it loads).
ScenarioError ErrorOf(const std::string& text, const ScenarioOverrides& o = {}) {
  try {
    ParseScenario(text, "test.yaml", o);
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "scenario loaded but should not have:\n" << text;
  return ScenarioError("", 0, "", "");
}

TEST(ScenarioLoader, ShippedPaperScenariosLoad) {
  for (const char* name : {"paper_a", "paper_b", "paper_c"}) {
    const std::string path = std::string(FDI_SOURCE_DIR) + "/deploy/scenarios/" + name + ".yaml";
    const Scenario s = LoadScenarioFile(path);
    EXPECT_EQ(s.name, name);
    EXPECT_EQ(s.sim.platoon.vehicles(), 3);
    EXPECT_DOUBLE_EQ(s.sim.duration_s, 100.0);
    EXPECT_DOUBLE_EQ(s.sim.period_s, 0.01);
  }
  const Scenario a =
      LoadScenarioFile(std::string(FDI_SOURCE_DIR) + "/deploy/scenarios/paper_a.yaml");
  ASSERT_EQ(a.sim.leader_profile.size(), 1u);
  EXPECT_DOUBLE_EQ(a.sim.leader_profile[0].start_s, 67.0);
  EXPECT_DOUBLE_EQ(a.sim.leader_profile[0].magnitude, 0.10);
  EXPECT_TRUE(a.sim.faults.empty());
  const Scenario c =
      LoadScenarioFile(std::string(FDI_SOURCE_DIR) + "/deploy/scenarios/paper_c.yaml");
  ASSERT_EQ(c.sim.faults.size(), 2u);
  EXPECT_EQ(c.sim.faults[1].component, sim::Component::kEncoderRight);
  EXPECT_EQ(c.sim.faults[1].kind, sim::FaultKind::kGain);
  EXPECT_DOUBLE_EQ(*c.sim.faults[1].value, 0.5);
}

TEST(ScenarioLoader, DefaultsAreDesignSection7) {
  const Scenario s = ParseScenario(kMinimal, "test.yaml");
  EXPECT_DOUBLE_EQ(s.sim.platoon.headway_s, 2.0);
  EXPECT_DOUBLE_EQ(s.sim.platoon.gains[2], 1.0);
  EXPECT_DOUBLE_EQ(s.sim.noise.ir_m, 0.005);
  EXPECT_DOUBLE_EQ(s.fdi.theta_m_s, 0.012);
  EXPECT_EQ(s.fdi.confirm_samples, 20);
}

TEST(ScenarioLoader, ScalarsStandForPerVehicleListsAndListsAreKept) {
  const Scenario s = ParseScenario(R"(name: t
duration_s: 10
period_s: 0.01
seed: 3
platoon: {vehicles: 4, gains: 2.0, length_m: [0.2, 0.3, 0.4, 0.5]}
)",
                                   "test.yaml");
  EXPECT_EQ(s.sim.platoon.gains, (std::vector<double>{2, 2, 2, 2}));
  EXPECT_EQ(s.sim.platoon.length_m, (std::vector<double>{0.2, 0.3, 0.4, 0.5}));
}

TEST(ScenarioLoader, OverridesApply) {
  ScenarioOverrides o;
  o.vehicles = 12;
  o.seed = 77;
  const Scenario s = ParseScenario(kMinimal, "test.yaml", o);
  EXPECT_EQ(s.sim.platoon.vehicles(), 12);
  EXPECT_EQ(s.sim.seed, 77u);
}

struct BadCase {
  const char* label;
  std::string text;
  int line;
  const char* key;
  const char* message_part;
};

class ScenarioValidation : public ::testing::TestWithParam<BadCase> {};

TEST_P(ScenarioValidation, NamesFileLineAndKey) {
  const BadCase& c = GetParam();
  const ScenarioError e = ErrorOf(c.text);
  EXPECT_EQ(e.file(), "test.yaml");
  EXPECT_EQ(e.line(), c.line) << e.what();
  EXPECT_EQ(e.key(), c.key) << e.what();
  EXPECT_NE(std::string(e.what()).find(c.message_part), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()).rfind("test.yaml:" + std::to_string(c.line) + ": ", 0), 0u)
      << e.what();
}

INSTANTIATE_TEST_SUITE_P(
    Errors, ScenarioValidation,
    ::testing::Values(
        BadCase{"unknown_top_key", With("colour: red\n"), 7, "colour", "unknown key"},
        BadCase{"unknown_nested_key", With("noise: {ir_mm: 0.1}\n"), 7, "noise.ir_mm",
                "expected one of: ir_m"},
        BadCase{"duplicated_key", With("seed: 4\n"), 7, "seed", "duplicated key"},
        BadCase{"wrong_type",
                "name: t\nduration_s: long\nperiod_s: 0.01\nseed: 1\nplatoon: {vehicles: 3}\n", 2,
                "duration_s", "expected a number, got 'long'"},
        BadCase{"not_integer",
                "name: t\nduration_s: 1\nperiod_s: 0.01\nseed: 1\nplatoon: {vehicles: 2.5}\n", 5,
                "platoon.vehicles", "expected an integer"},
        BadCase{"missing_required", "name: t\nperiod_s: 0.01\nseed: 1\nplatoon: {vehicles: 3}\n", 1,
                "duration_s", "required key is missing"},
        BadCase{"negative_duration",
                "name: t\nduration_s: -5\nperiod_s: 0.01\nseed: 1\nplatoon: {vehicles: 3}\n", 2,
                "duration_s", "must be positive"},
        // A run too long to be finite in practice, or a period that makes it so.
        BadCase{"huge_duration",
                "name: t\nduration_s: 1e17\nperiod_s: 0.01\nseed: 1\nplatoon: {vehicles: 3}\n", 2,
                "duration_s", "at most 1e9 ticks of period_s"},
        BadCase{"absurd_duration",
                "name: t\nduration_s: 1e300\nperiod_s: 0.01\nseed: 1\nplatoon: {vehicles: 3}\n", 2,
                "duration_s", "(duration_s / period_s ≤ 1e9: 1e+07 s at period_s 0.01)"},
        BadCase{"tiny_period",
                "name: t\nduration_s: 100\nperiod_s: 1e-9\nseed: 1\nplatoon: {vehicles: 3}\n", 3,
                "period_s", "within [0.0001, 1] s"},
        BadCase{"long_period",
                "name: t\nduration_s: 100\nperiod_s: 2\nseed: 1\nplatoon: {vehicles: 3}\n", 3,
                "period_s", "within [0.0001, 1] s"},
        BadCase{"too_few_vehicles",
                "name: t\nduration_s: 1\nperiod_s: 0.01\nseed: 1\nplatoon:\n  vehicles: 1\n", 6,
                "platoon.vehicles", "between 2 and 10000"},
        BadCase{"list_length", With("  gains: [1, 2]\n"), 7, "platoon.gains",
                "has 2 entries but there are 3 vehicles"},
        BadCase{"non_positive_gain", With("  gains: [1, -2, 1]\n"), 7, "platoon.gains[1]",
                "must be positive"},
        BadCase{"nan_value", With("  headway_s: .nan\n"), 7, "platoon.headway_s", "must be finite"},
        BadCase{
            "fault_on_missing_vehicle",
            With("faults:\n  - {vehicle: 3, component: gps, kind: bias, value: 1, start_s: 0}\n"),
            8, "faults[0].vehicle", "a vehicle of the platoon, 0..2"},
        BadCase{
            "unknown_component",
            With("faults:\n  - {vehicle: 1, component: lidar, kind: bias, value: 1, start_s: 0}\n"),
            8, "faults[0].component", "unknown component 'lidar'"},
        BadCase{"missing_sensor",
                With("faults:\n  - {vehicle: 0, component: ir_front, kind: bias, value: 1, "
                     "start_s: 0}\n"),
                8, "faults[0].component", "the leader (vehicle 0) has no front IR"},
        BadCase{
            "unknown_kind",
            With("faults:\n  - {vehicle: 1, component: gps, kind: wobble, value: 1, start_s: 0}\n"),
            8, "faults[0].kind", "unknown fault kind 'wobble'"},
        BadCase{"missing_value",
                With("faults:\n  - {vehicle: 1, component: gps, kind: bias, start_s: 0}\n"), 8,
                "faults[0].value", "required for a bias fault"},
        BadCase{"end_before_start",
                With("faults:\n  - {vehicle: 1, component: gps, kind: dropout, start_s: 5,\n     "
                     "end_s: 2}\n"),
                9, "faults[0].end_s", "after start_s"},
        BadCase{"unknown_profile", With("leader:\n  profile:\n    - {kind: zigzag, start_s: 1}\n"),
                9, "leader.profile[0].kind", "unknown profile kind 'zigzag'"},
        BadCase{"profile_missing_key",
                With("leader:\n  profile:\n    - {kind: step, delta_m_s: 0.1}\n"), 9,
                "leader.profile[0].start_s", "required key is missing"},
        BadCase{"noise_negative", With("noise:\n  ir_m: -0.1\n"), 8, "noise.ir_m", "non-negative"},
        BadCase{"gps_rate_too_high", With("noise:\n  gps_rate_hz: 500\n"), 8, "noise.gps_rate_hz",
                "at most 1/period_s"},
        BadCase{"fdi_pole", With("fdi:\n  pole_s: 2\n"), 8, "fdi.pole_s", "negative"},
        BadCase{"radio_unknown_preset", With("radio: {preset: wifi, rsu: {x_m: 0, y_m: 0}}\n"), 7,
                "radio.preset",
                "unknown preset 'wifi' (expected one of: 802.11p-highway, 802.15.4)"},
        BadCase{"radio_without_rsu", With("radio:\n  preset: 802.15.4\n"), 8, "radio.rsu",
                "required key is missing"},
        BadCase{"radio_range_zero",
                With("radio:\n  preset: 802.15.4\n  rsu: {x_m: 0, y_m: 0}\n  range_m: 0\n"), 10,
                "radio.range_m", "must be in (0, 100000] m"},
        BadCase{"radio_rsu_far", With("radio:\n  preset: 802.15.4\n  rsu: {x_m: 1e9, y_m: 0}\n"), 9,
                "radio.rsu.x_m", "within ±1e7 m"},
        BadCase{"radio_shadowing",
                With("radio:\n  preset: 802.15.4\n  rsu: {x_m: 0, y_m: 0}\n  shadowing_db: -1\n"),
                10, "radio.shadowing_db", "must be in [0, 20] dB"},
        BadCase{"radio_unknown_key",
                With("radio:\n  preset: 802.15.4\n  rsu: {x_m: 0, y_m: 0}\n  power_dbm: 3\n"), 10,
                "radio.power_dbm", "unknown key"},
        BadCase{"key_not_a_name", With("[a, b]: 1\n"), 7, "", "a key must be a plain name"},
        BadCase{"malformed_yaml", With("faults: [ {vehicle: 1\n"), 8, "", "malformed YAML"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return info.param.label; });

TEST(ScenarioLoader, TheRadioSectionIsReadWithItsDefaultsLeftUnset) {
  const Scenario none = ParseScenario(kMinimal, "test.yaml");
  EXPECT_FALSE(none.radio.has_value());
  const Scenario s = ParseScenario(
      With("radio:\n  preset: 802.15.4\n  rsu: {x_m: 3.5, y_m: -2}\n  range_m: 6\n"), "test.yaml");
  ASSERT_TRUE(s.radio.has_value());
  EXPECT_EQ(s.radio->preset, "802.15.4");
  EXPECT_DOUBLE_EQ(s.radio->rsu_x_m, 3.5);
  EXPECT_DOUBLE_EQ(s.radio->rsu_y_m, -2);
  EXPECT_EQ(s.radio->range_m, 6.0);
  EXPECT_FALSE(s.radio->shadowing_db.has_value()) << "the preset's";
  EXPECT_FALSE(s.radio->seed.has_value()) << "the scenario's";
}

TEST(ScenarioLoader, VehicleOverrideConflictsWithAList) {
  ScenarioOverrides o;
  o.vehicles = 5;
  const ScenarioError e = ErrorOf(With("  gains: [1, 1, 1]\n"), o);
  EXPECT_EQ(e.key(), "platoon.gains");
  EXPECT_NE(std::string(e.what()).find("(--vehicles 5)"), std::string::npos) << e.what();
}

// A scenario file over 1 MiB is refused before it is parsed (a 50 MB file kept a
// service loading for minutes); so is a device that never ends.
TEST(ScenarioLoader, FileOverOneMebibyteIsRefusedBeforeParsing) {
  const std::string path = ::testing::TempDir() + "/huge_scenario.yaml";
  {
    std::ofstream out(path);
    out << kMinimal << "# " << std::string(kMaxScenarioFileBytes, 'x') << "\n";
  }
  try {
    LoadScenarioFile(path);
    FAIL() << "a scenario of more than 1 MiB loaded";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 0);
    EXPECT_STREQ(e.what(), (path + ": the scenario file is larger than 1 MiB (1048576 bytes), "
                                   "the most a scenario may have")
                               .c_str());
  }
  std::remove(path.c_str());
  EXPECT_THROW(LoadScenarioFile("/dev/zero"), ScenarioError);
  try {
    LoadScenarioFile(::testing::TempDir());
    FAIL() << "a directory loaded";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

TEST(ScenarioLoader, FileOfExactlyTheLimitIsRead) {
  const std::string path = ::testing::TempDir() + "/limit_scenario.yaml";
  {
    std::ofstream out(path);
    const std::string head = std::string(kMinimal) + "# ";
    out << head << std::string(kMaxScenarioFileBytes - head.size() - 1, 'x') << "\n";
  }
  EXPECT_EQ(LoadScenarioFile(path).name, "t");
  std::remove(path.c_str());
}

TEST(ScenarioLoader, MissingFileIsAScenarioError) {
  try {
    LoadScenarioFile("/nonexistent/x.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/x.yaml: cannot open the scenario file");
  }
}

}  // namespace
}  // namespace fdi::scenario
