// The lab's shared medium (deploy/tools/medium_airtime): the presets, the platoon's airtime by
// its measured traffic model, and the verdict of a platoon against a channel.
#include "medium_airtime.hpp"

#include <gtest/gtest.h>

#include <string>

#include "fdi/common/error.hpp"

namespace fdi::lab {
namespace {

TEST(MediumAirtime, TheTrafficModelIsTheMeasuredFramesPerSecond) {
  // Measured 2026-12-24 (medium_airtime.hpp), within 2 %.
  struct Case {
    int vehicles;
    double ticks_per_s, frames_per_s;
  };
  for (const Case& c : {Case{2, 100, 902}, Case{3, 100, 1490}, Case{5, 100, 2693},
                        Case{2, 300, 2111}, Case{3, 300, 3506}, Case{5, 300, 6317}}) {
    EXPECT_NEAR(FramesPerSecond(c.vehicles, c.ticks_per_s), c.frames_per_s, 0.02 * c.frames_per_s)
        << c.vehicles << " vehicles, " << c.ticks_per_s << " ticks/s";
  }
  EXPECT_GT(FramesPerSecond(1, 100), 0.0);
  EXPECT_THROW(FramesPerSecond(0, 100), InvalidArgument);
}

TEST(MediumAirtime, ThreeVehiclesAt100HzAreSeventeenTimesAZigbeeChannel) {
  const Medium zigbee = MediumPreset("802.15.4");
  EXPECT_EQ(zigbee.rate_kbit_s, 250);
  const AirtimeNeed n = Need(zigbee, 3, 0.01, 1.0);
  const double frames = FramesPerSecond(3, 100);
  EXPECT_NEAR(n.frames_per_s, frames, 1e-9);
  EXPECT_NEAR(n.kbit_s, frames * (255 + 109) * 8 / 1e3, 1e-9);
  EXPECT_FALSE(n.fits);
  EXPECT_GT(n.share, 17);
  EXPECT_LT(n.share, 18);
  // 802.15.4 carries 250e3 / ((255 + 109) × 8) = 85.9 frames/s: less than the heartbeats and
  // clock exchanges of three vehicles alone (489/s): it fits at no tick rate.
  EXPECT_EQ(n.fitting_rate_hz, 0.0);
  const Medium slow{"", 2000, 0};
  const AirtimeNeed s = Need(slow, 3, 0.01, 1.0);
  EXPECT_FALSE(s.fits);
  EXPECT_GT(s.fitting_rate_hz, 0.0);
  EXPECT_TRUE(Need(slow, 3, 1.0 / (s.fitting_rate_hz * (1 - 1e-9)), 1.0).fits)
      << "at the fitting rate, it fits";
  const std::string line = Describe(zigbee, n, 3, 0.01, 1.0);
  EXPECT_NE(line.find("3 vehicles at 100 Hz (time-scale 1)"), std::string::npos) << line;
  EXPECT_NE(line.find("802.15.4 carries 250 kbit/s: does not fit"), std::string::npos) << line;
}

TEST(MediumAirtime, The80211pChannelCarriesThreeVehiclesButNotAtTimeScale2) {
  const Medium v2x = MediumPreset("802.11p");
  EXPECT_TRUE(Need(v2x, 3, 0.01, 1.0).fits);
  EXPECT_FALSE(Need(v2x, 3, 0.01, 2.0).fits) << "twice the ticks per second";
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
