// The documented scenario schema (docs/FORMATS.md) and the loader agree: its example, which
// lists every key, loads as it is, with the values it shows; and every key the loader reads in
// the table-driven sections is documented.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "fdi/scenario/scenario.hpp"

namespace fdi::scenario {
namespace {

// The ```yaml block under "## Scenario files".
std::string ReadmeSchema() {
  std::ifstream in(std::string(FDI_SOURCE_DIR) + "/docs/FORMATS.md");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  const std::size_t section = s.find("## Scenario files");
  const std::size_t start = s.find("```yaml\n", section);
  const std::size_t end = s.find("```", start + 8);
  if (section == std::string::npos || start == std::string::npos || end == std::string::npos) {
    return "";
  }
  return s.substr(start + 8, end - start - 8);
}

TEST(ReadmeScenarioKeys, TheReadmeExampleLoadsWithEveryKeyItLists) {
  const std::string yaml = ReadmeSchema();
  ASSERT_FALSE(yaml.empty()) << "no ```yaml block under '## Scenario files' in docs/FORMATS.md";
  Scenario s;
  try {
    s = ParseScenario(yaml, "docs/FORMATS.md (Scenario files)");
  } catch (const ScenarioError& e) {
    FAIL() << "the documented scenario keys are refused by the loader: " << e.what();
  }
  // A few values, to see that the keys were read rather than defaulted.
  EXPECT_EQ(s.name, "paper_c");
  EXPECT_DOUBLE_EQ(s.fdi.gps_filter_s, 1.0);
  EXPECT_DOUBLE_EQ(s.fdi.isolation_window_s, 5.0);
  EXPECT_EQ(s.sim.leader_profile.size(), 3u);
  EXPECT_EQ(s.sim.faults.size(), 1u);
  ASSERT_TRUE(s.radio.has_value());
  EXPECT_EQ(s.radio->preset, "802.15.4");
  EXPECT_EQ(s.radio->seed, std::uint64_t{7});
}

TEST(ReadmeScenarioKeys, EveryFdiKeyIsDocumented) {
  const std::string yaml = ReadmeSchema();
  for (const FdiKey& k : kFdiKeys) {
    EXPECT_NE(yaml.find(std::string(k.name) + ":"), std::string::npos)
        << k.section << "." << k.name << " is read by the loader but not in docs/FORMATS.md";
  }
}

TEST(ReadmeScenarioKeys, AGpsFilterOfZeroIsRefusedWithItsKeyAndLine) {
  try {
    ParseScenario(
        "name: t\nduration_s: 1\nperiod_s: 0.01\nseed: 1\nplatoon: {vehicles: 3}\nfdi:\n"
        "  component: {gps_filter_s: 0}\n",
        "t.yaml");
    FAIL() << "loaded";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "fdi.component.gps_filter_s") << e.what();
    EXPECT_EQ(e.line(), 7) << e.what();
    EXPECT_NE(std::string(e.what()).find("must be positive"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fdi::scenario
