// LoadFleetFile: the platoons of a roadside unit, each with its scenario (relative to the
// file), overrides, and a clear refusal naming the file, line and key of every mistake.
#include "fleet_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "fdi/common/error.hpp"

namespace fdi::services {
namespace {

namespace fs = std::filesystem;

class FleetFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fleet_file_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "scenarios");
    std::ofstream(dir_ / "scenarios" / "a.yaml") << "name: a\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& text) {
    const fs::path p = dir_ / "fleet.yaml";
    std::ofstream(p) << text;
    return p.string();
  }
  // The message of the refusal of `text`, "" if it was accepted.
  std::string Refusal(const std::string& text) {
    try {
      LoadFleetFile(Write(text));
    } catch (const InvalidArgument& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

TEST_F(FleetFileTest, ReadsEachPlatoonWithItsScenarioRelativeToTheFile) {
  const std::vector<RunSelection> runs =
      LoadFleetFile(Write("platoons:\n"
                          "  - {platoon: 0, scenario: scenarios/a.yaml}\n"
                          "  - {platoon: 7, scenario: scenarios/a.yaml, duration_s: 12.5, seed: 3, "
                          "vehicles: 5}\n"));
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].platoon, 0);
  EXPECT_EQ(fs::path(runs[0].scenario), (dir_ / "scenarios" / "a.yaml").lexically_normal());
  EXPECT_FALSE(runs[0].duration_s || runs[0].seed || runs[0].vehicles);
  EXPECT_EQ(runs[1].platoon, 7);
  EXPECT_EQ(*runs[1].duration_s, 12.5);
  EXPECT_EQ(*runs[1].seed, 3u);
  EXPECT_EQ(*runs[1].vehicles, 5);
}

TEST_F(FleetFileTest, RefusesEveryMistakeNamingTheLineAndKey) {
  const struct {
    const char* text;
    const char* expected;
  } cases[] = {
      {"platoons: []\n", "platoons: a list of one platoon or more is required"},
      {"- 1\n", "a fleet file is a map"},
      {"platoon: [\n", "not YAML"},
      {"platoons:\n  - {platoon: 0, scenario: scenarios/a.yaml}\nextra: 1\n",
       ":3: extra: unknown key"},
      {"platoons:\n  - {platoon: 0}\n", "platoons[0].scenario: is required"},
      {"platoons:\n  - {scenario: scenarios/a.yaml}\n", "platoons[0].platoon: is required"},
      {"platoons:\n  - {platoon: -1, scenario: scenarios/a.yaml}\n",
       "platoons[0].platoon: must be a whole number in 0"},
      {"platoons:\n  - {platoon: 1.5, scenario: scenarios/a.yaml}\n", "must be a whole number"},
      {"platoons:\n  - {platoon: x, scenario: scenarios/a.yaml}\n", "not 'x'"},
      {"platoons:\n  - {platoon: 0, scenario: scenarios/a.yaml}\n"
       "  - {platoon: 0, scenario: scenarios/a.yaml}\n",
       ":3: platoons[1].platoon: platoon 0 is listed twice"},
      {"platoons:\n  - {platoon: 0, scenario: nowhere.yaml}\n",
       "platoons[0].scenario: no such file"},
      {"platoons:\n  - {platoon: 0, scenario: scenarios/a.yaml, duration_s: .nan}\n",
       "platoons[0].duration_s: must be finite and > 0"},
      {"platoons:\n  - {platoon: 0, scenario: scenarios/a.yaml, duration_s: 0}\n",
       "must be finite and > 0"},
      {"platoons:\n  - {platoon: 0, scenario: scenarios/a.yaml, seed: -2}\n",
       "platoons[0].seed: must be a whole number"},
      {"platoons:\n  - {platoon: 0, scenario: scenarios/a.yaml, vehicles: 1}\n",
       "platoons[0].vehicles: must be a whole number in 2"},
      {"platoons:\n  - {platoon: 0, scenario: scenarios/a.yaml, colour: red}\n",
       "platoons[0].colour: unknown key"},
      {"platoons:\n  - 3\n", "platoons[0]: each platoon is a map"},
  };
  for (const auto& c : cases) {
    const std::string why = Refusal(c.text);
    EXPECT_NE(why.find(c.expected), std::string::npos) << c.text << " → " << why;
    EXPECT_NE(why.find("fleet.yaml"), std::string::npos) << why;
  }
}

TEST_F(FleetFileTest, AMissingFileIsRefused) {
  try {
    LoadFleetFile((dir_ / "none.yaml").string());
    FAIL() << "accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("none.yaml: cannot be read"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace fdi::services
