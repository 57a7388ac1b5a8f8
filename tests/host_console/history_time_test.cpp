// The times `host_console history --since/--until` (and the web API's ?since=/&until=) take
//: Unix seconds or ISO-8601 UTC within 1970 .. 9999; anything else, 1e300 or NaN
// included, is refused rather than read as "every row".
#include <gtest/gtest.h>

#include <string>

#include "fdi/common/error.hpp"
#include "history_query.hpp"

namespace fdi::services {
namespace {

TEST(HistoryTime, UnixSecondsAndIsoTimesInRange) {
  EXPECT_EQ(ParseTimeMs("0"), 0);
  EXPECT_EQ(ParseTimeMs("1767225600.5"), 1767225600500);
  EXPECT_EQ(ParseTimeMs("2026-01-01T00:00:00"), 1767225600000);
  EXPECT_EQ(ParseTimeMs("2026-01-01T00:00:00Z"), 1767225600000);
  EXPECT_EQ(ParseTimeMs("253402300799"), 253402300799000);
  EXPECT_EQ(ParseTimeMs("9999-12-31T23:59:59"), 253402300799000);
}

TEST(HistoryTime, OutOfRangeAndNonFiniteTimesAreRefused) {
  for (const char* bad : {"1e300", "-1e300", "1e19", "253402300800", "-1", "nan", "inf", "-inf",
                          "1969-12-31T23:59:59", "yesterday", ""}) {
    EXPECT_FALSE(ParseTimeMs(bad).has_value()) << bad;
  }
}

TEST(HistoryTime, TheQueryNamesTheOptionAndTheRange) {
  try {
    MakeHistoryQuery(std::string("1e300"), std::nullopt, std::nullopt, std::nullopt);
    FAIL() << "--since 1e300 was taken";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(),
                 "since '1e300': expected Unix seconds (0 .. 253402300799) or "
                 "YYYY-MM-DDTHH:MM:SS (UTC, 1970 .. 9999)");
  }
  EXPECT_THROW(MakeHistoryQuery(std::nullopt, std::string("nan"), std::nullopt, std::nullopt),
               InvalidArgument);
  const HistoryQuery q =
      MakeHistoryQuery(std::string("10"), std::string("20.5"), std::nullopt, std::nullopt);
  EXPECT_EQ(q.since_unix_ms, 10000);
  EXPECT_EQ(q.until_unix_ms, 20500);
}

}  // namespace
}  // namespace fdi::services
