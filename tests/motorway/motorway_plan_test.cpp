// The motorway plan against positions worked out by hand: RSUs hearing [−50, 650], [550, 1250]
// and [1270, 1970] m; a platoon of 3 vehicles 25 m apart, its leader from 100 m at 20 m/s, so
// the whole platoon is in [s − 50, s] with s = 100 + 20t. rsu_a hears all of it until s = 650
// (27.5 s), rsu_b from s − 50 = 550 (25 s) to s = 1250 (57.5 s), rsu_c from s − 50 = 1270 (61 s).
#include "motorway_plan.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fdi::motorway {
namespace {

constexpr double kStep = 0.01;

Motorway Road() {
  Motorway m;
  m.name = "test";
  m.road_length_m = 2000;
  m.duration_s = 80;
  m.rsus = {{"rsu_a", 300, 350, "rsu_a", 0},
            {"rsu_b", 900, 350, "rsu_b", 0},
            {"rsu_c", 1620, 350, "rsu_c", 0}};
  MotorwayPlatoon p;
  p.platoon = 3;
  p.vehicles = 3;
  p.start_m = 100;
  p.gap_m = 25;
  p.speed = {{INFINITY, 20.0}};
  m.platoons = {p};
  return m;
}

TEST(MotorwayPlan, TheResponsibleRsuIsTheOneThatBeganToHearThePlatoonLast) {
  const auto plans = PlanMotorway(Road(), kStep);
  ASSERT_EQ(plans.size(), 1u);
  const PlatoonPlan& p = plans[0];
  EXPECT_EQ(p.platoon, 3);
  ASSERT_EQ(p.timeline.size(), 4u);
  EXPECT_EQ(p.timeline[0].rsu, "rsu_a");
  EXPECT_NEAR(p.timeline[0].when.from_s, 0.0, 1e-9);
  EXPECT_NEAR(p.timeline[0].when.to_s, 25.0, kStep + 1e-9) << "rsu_b takes over as it hears all";
  EXPECT_EQ(p.timeline[1].rsu, "rsu_b");
  EXPECT_NEAR(p.timeline[1].when.to_s, 57.5, kStep + 1e-9);
  EXPECT_EQ(p.timeline[2].rsu, "") << "the gap";
  EXPECT_NEAR(p.timeline[2].when.to_s, 61.0, kStep + 1e-9);
  EXPECT_EQ(p.timeline[3].rsu, "rsu_c");
  EXPECT_NEAR(p.timeline[3].when.to_s, 80.0, 1e-9);
  for (size_t k = 1; k < p.timeline.size(); ++k) {
    EXPECT_DOUBLE_EQ(p.timeline[k].when.from_s, p.timeline[k - 1].when.to_s) << "back to back";
  }
  ASSERT_EQ(p.handovers.size(), 2u);
  EXPECT_EQ(p.handovers[0].from, "rsu_a");
  EXPECT_EQ(p.handovers[0].to, "rsu_b");
  EXPECT_NEAR(p.handovers[0].t_s, 25.0, kStep + 1e-9);
  EXPECT_NEAR(p.handovers[0].overlap_s, 2.5, 2 * kStep + 1e-9) << "until rsu_a stops at 27.5 s";
  EXPECT_EQ(p.handovers[0].gap_s, 0.0);
  EXPECT_EQ(p.handovers[1].from, "rsu_b");
  EXPECT_EQ(p.handovers[1].to, "rsu_c");
  EXPECT_NEAR(p.handovers[1].gap_s, 3.5, 2 * kStep + 1e-9);
  EXPECT_EQ(p.handovers[1].overlap_s, 0.0);
  ASSERT_EQ(p.gaps.size(), 1u);
  EXPECT_NEAR(p.gaps[0].length_s(), 3.5, 2 * kStep + 1e-9);
  ASSERT_EQ(p.coverage.size(), 3u);
  EXPECT_EQ(p.coverage[0].rsu, "rsu_a");
  EXPECT_NEAR(p.coverage[0].when.to_s, 27.5, kStep + 1e-9);
}

TEST(MotorwayPlan, APlatoonNoRsuHearsIsOneGapAndAStopInsideOneCoverageNoHandover) {
  Motorway far = Road();
  far.rsus = {{"rsu_a", 1900, 50, "rsu_a", 0}};
  const PlatoonPlan p = PlanMotorway(far, kStep)[0];
  ASSERT_EQ(p.timeline.size(), 1u);
  EXPECT_EQ(p.timeline[0].rsu, "");
  EXPECT_TRUE(p.handovers.empty());
  ASSERT_EQ(p.gaps.size(), 1u);
  EXPECT_NEAR(p.gaps[0].length_s(), 80.0, 1e-9);

  Motorway parked = Road();
  parked.platoons[0].speed = {{INFINITY, 0.0}};
  const PlatoonPlan q = PlanMotorway(parked, kStep)[0];
  ASSERT_EQ(q.timeline.size(), 1u);
  EXPECT_EQ(q.timeline[0].rsu, "rsu_a");
  EXPECT_TRUE(q.handovers.empty());
  EXPECT_TRUE(q.gaps.empty());
}

TEST(MotorwayPlan, AStepThatIsNotPositiveIsRefused) {
  EXPECT_THROW(PlanMotorway(Road(), 0.0), InvalidArgument);
}

}  // namespace
}  // namespace fdi::motorway
