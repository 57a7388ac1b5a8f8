// The lab's distance-driven radio channel (deploy/tools/radio_channel): the presets' path loss
// against their formulas, the 802.15.4 BER and PER, the loss and retry delay of a link, the
// correlated shadowing's variance and correlation, and the refusals.
#include "radio_channel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fdi/common/error.hpp"

namespace fdi::lab {
namespace {

TEST(RadioChannel, PathLossFollowsEachPresetsFormula) {
  const RadioParams v2x = RadioPreset("802.11p-highway");
  // TR 37.885 highway LOS: 32.4 + 20 log10(d) + 20 log10(5.9).
  EXPECT_NEAR(PathLossDb(v2x, 100), 32.4 + 40 + 20 * std::log10(5.9), 1e-9);
  EXPECT_NEAR(PathLossDb(v2x, 1000) - PathLossDb(v2x, 100), 20, 1e-9) << "20 dB per decade";
  EXPECT_DOUBLE_EQ(PathLossDb(v2x, 0), PathLossDb(v2x, 3)) << "the model holds from 3 m";
  const RadioParams zigbee = RadioPreset("802.15.4");
  EXPECT_NEAR(PathLossDb(zigbee, 1), 40.2, 1e-9);
  EXPECT_NEAR(PathLossDb(zigbee, 10), 40.2 + 25, 1e-9) << "n = 2.5: 25 dB per decade";
  EXPECT_THROW(PathLossDb(zigbee, -1), InvalidArgument);
  EXPECT_THROW(PathLossDb(zigbee, NAN), InvalidArgument);
}

TEST(RadioChannel, TheOqpskBitErrorRateFallsSteeplyAroundZeroDb) {
  // IEEE 802.15.4-2006 E.4.1.8 at −5, 0, +3 dB.
  EXPECT_NEAR(OqpskDsssBitErrorRate(-5), 0.0752, 0.0005);
  EXPECT_NEAR(OqpskDsssBitErrorRate(0), 1.62e-4, 0.01e-4);
  EXPECT_LT(OqpskDsssBitErrorRate(3), 1e-8);
  double last = 1;
  for (double s = -10; s <= 5; s += 0.5) {
    const double ber = OqpskDsssBitErrorRate(s);
    EXPECT_LE(ber, last) << s;
    EXPECT_GE(ber, 0);
    last = ber;
  }
  // PER of the 127-byte frame: 1 − (1 − BER)^(8·133).
  const RadioParams zigbee = RadioPreset("802.15.4");
  const double ber = OqpskDsssBitErrorRate(0);
  EXPECT_NEAR(FrameErrorRate(zigbee, 0), 1 - std::pow(1 - ber, 8 * 133), 1e-12);
}

TEST(RadioChannel, The80211pLinkLosesHalfWhereItsSnrIs5Db) {
  const RadioParams v2x = RadioPreset("802.11p-highway");
  // 23 dBm − PL(d) + 95 dBm = 5 dB at PL = 113 dB: d = 10^((113 − 32.4 − 20 log10 5.9) / 20).
  const double d50 =
      std::pow(10.0, (113.0 + v2x.noise_dbm + 95.0 - 32.4 - 20 * std::log10(5.9)) / 20);
  EXPECT_NEAR(Link(v2x, d50, 0).snr_db, 5.0, 1e-6);
  EXPECT_NEAR(Link(v2x, d50, 0).loss, 0.5, 1e-6);
  EXPECT_EQ(Link(v2x, d50, 0).delay_s, 0) << "broadcast: no retries";
  EXPECT_LT(Link(v2x, 500, 0).loss, 1e-5);
  EXPECT_GT(Link(v2x, 2500, 0).loss, 0.95);
  // 3 dB of shadowing moves the point as 3 dB less transmit power would.
  EXPECT_NEAR(Link(v2x, 1000, 3).snr_db, Link(v2x, 1000, 0).snr_db - 3, 1e-9);
  double last = 0;
  for (double d = 10; d < 4000; d *= 1.2) {
    EXPECT_GE(Link(v2x, d, 0).loss, last) << d;
    last = Link(v2x, d, 0).loss;
  }
}

TEST(RadioChannel, ZigbeeRetriesHideLossAndCostAirtime) {
  const RadioParams zigbee = RadioPreset("802.15.4");
  // Find the distance where one attempt fails half the time.
  double lo = 1, hi = 1000;
  for (int i = 0; i < 100; ++i) {
    const double mid = std::sqrt(lo * hi);
    const LinkQuality q = Link(zigbee, mid, 0);
    (FrameErrorRate(zigbee, q.snr_db) < 0.5 ? lo : hi) = mid;
  }
  const LinkQuality q = Link(zigbee, lo, 0);
  EXPECT_NEAR(q.loss, 0.0625, 1e-3) << "all 4 attempts lost: 0.5^4";
  // 0.5 + 0.25 + 0.125 retries on average, each a 133-byte frame at 250 kbit/s and 1.12 ms.
  EXPECT_NEAR(q.delay_s, 0.875 * (8.0 * 133 / 250e3 + 3.5 * 320e-6), 1e-5);
  EXPECT_GT(lo, 200);
  EXPECT_LT(lo, 400);
}

TEST(RadioChannel, ShadowingHasItsSigmaAndDecorrelatesOverItsDistance) {
  const double sigma = 4, dc = 10;
  Shadowing far(sigma, dc, 3);
  double sum = 0, sum2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double s = far.At(1000.0 * i);  // 100 d_c apart: independent
    sum += s;
    sum2 += s * s;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0, 0.1);
  EXPECT_NEAR(std::sqrt(var), sigma, 0.1);
  // Steps of d_c: the lag-one correlation is e^{−1}.
  Shadowing near(sigma, dc, 5);
  std::vector<double> s;
  for (int i = 0; i < n; ++i) s.push_back(near.At(dc * i));
  double c = 0, v = 0;
  for (int i = 1; i < n; ++i) c += s[i] * s[i - 1];
  for (int i = 0; i < n; ++i) v += s[i] * s[i];
  EXPECT_NEAR(c / v, std::exp(-1.0), 0.03);
  Shadowing again(sigma, dc, 5);
  EXPECT_EQ(again.At(0), s[0]) << "the same seed, the same road";
  EXPECT_EQ(again.At(dc), s[1]);
}

TEST(RadioChannel, SetRangePutsHalfTheFramesLostAtThatDistance) {
  for (const std::string& name : RadioPresetNames()) {
    RadioParams p = RadioPreset(name);
    for (double range : {4.0, 6.0, 40.0, 800.0}) {
      SetRange(&p, range);
      EXPECT_NEAR(Link(p, range, 0).loss, 0.5, 1e-6) << name << " " << range;
      EXPECT_NEAR(RangeOf(p), range, 2e-3) << name;
      EXPECT_LT(Link(p, 0.5 * range, 0).loss, 0.5) << name;
      EXPECT_GT(Link(p, 2 * range, 0).loss, 0.5) << name;
    }
  }
  // The presets' own ranges: 802.15.4 at 0 dBm a few hundred metres, 802.11p at 23 dBm ~2 km
  // (free-space highway line of sight, no interference).
  EXPECT_GT(RangeOf(RadioPreset("802.15.4")), 200);
  EXPECT_LT(RangeOf(RadioPreset("802.15.4")), 400);
  EXPECT_GT(RangeOf(RadioPreset("802.11p-highway")), 1500);
  EXPECT_LT(RangeOf(RadioPreset("802.11p-highway")), 2200);
  RadioParams p = RadioPreset("802.15.4");
  EXPECT_THROW(SetRange(&p, 0), InvalidArgument);
  EXPECT_THROW(SetRange(&p, 2e5), InvalidArgument);
  RadioParams v2x = RadioPreset("802.11p-highway");
  EXPECT_THROW(SetRange(&v2x, 3), InvalidArgument) << "within the model's near field (3 m)";
}

TEST(RadioChannel, SetRangePutsAnyLossAtThatDistance) {
  for (const std::string& name : RadioPresetNames()) {
    for (double loss : {0.01, 0.1, 0.9}) {
      RadioParams p = RadioPreset(name);
      SetRange(&p, 300.0, loss);
      EXPECT_NEAR(Link(p, 300.0, 0).loss, loss, 1e-6) << name << " " << loss;
      EXPECT_NEAR(RangeOf(p, loss), 300.0, 2e-3) << name << " " << loss;
      // Less lost nearer, more further: the loss at ½ lies beyond for a loss below ½.
      EXPECT_EQ(RangeOf(p) > 300.0, loss < 0.5) << name << " " << loss;
    }
  }
  RadioParams p = RadioPreset("802.15.4");
  EXPECT_THROW(SetRange(&p, 100, 0.0), InvalidArgument);
  EXPECT_THROW(SetRange(&p, 100, 1.0), InvalidArgument);
}

TEST(RadioChannel, ADatagramNeedsEveryOneOfItsFrames) {
  const RadioParams zigbee = RadioPreset("802.15.4");
  LinkQuality frame;
  frame.loss = 0.1;
  frame.delay_s = 0.002;
  // 102 bytes of datagram per 802.15.4 frame: 250 bytes are 3 frames.
  const LinkQuality q = Datagram(zigbee, frame, 250);
  EXPECT_NEAR(q.loss, 1 - std::pow(0.9, 3), 1e-12);
  EXPECT_NEAR(q.delay_s, 0.006, 1e-12);
  EXPECT_NEAR(Datagram(zigbee, frame, 102).loss, 0.1, 1e-12) << "one frame";
  EXPECT_NEAR(Datagram(zigbee, frame, 103).loss, 1 - 0.81, 1e-12) << "two frames";
  EXPECT_NEAR(Datagram(zigbee, frame, 0).loss, 0.1, 1e-12) << "a datagram is at least a frame";
  EXPECT_NEAR(Datagram(RadioPreset("802.11p-highway"), frame, 1400).loss, 0.1, 1e-12)
      << "802.11p: one frame up to 2304 bytes";
}

TEST(RadioChannel, TheShadowMapIsTheSamePlaceWhoeverAsksInWhateverOrder) {
  ShadowMap forward(4, 10, 9), backward(4, 10, 9);
  const auto place = [](int k) { return -50 + 0.7 * k; };
  std::vector<double> there;
  for (int k = 0; k <= 500; ++k) there.push_back(forward.At(place(k)));
  for (int k = 500; k >= 0; --k) EXPECT_DOUBLE_EQ(backward.At(place(k)), there[k]) << place(k);
  ShadowMap other(4, 10, 10);
  EXPECT_NE(other.At(100), forward.At(100)) << "another seed, another road";
  // Continuous between its grid points (d_c / 8 apart): no step larger than the process's.
  double last = forward.At(0), largest = 0;
  for (double s = 0.01; s < 100; s += 0.01) {
    largest = std::max(largest, std::abs(forward.At(s) - last));
    last = forward.At(s);
  }
  EXPECT_LT(largest, 1.0);
  EXPECT_THROW(forward.At(NAN), InvalidArgument);
}

TEST(RadioChannel, BadInputIsRefusedByName) {
  try {
    RadioPreset("lte");
    FAIL() << "an unknown preset was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("802.11p-highway, 802.15.4"), std::string::npos);
  }
  EXPECT_THROW(Shadowing(-1, 10, 1), InvalidArgument);
  EXPECT_THROW(Shadowing(3, 0, 1), InvalidArgument);
  EXPECT_EQ(RadioPresetNames().size(), 2u);
}

}  // namespace
}  // namespace fdi::lab
