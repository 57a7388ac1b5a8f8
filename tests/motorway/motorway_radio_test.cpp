// The lab's radio on a motorway: each RSU on the road at its position, each vehicle where the
// motorway file puts it at the time its agent wrote, a tenth of the frames lost at the RSU's
// range (where its monitor still hears the vehicle), more and more beyond.
#include "motorway_radio.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fdi/common/error.hpp"
#include "radio_channel.hpp"

namespace fdi::motorway {
namespace {

Motorway Road() {
  Motorway m;
  m.source = "road.yaml";
  m.channel = "802.11p-highway";
  m.shadowing_db = 0.0;
  m.channel_seed = 3;
  m.rsus = {{"rsu_a", 300, 350, "rsu_a", 1}, {"rsu_b", 900, 400, "rsu_b", 2}};
  MotorwayPlatoon p;
  p.platoon = 2;
  p.vehicles = 3;
  p.start_m = 100;
  p.gap_m = 25;
  p.speed = {{INFINITY, 20.0}};
  m.platoons = {p};
  return m;
}

TEST(MotorwayRadio, TheVehicleIsWhereTheRoadPutsItAtTheTimeItsAgentWrote) {
  const MotorwayRadio r = MotorwayRadioOf(Road(), "rsu_b", 2, 2);
  EXPECT_DOUBLE_EQ(r.setting.rsu_x_m, 900);
  EXPECT_DOUBLE_EQ(r.setting.rsu_y_m, 0);
  // The agent's own track (s 1.3 m, x 0.4, y 7) is the scenario's: only its time counts.
  const io::VehiclePosition at = r.place({10.0, 1.3, 0.4, 7.0});
  EXPECT_DOUBLE_EQ(at.t_s, 10.0);
  EXPECT_DOUBLE_EQ(at.s_m, 100 + 200 - 50) << "the leader at 300 m, vehicle 2 50 m behind";
  EXPECT_DOUBLE_EQ(at.x_m, 250);
  EXPECT_DOUBLE_EQ(at.y_m, 0);
  lab::RadioLink link(r.params, r.setting.rsu_x_m, r.setting.rsu_y_m, r.shadowing_seed, 1);
  link.MoveTo(at);
  EXPECT_DOUBLE_EQ(link.distance_m(), 650);
}

TEST(MotorwayRadio, ATenthOfTheFramesIsLostAtTheRsusRange) {
  for (const char* rsu : {"rsu_a", "rsu_b"}) {
    const MotorwayRadio r = MotorwayRadioOf(Road(), rsu, 2, 0);
    const double range = rsu == std::string("rsu_a") ? 350 : 400;
    EXPECT_NEAR(lab::RangeOf(r.params, 0.1), range, 0.5) << rsu;
    EXPECT_NEAR(lab::Link(r.params, range, 0).loss, 0.1, 1e-3) << rsu;
    EXPECT_LT(lab::Link(r.params, 0.8 * range, 0).loss, 0.02) << rsu;
    // Beyond, heard less and less: half lost some 20 % further (the preset's logistic PER and
    // its path loss of 20 dB a decade), nearly all at twice the range.
    EXPECT_GT(lab::RangeOf(r.params), 1.1 * range) << rsu;
    EXPECT_LT(lab::RangeOf(r.params), 1.4 * range) << rsu;
    EXPECT_GT(lab::Link(r.params, 2 * range, 0).loss, 0.99) << rsu;
    EXPECT_EQ(r.params.shadowing_db, 0.0) << "the file's";
  }
}

TEST(MotorwayRadio, EachRsuHasItsOwnShadowingSeedAndThePresetsSigmaByDefault) {
  Motorway m = Road();
  m.shadowing_db.reset();
  const MotorwayRadio a = MotorwayRadioOf(m, "rsu_a", 2, 0), b = MotorwayRadioOf(m, "rsu_b", 2, 0);
  EXPECT_NE(a.shadowing_seed, b.shadowing_seed);
  EXPECT_EQ(a.params.shadowing_db, lab::RadioPreset("802.11p-highway").shadowing_db);
  m.channel_seed = 4;
  EXPECT_NE(MotorwayRadioOf(m, "rsu_a", 2, 0).shadowing_seed, a.shadowing_seed);
}

TEST(MotorwayRadio, AnRsuPlatoonOrVehicleTheFileDoesNotHaveIsNamed) {
  const Motorway m = Road();
  auto message = [&](const std::string& rsu, int platoon, int vehicle) {
    try {
      MotorwayRadioOf(m, rsu, platoon, vehicle);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message("rsu_z", 2, 0), "no RSU 'rsu_z' in the motorway road.yaml");
  EXPECT_NE(message("rsu_a", 5, 0).find("5"), std::string::npos);
  EXPECT_EQ(message("rsu_a", 2, 3), "platoon 2 of road.yaml has 3 vehicles: no vehicle 3");
  EXPECT_EQ(message("rsu_a", 2, -1), "platoon 2 of road.yaml has 3 vehicles: no vehicle -1");
}

}  // namespace
}  // namespace fdi::motorway
