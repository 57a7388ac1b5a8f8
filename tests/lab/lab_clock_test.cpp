// The offset a lab host's clock is due at a time since its clock was set (offset, drift, step),
// and the text of libfaketime's offset file for it: what netlab_clock's stage writes.
#include "lab_clock.hpp"

#include <gtest/gtest.h>

namespace fdi::lab {
namespace {

TEST(LabClock, ConstantOffsetStaysPut) {
  const ClockFault f{-300.25, 0, 0, -1};
  EXPECT_DOUBLE_EQ(OffsetMsAt(f, 0), -300.25);
  EXPECT_DOUBLE_EQ(OffsetMsAt(f, 3600), -300.25);
  EXPECT_FALSE(StepDone(f, 1e9));
}

TEST(LabClock, DriftGrowsByPpmPerSecond) {
  // 200 ppm: 0.2 ms per s, 720 ms per hour.
  const ClockFault f{10, 200, 0, -1};
  EXPECT_NEAR(OffsetMsAt(f, 1), 10.2, 1e-12);
  EXPECT_NEAR(OffsetMsAt(f, 3600), 730, 1e-9);
  const ClockFault slow{0, -50, 0, -1};
  EXPECT_NEAR(OffsetMsAt(slow, 10), -0.5, 1e-12);
}

TEST(LabClock, StepComesAtItsTime) {
  const ClockFault f{0, 0, 1000, 2};
  EXPECT_FALSE(StepDone(f, 1.999));
  EXPECT_DOUBLE_EQ(OffsetMsAt(f, 1.999), 0);
  EXPECT_TRUE(StepDone(f, 2));
  EXPECT_DOUBLE_EQ(OffsetMsAt(f, 2), 1000);
  // A step at 0 is there from the start; with a drift both add up.
  EXPECT_TRUE(StepDone(ClockFault{0, 0, -5, 0}, 0));
  EXPECT_NEAR(OffsetMsAt(ClockFault{300, 200, -1000, 2}, 5), 300 + 1 - 1000, 1e-9);
}

TEST(LabClock, FaketimeSpecIsSecondsWithNanoseconds) {
  EXPECT_EQ(FaketimeSpec(300), "+0.300000000");
  EXPECT_EQ(FaketimeSpec(-300), "-0.300000000");
  EXPECT_EQ(FaketimeSpec(0), "+0.000000000");
  EXPECT_EQ(FaketimeSpec(1234.5), "+1.234500000");
  EXPECT_EQ(FaketimeSpec(-86400000), "-86400.000000000");
  // A nanosecond in digits, never an exponent.
  EXPECT_EQ(FaketimeSpec(1e-6), "+0.000000001");
  EXPECT_EQ(FaketimeSpec(-1e-6), "-0.000000001");
  // Below half a nanosecond: zero, with a plus.
  EXPECT_EQ(FaketimeSpec(-1e-8), "+0.000000000");
}

}  // namespace
}  // namespace fdi::lab
