// The lab's distance-driven channel stage (deploy/tools/radio_stage, radio_link): a link loses
// what the model says at the distance the vehicle's position file gives, follows the file as it
// changes, passes everything before the vehicle is placed, and traces what it set and did.
#include "radio_stage.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "fdi/common/error.hpp"
#include "fdi/io/position_file.hpp"
#include "temp_dir.hpp"

namespace fdi::lab {
namespace {

scenario::RadioSetting Zigbee(double range_m) {
  scenario::RadioSetting r;
  r.preset = "802.15.4";
  r.rsu_x_m = 0;
  r.rsu_y_m = 0;
  r.range_m = range_m;
  r.shadowing_db = 0;
  return r;
}

TEST(RadioLink, LosesWhatTheModelGivesAtItsDistance) {
  const RadioParams p = RadioOf(Zigbee(6));
  RadioLink link(p, 0, 0, 1, 2);
  EXPECT_FALSE(link.placed());
  EXPECT_FALSE(link.Send(250).lost) << "not placed: untouched";
  for (double d : {3.0, 6.5, 8.0}) {
    link.MoveTo({0, d, d * 0.6, d * 0.8});  // (x, y) at distance d from the RSU
    EXPECT_NEAR(link.distance_m(), d, 1e-9);
    const double set = Datagram(p, Link(p, d, 0), 250).loss;
    int lost = 0;
    const int n = 40000;
    for (int i = 0; i < n; ++i) lost += link.Send(250).lost ? 1 : 0;
    // Binomial: within 4 σ.
    EXPECT_NEAR(static_cast<double>(lost) / n, set, 4 * std::sqrt(set * (1 - set) / n) + 1e-9) << d;
  }
}

TEST(RadioLink, BothDirectionsSeeTheSameShadowButLoseIndependently) {
  scenario::RadioSetting r = Zigbee(6);
  r.shadowing_db = 4;
  RadioLink up(RadioOf(r), 0, 0, 5, 100), down(RadioOf(r), 0, 0, 5, 200);
  up.MoveTo({1, 12.5, 6, 0});
  down.MoveTo({1, 12.5, 6, 0});
  EXPECT_DOUBLE_EQ(up.shadowing_db(), down.shadowing_db());
  EXPECT_NE(up.shadowing_db(), 0.0);
  // At the range without shadowing a one-frame datagram is lost half the time: two independent
  // streams agree on about half of them.
  const RadioParams p = RadioOf(Zigbee(6));
  RadioLink a(p, 0, 0, 5, 100), b(p, 0, 0, 5, 200);
  a.MoveTo({1, 12.5, 6, 0});
  b.MoveTo({1, 12.5, 6, 0});
  int same = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) same += a.Send(100).lost == b.Send(100).lost ? 1 : 0;
  EXPECT_NEAR(static_cast<double>(same) / n, 0.5, 0.05) << "two streams";
}

TEST(RadioStage, FollowsThePositionFileAndTracesSetAgainstMeasured) {
  test::TempDir dir;
  const std::string pos = dir.path() + "/agent1", trace = dir.path() + "/trace.tsv";
  {
    RadioStage stage(RadioLink(RadioOf(Zigbee(6)), 0, 0, 1, 1), pos, trace);
    EXPECT_FALSE(stage.Packet(100.0, 250).lost) << "no position file yet: untouched";
    EXPECT_EQ(stage.packets(), 0u);
    io::WritePositionFile(pos, {0, 2, 2, 0});
    double now = 100.05;
    for (int i = 0; i < 1000; ++i) stage.Packet(now += 1e-3, 250);
    EXPECT_EQ(stage.dropped(), 0u) << "2 m from an RSU of 6 m range";
    io::WritePositionFile(pos, {1, 30, 30, 0});
    now += 0.1;  // past the re-read interval
    for (int i = 0; i < 1000; ++i) stage.Packet(now += 1e-3, 250);
    EXPECT_EQ(stage.dropped(), 1000u) << "30 m: out of range";
    EXPECT_NEAR(stage.link().distance_m(), 30, 1e-9);
    EXPECT_NE(stage.Summary().find("2000 datagrams, 1000 dropped (50.00 %), distance 2.0..30.0 m"),
              std::string::npos)
        << stage.Summary();
  }
  std::ifstream in(trace);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("# unix_s t_s s_m distance_m", 0), 0u) << line;
  int rows = 0, out_of_range = 0;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    double unix_s, t, s, d, shadow, snr, set;
    unsigned long long packets, dropped;
    ASSERT_TRUE(fields >> unix_s >> t >> s >> d >> shadow >> snr >> set >> packets >> dropped)
        << line;
    ++rows;
    if (d > 20) {
      ++out_of_range;
      EXPECT_EQ(dropped, packets);
      EXPECT_NEAR(set, 1.0, 1e-9);
    }
  }
  EXPECT_EQ(rows, 2) << "a line per position";
  EXPECT_EQ(out_of_range, 1);
}

TEST(RadioStage, ATraceThatCannotBeWrittenIsRefusedByName) {
  try {
    RadioStage stage(RadioLink(RadioOf(Zigbee(6)), 0, 0, 1, 1), "/nonexistent/p",
                     std::string("/nonexistent/dir/trace"));
    FAIL() << "accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/trace"), std::string::npos);
  }
}

TEST(PositionFile, RoundTripsAndRefusesWhatIsNotFourNumbers) {
  test::TempDir dir;
  const std::string f = dir.path() + "/p";
  EXPECT_FALSE(io::ReadPositionFile(f).has_value()) << "absent";
  io::WritePositionFile(f, {12.5, 3.25, -1.5, 2});
  const auto at = io::ReadPositionFile(f);
  ASSERT_TRUE(at.has_value());
  EXPECT_DOUBLE_EQ(at->t_s, 12.5);
  EXPECT_DOUBLE_EQ(at->s_m, 3.25);
  EXPECT_DOUBLE_EQ(at->x_m, -1.5);
  EXPECT_DOUBLE_EQ(at->y_m, 2);
  EXPECT_FALSE(std::ifstream(f + ".tmp").good()) << "renamed into place";
  std::ofstream(f) << "1 2 nan 4\n";
  EXPECT_FALSE(io::ReadPositionFile(f).has_value());
  std::ofstream(f) << "1 2 3\n";
  EXPECT_FALSE(io::ReadPositionFile(f).has_value());
  EXPECT_THROW(io::WritePositionFile("/nonexistent/dir/p", {}), InvalidArgument);
}

}  // namespace
}  // namespace fdi::lab
