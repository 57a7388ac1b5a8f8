// The lab's shared medium (deploy/tools/medium_airtime): the presets, the platoon's airtime by
// its measured traffic model, and the verdict of a platoon against a channel.
#include "medium_airtime.hpp"

#include <gtest/gtest.h>

#include <string>

#include "fdi/common/error.hpp"

namespace fdi::lab {
namespace {

TEST(MediumAirtime, TheTrafficModelIsTheMeasuredFramesPerTick) {
  // Measured 2026-12-24: 9.02, 14.90 and 26.93 frames per tick for 2, 3 and 5 vehicles.
  EXPECT_NEAR(FramesPerTick(2), 9.02, 0.1);
  EXPECT_NEAR(FramesPerTick(3), 14.90, 0.2);
  EXPECT_NEAR(FramesPerTick(5), 26.93, 0.2);
  EXPECT_EQ(FramesPerTick(1), 3.0);
  EXPECT_THROW(FramesPerTick(0), InvalidArgument);
}

TEST(MediumAirtime, ThreeVehiclesAt100HzAreSeventeenTimesAZigbeeChannel) {
  const Medium zigbee = MediumPreset("802.15.4");
  EXPECT_EQ(zigbee.rate_kbit_s, 250);
  const AirtimeNeed n = Need(zigbee, 3, 0.01, 1.0);
  // 15 frames per tick × 100 ticks/s × (250 + 109) bytes × 8.
  EXPECT_NEAR(n.frames_per_s, 1500, 1e-9);
  EXPECT_NEAR(n.kbit_s, 1500 * 359 * 8 / 1e3, 1e-9);
  EXPECT_FALSE(n.fits);
  EXPECT_NEAR(n.share, 4308.0 / 250.0, 1e-9);
  // It would fit at 250e3 / (15 × 359 × 8) ticks per second.
  EXPECT_NEAR(n.fitting_rate_hz, 250e3 / (15 * 359 * 8.0), 1e-9);
  EXPECT_TRUE(Need(zigbee, 3, 0.01 * n.share * (1 + 1e-9), 1.0).fits)
      << "at the fitting rate, it fits";
  const std::string line = Describe(zigbee, n, 3, 0.01, 1.0);
  EXPECT_NE(line.find("3 vehicles at 100 Hz (time-scale 1)"), std::string::npos) << line;
  EXPECT_NE(line.find("4308 kbit/s"), std::string::npos) << line;
  EXPECT_NE(line.find("802.15.4 carries 250 kbit/s: does not fit"), std::string::npos) << line;
}

TEST(MediumAirtime, The80211pChannelCarriesThreeVehiclesButNotAtTimeScale2) {
  const Medium v2x = MediumPreset("802.11p");
  EXPECT_TRUE(Need(v2x, 3, 0.01, 1.0).fits);
  EXPECT_NEAR(Need(v2x, 3, 0.01, 1.0).share, 1500 * 350 * 8 / 6e6, 1e-9);
  EXPECT_FALSE(Need(v2x, 3, 0.01, 2.0).fits) << "twice the ticks per second, twice the airtime";
  EXPECT_FALSE(Need(v2x, 5, 0.01, 1.0).fits);
}

TEST(MediumAirtime, BadInputIsRefusedByName) {
  try {
    MediumPreset("lte");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("802.15.4, 802.11p"), std::string::npos);
  }
  const Medium m{"", 1000, 0};
  EXPECT_THROW(Need(m, 3, 0, 1), InvalidArgument);
  EXPECT_THROW(Need(m, 3, 0.01, -1), InvalidArgument);
  EXPECT_THROW(Need(Medium{"", 0, 0}, 3, 0.01, 1), InvalidArgument);
  EXPECT_EQ(MediumPresetNames().size(), 2u);
}

}  // namespace
}  // namespace fdi::lab
