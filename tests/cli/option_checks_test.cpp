// The command-line checks shared by the fdi tool and the services: what CLI11's own
// validators let through (NaN, a negative seed, an unknown log level) is refused with a message
// naming the option.
#include "fdi/cli/option_checks.hpp"

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace fdi::cli {
namespace {

// Parses `args` (after the program name) into an app with one option checked by `check`; the
// parse error's message, "" if it parsed.
template <class T>
std::string ParseError(const CLI::Validator& check, const std::string& value, T* out) {
  CLI::App app;
  app.add_option("--x", *out)->check(check);
  std::vector<std::string> args{value, "--x"};  // CLI11 takes them in reverse
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(OptionChecks, FiniteRangeRefusesNanAndInfinities) {
  double v = 0;
  for (const char* bad :
       {"nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e400", "0.05", "101"}) {
    const std::string why = ParseError(FiniteRange(0.1, 100.0), bad, &v);
    EXPECT_NE(why.find("--x: must be a finite number in [0.1, 100], got '" + std::string(bad)),
              std::string::npos)
        << bad << ": " << why;
  }
  EXPECT_EQ(ParseError(FiniteRange(0.1, 100.0), "0.1", &v), "");
  EXPECT_DOUBLE_EQ(v, 0.1);
  EXPECT_EQ(ParseError(FiniteRange(0.1, 100.0), "100", &v), "");
  EXPECT_NE(ParseError(FiniteRange(0.1, 100.0), "fast", &v).find("expected a number"),
            std::string::npos);
  // CLI11's own Range lets NaN through: the reason for these checks.
  EXPECT_EQ(ParseError(CLI::Range(0.1, 100.0), "nan", &v), "");
}

TEST(OptionChecks, SecondsArePositiveOrNonNegativeFiniteAndBounded) {
  std::optional<double> v;
  for (const char* bad : {"nan", "inf", "0", "-1", "1e10"}) {
    EXPECT_NE(ParseError(PositiveSeconds(), bad, &v), "") << bad;
  }
  for (const char* bad : {"nan", "-inf", "-0.001", "2e9"}) {
    EXPECT_NE(ParseError(NonNegativeSeconds(), bad, &v), "") << bad;
  }
  EXPECT_EQ(ParseError(PositiveSeconds(), "1e9", &v), "");
  EXPECT_EQ(ParseError(PositiveSeconds(), "0.001", &v), "");
  EXPECT_DOUBLE_EQ(*v, 0.001);
  EXPECT_EQ(ParseError(NonNegativeSeconds(), "0", &v), "");
  EXPECT_NE(ParseError(PositiveSeconds(), "nan", &v).find("(0, 1e+09]"), std::string::npos);
  double scale = 1;
  EXPECT_NE(ParseError(PositiveFinite(), "nan", &scale).find("must be a finite number > 0"),
            std::string::npos);
  EXPECT_NE(ParseError(PositiveFinite(), "0", &scale), "");
  EXPECT_NE(ParseError(PositiveFinite(), "inf", &scale), "");
  EXPECT_EQ(ParseError(PositiveFinite(), "1e300", &scale), "");
}

TEST(OptionChecks, SeedIsAnUnsigned64BitDecimal) {
  std::optional<std::uint64_t> seed;
  for (const char* bad : {"-1", "-0", "+5", "1e3", "0x10", "18446744073709551616", "", " 7"}) {
    const std::string why = ParseError(SeedValue(), bad, &seed);
    EXPECT_NE(why.find("must be an integer in [0, 18446744073709551615]"), std::string::npos)
        << "'" << bad << "': " << why;
  }
  EXPECT_EQ(ParseError(SeedValue(), "18446744073709551615", &seed), "");
  EXPECT_EQ(*seed, 18446744073709551615u);
  EXPECT_EQ(ParseError(SeedValue(), "0", &seed), "");
  EXPECT_EQ(*seed, 0u);
}

TEST(OptionChecks, LogLevelIsOneOfSpdlogsNames) {
  std::string level;
  for (const char* ok : {"trace", "debug", "info", "warn", "error", "critical", "off"}) {
    EXPECT_EQ(ParseError(LogLevelName(), ok, &level), "") << ok;
  }
  for (const char* bad : {"bogus", "INFO", "warning", ""}) {
    EXPECT_NE(ParseError(LogLevelName(), bad, &level).find("not in {"), std::string::npos) << bad;
  }
}

TEST(OptionChecks, CheckFunctionsSayWhy) {
  EXPECT_EQ(CheckFiniteRange("5", 0, 10, false), "");
  EXPECT_EQ(CheckFiniteRange("0", 0, 10, true), "must be a finite number in (0, 10], got '0'");
  EXPECT_EQ(CheckFiniteRange("5x", 0, 10, false), "expected a number in [0, 10], got '5x'");
  EXPECT_EQ(CheckSeed("42"), "");
  EXPECT_NE(CheckSeed("-1"), "");
}

}  // namespace
}  // namespace fdi::cli
