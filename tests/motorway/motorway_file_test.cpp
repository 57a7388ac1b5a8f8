// The motorway file's checks: each bad input is refused with a message that names the line, the
// key and what is wrong; a good file gives its RSUs in road order, its platoons' positions and
// its faults' start times (at_m turned into the time the leader gets there).
#include "motorway_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "replace_first.hpp"

namespace fdi::motorway {
namespace {

// Every scenario stands for 3 vehicles and 80 s; actuator_leader.yaml stands for one that does
// not load.
ScenarioFacts Facts(const std::string& path) {
  if (path.find("actuator_leader") != std::string::npos) {
    throw InvalidArgument("actuator_leader.yaml:3: platoon.vehicles: must be ≥ 2");
  }
  return {3, 80.0};
}

const std::string kMotorway = R"(name: test
road_length_m: 2000
channel: 802.11p-highway
rsus:
  - {name: rsu_b, position_m: 900, range_m: 350}
  - {name: rsu_a, position_m: 300, range_m: 350, host: lab-a}
platoons:
  - {platoon: 0, scenario: paper_c.yaml, start_m: 100, speed_m_s: 20}
  - platoon: 4
    scenario: paper_a.yaml
    gap_m: 30
    speed_m_s:
      - {until_s: 30, speed_m_s: 15}
      - {speed_m_s: 25}
faults:
  - {platoon: 0, vehicle: 1, component: ir_front, kind: bias, value: -0.08, at_m: 580}
  - {platoon: 4, vehicle: 2, component: encoder_right, kind: gain, value: 0.5, start_s: 50}
  - {platoon: 4, vehicle: 0, component: gps, kind: dropout, start_s: 60}
)";

std::string ScenariosDir() { return std::string(FDI_SOURCE_DIR) + "/deploy/scenarios"; }

Motorway Parse(const std::string& text) {
  return ParseMotorway(text, "road.yaml", ScenariosDir(), &Facts);
}

std::string With(const std::string& from, const std::string& to, std::string text = kMotorway) {
  return test::ReplaceFirst(std::move(text), from, to);
}

std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const io::FileError& e) {
    return e.what();
  }
  return "";
}

TEST(MotorwayFile, AGoodFileGivesItsRoadRsusPlatoonsAndFaults) {
  const Motorway m = Parse(kMotorway);
  EXPECT_EQ(m.name, "test");
  EXPECT_EQ(m.road_length_m, 2000);
  EXPECT_EQ(m.duration_s, 80) << "the longest scenario's";
  ASSERT_EQ(m.rsus.size(), 2u);
  EXPECT_EQ(m.rsus[0].name, "rsu_a") << "in road order";
  EXPECT_EQ(m.rsus[0].host, "lab-a");
  EXPECT_EQ(m.rsus[1].host, "rsu_b") << "the host defaults to the RSU's name";
  ASSERT_EQ(m.platoons.size(), 2u);
  const MotorwayPlatoon& p0 = m.platoon(0);
  EXPECT_EQ(p0.vehicles, 3);
  EXPECT_EQ(p0.scenario, ScenariosDir() + "/paper_c.yaml");
  EXPECT_DOUBLE_EQ(p0.PositionAt(0, 10.0), 300.0);
  EXPECT_DOUBLE_EQ(p0.PositionAt(2, 10.0), 250.0) << "25 m per vehicle by default";
  const MotorwayPlatoon& p4 = m.platoon(4);
  EXPECT_DOUBLE_EQ(p4.PositionAt(0, 20.0), 300.0);
  EXPECT_DOUBLE_EQ(p4.PositionAt(0, 40.0), 450.0 + 250.0) << "15 m/s for 30 s, then 25";
  EXPECT_DOUBLE_EQ(p4.PositionAt(1, 40.0), 670.0);
  ASSERT_EQ(m.faults.size(), 3u);
  EXPECT_DOUBLE_EQ(m.faults[0].start_s, 24.0) << "the leader at 580 m: (580 − 100)/20";
  EXPECT_DOUBLE_EQ(*m.faults[0].at_m, 580.0);
  EXPECT_DOUBLE_EQ(m.faults[1].start_s, 50.0);
  EXPECT_FALSE(m.faults[2].value.has_value()) << "a dropout needs none";
  EXPECT_THROW(m.platoon(1), InvalidArgument);
  EXPECT_FALSE(m.shadowing_db.has_value()) << "the preset's";
  EXPECT_EQ(m.channel_seed, 1u);
}

TEST(MotorwayFile, TheLabChannelsShadowingAndSeedAreRead) {
  const Motorway m = Parse(With("channel: 802.11p-highway",
                                "channel: 802.11p-highway\nshadowing_db: 1.5\nchannel_seed: 42"));
  EXPECT_DOUBLE_EQ(m.shadowing_db.value_or(-1), 1.5);
  EXPECT_EQ(m.channel_seed, 42u);
}

TEST(MotorwayFile, ALeaderReachesAPositionOnceItsSpeedTakesItThere) {
  MotorwayPlatoon p;
  p.start_m = 100;
  p.speed = {{10, 10.0}, {20, 0.0}, {INFINITY, 5.0}};
  EXPECT_DOUBLE_EQ(p.LeaderReaches(50), 0.0) << "behind its start: from the beginning";
  EXPECT_DOUBLE_EQ(p.LeaderReaches(150), 5.0);
  EXPECT_DOUBLE_EQ(p.LeaderReaches(200), 10.0);
  EXPECT_DOUBLE_EQ(p.LeaderReaches(210), 22.0) << "stopped from 10 to 20 s";
  EXPECT_DOUBLE_EQ(p.PositionAt(0, 15), 200.0);
  p.speed = {{10, 10.0}, {INFINITY, 0.0}};
  EXPECT_TRUE(std::isnan(p.LeaderReaches(210))) << "stopped for good at 200 m";
}

TEST(MotorwayFile, EachMistakeIsNamedWithItsLineAndKey) {
  const std::pair<std::string, std::string> cases[][1] = {
      {{"road.yaml:2: road_length_m: must be > 0",
        With("road_length_m: 2000", "road_length_m: 0")}},
      {{"road.yaml:3: channel: unknown radio preset 'wifi' (expected one of: 802.11p-highway, "
        "802.15.4)",
        With("channel: 802.11p-highway", "channel: wifi")}},
      {{"road.yaml:4: shadowing_db: must be in 0..20 dB, got -1",
        With("channel: 802.11p-highway", "channel: 802.11p-highway\nshadowing_db: -1")}},
      {{"road.yaml:4: channel_seed: must be a whole number in 0..4294967295, got 1.5",
        With("channel: 802.11p-highway", "channel: 802.11p-highway\nchannel_seed: 1.5")}},
      {{"road.yaml:5: rsus[0].position_m: must be on the road (0..2000 m), got 2500",
        With("position_m: 900", "position_m: 2500")}},
      {{"road.yaml:5: rsus[0].range_m: must be > 0, got -1",
        With("range_m: 350}", "range_m: -1}")}},
      {{"road.yaml:6: rsus[1].name: duplicated RSU name 'rsu_b'",
        With("name: rsu_a", "name: rsu_b")}},
      {{"road.yaml:5: rsus[0].name: must match [a-z][a-z0-9_-]*",
        With("name: rsu_b", "name: RSU B")}},
      {{"road.yaml:5: rsus[0].power_dbm: unknown key",
        With("range_m: 350}", "range_m: 350, power_dbm: 3}")}},
      {{"road.yaml:9: platoons[1].platoon: duplicated platoon id 0",
        With("platoon: 4\n", "platoon: 0\n")}},
      {{"road.yaml:8: platoons[0].scenario: no such file: ",
        With("scenario: paper_c.yaml", "scenario: nowhere.yaml")}},
      {{"road.yaml:8: platoons[0].speed_m_s: must be ≥ 0 (the platoon drives one way), got -20",
        With("speed_m_s: 20}", "speed_m_s: -20}")}},
      {{"road.yaml:14: platoons[1].speed_m_s[1].until_s: must be later than the segment before's",
        With("- {speed_m_s: 25}", "- {until_s: 20, speed_m_s: 25}\n      - {speed_m_s: 1}")}},
      {{"road.yaml:16: faults[0].platoon: no such platoon in platoons: 7",
        With("{platoon: 0, vehicle: 1, component: ir_front",
             "{platoon: 7, vehicle: 1, component: ir_front")}},
      {{"road.yaml:16: faults[0].vehicle: must be in 0..2, got 3",
        With("vehicle: 1, component: ir_front", "vehicle: 3, component: ir_front")}},
      {{"road.yaml:16: faults[0].component: unknown component 'radar'",
        With("component: ir_front", "component: radar")}},
      {{"road.yaml:17: faults[1].value: a gain needs a value",
        With("kind: gain, value: 0.5,", "kind: gain,")}},
      {{"road.yaml:16: faults[0]: give exactly one of start_s and at_m",
        With("at_m: 580}", "at_m: 580, start_s: 3}")}},
      {{"road.yaml:17: faults[1].start_s: must be within the run (0..80 s), got 90",
        With("start_s: 50}", "start_s: 90}")}},
      {{"road.yaml:16: faults[0].at_m: platoon 0's leader does not reach it within the run",
        With("at_m: 580}", "at_m: 1990}")}},
  };
  for (const auto& c : cases) {
    const std::string error = ErrorOf(c[0].second);
    EXPECT_EQ(error.rfind(c[0].first, 0), 0u)
        << "expected '" << c[0].first << "'\n     got '" << error << "'";
  }
}

TEST(MotorwayFile, AScenarioThatDoesNotLoadIsNamedWithItsOwnError) {
  const std::string error =
      ErrorOf(With("scenario: paper_c.yaml", "scenario: actuator_leader.yaml"));
  EXPECT_EQ(error.rfind("road.yaml:8: platoons[0].scenario: cannot be loaded: "
                        "actuator_leader.yaml:3: platoon.vehicles: must be ≥ 2",
                        0),
            0u)
      << error;
}

TEST(MotorwayFile, AMissingKeyOrAnEmptyListIsNamed) {
  const std::string no_rsus =
      ErrorOf("name: x\nroad_length_m: 10\nchannel: 802.15.4\nplatoons: []\n");
  EXPECT_NE(no_rsus.find("rsus: required key is missing"), std::string::npos) << no_rsus;
  const std::string empty = ErrorOf(With("faults:", "platoons_unused: 1\nfaults:",
                                         "name: x\nroad_length_m: 10\nchannel: 802.15.4\n"
                                         "rsus: []\nplatoons: []\nfaults:\n"));
  EXPECT_NE(empty.find("platoons_unused: unknown key"), std::string::npos) << empty;
  const std::string no_list =
      ErrorOf("name: x\nroad_length_m: 10\nchannel: 802.15.4\nrsus: []\nplatoons: []\n");
  EXPECT_NE(no_list.find("rsus: expected a list of RSUs"), std::string::npos) << no_list;
}

}  // namespace
}  // namespace fdi::motorway
