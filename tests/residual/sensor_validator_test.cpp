// SensorValidator: NaN is missing, ±Inf non-finite, outside [min, max] out of range, the same
// value `stuck_samples` times in a row stuck; a refused reading does not break a run of
// identical ones apart, and a changing reading is valid again at once.
#include "fdi/residual/sensor_validator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace fdi::residual {
namespace {

TEST(SensorValidator, RefusesEachKindOfBadReadingWithItsReason) {
  SensorValidator v(0.0, 5.0, 0);
  EXPECT_EQ(v.Check(1.0), DataStatus::kValid);
  EXPECT_EQ(v.Check(std::nan("")), DataStatus::kMissing);
  EXPECT_EQ(v.Check(std::numeric_limits<double>::infinity()), DataStatus::kNonFinite);
  EXPECT_EQ(v.Check(-std::numeric_limits<double>::infinity()), DataStatus::kNonFinite);
  EXPECT_EQ(v.Check(-0.001), DataStatus::kOutOfRange);
  EXPECT_EQ(v.Check(5.001), DataStatus::kOutOfRange);
  EXPECT_EQ(v.status(), DataStatus::kOutOfRange);
  EXPECT_EQ(v.Check(0.0), DataStatus::kValid) << "the range is inclusive";
  EXPECT_EQ(v.Check(5.0), DataStatus::kValid);
  EXPECT_EQ(ToString(DataStatus::kOutOfRange), "out_of_range");
  EXPECT_EQ(ToString(DataStatus::kNonFinite), "non_finite");
}

TEST(SensorValidator, TheSameValueStuckSamplesTimesInARowIsStuck) {
  SensorValidator v(-10.0, 10.0, 5);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(v.Check(2.5), DataStatus::kValid) << k;
  EXPECT_EQ(v.Check(2.5), DataStatus::kStuck);
  EXPECT_EQ(v.Check(2.5), DataStatus::kStuck);
  EXPECT_EQ(v.Check(2.5000001), DataStatus::kValid) << "it moves again";
}

TEST(SensorValidator, ZeroStuckSamplesNeverCallsAReadingStuck) {
  SensorValidator v(-10.0, 10.0, 0);
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(v.Check(1.0), DataStatus::kValid) << k;
}

}  // namespace
}  // namespace fdi::residual
