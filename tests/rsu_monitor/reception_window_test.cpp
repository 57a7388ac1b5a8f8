// ReceptionWindow: an RSU receives a vehicle well once its samples arrived in at least the
// entering fraction of the window's frames, and until they arrive in fewer than the leaving
// fraction — not while it is heard only now and then, and not on and off with every fade.
#include "reception_window.hpp"

#include <gtest/gtest.h>

#include "fdi/common/error.hpp"

namespace fdi::services {
namespace {

TEST(ReceptionWindow, NotGoodUntilTheWindowIsFull) {
  ReceptionWindow w(2, 10, 0.9, 0.5);
  for (int i = 0; i < 9; ++i) w.Add({1, 1});
  EXPECT_FALSE(w.AllGood());
  EXPECT_DOUBLE_EQ(w.Fraction(0), 1.0);
  w.Add({1, 1});
  EXPECT_TRUE(w.AllGood());
}

TEST(ReceptionWindow, GoodFromTheEnteringFractionUntilBelowTheLeavingOne) {
  // Enter at 9 of 10 frames, leave below 5 of 10.
  ReceptionWindow w(2, 10, 0.9, 0.5);
  for (int i = 0; i < 10; ++i) w.Add({1, static_cast<char>(i < 2 ? 0 : 1)});
  EXPECT_FALSE(w.Good(1)) << "8 of 10";
  w.Add({1, 1});
  EXPECT_TRUE(w.Good(1)) << "9 of 10";
  // Losses up to half the window keep it good.
  for (int i = 0; i < 4; ++i) w.Add({1, 0});
  EXPECT_TRUE(w.Good(1));
  EXPECT_DOUBLE_EQ(w.Fraction(1), 0.6);
  w.Add({1, 0});
  EXPECT_TRUE(w.Good(1)) << "5 of 10: not below the leaving fraction";
  w.Add({1, 0});
  EXPECT_FALSE(w.Good(1)) << "4 of 10";
  EXPECT_TRUE(w.Good(0));
  EXPECT_FALSE(w.AllGood());
  // Back at 8 of 10 it is still not good: it must reach 9 again.
  for (int i = 0; i < 8; ++i) w.Add({1, 1});
  EXPECT_DOUBLE_EQ(w.Fraction(1), 0.8);
  EXPECT_FALSE(w.Good(1));
  w.Add({1, 1});
  EXPECT_TRUE(w.Good(1));
}

TEST(ReceptionWindow, AVehicleHeardOnlyNowAndThenNeverBecomesGood) {
  // Half its samples lost, as at the edge of a radio's coverage: alive, but not heard well.
  ReceptionWindow w(3, 50, 0.9, 0.5);
  for (int i = 0; i < 500; ++i) w.Add({1, 1, static_cast<char>(i % 2)});
  EXPECT_TRUE(w.Good(0));
  EXPECT_FALSE(w.Good(2));
  EXPECT_NEAR(w.Fraction(2), 0.5, 1e-12);
}

TEST(ReceptionWindow, WithoutHysteresisItFollowsTheFraction) {
  ReceptionWindow w(1, 4, 1.0, 1.0);
  for (int i = 0; i < 4; ++i) w.Add({1});
  EXPECT_TRUE(w.Good(0));
  w.Add({0});
  EXPECT_FALSE(w.Good(0));
  for (int i = 0; i < 3; ++i) w.Add({1});
  EXPECT_FALSE(w.Good(0)) << "one of the four still without it";
  w.Add({1});
  EXPECT_TRUE(w.Good(0));
}

TEST(ReceptionWindow, ClearForgetsEverything) {
  ReceptionWindow w(1, 3, 1.0, 0.5);
  for (int i = 0; i < 3; ++i) w.Add({1});
  ASSERT_TRUE(w.Good(0));
  w.Clear();
  EXPECT_FALSE(w.Good(0));
  EXPECT_DOUBLE_EQ(w.Fraction(0), 0.0);
  for (int i = 0; i < 3; ++i) w.Add({1});
  EXPECT_TRUE(w.Good(0));
}

TEST(ReceptionWindow, AShortHaveVectorCountsAsMissingAndBadIdsAreNotGood) {
  ReceptionWindow w(2, 2, 1.0, 0.5);
  w.Add({1});
  w.Add({1});
  EXPECT_TRUE(w.Good(0));
  EXPECT_FALSE(w.Good(1));
  EXPECT_FALSE(w.Good(-1));
  EXPECT_FALSE(w.Good(2));
}

TEST(ReceptionWindow, RefusesAnEmptyPlatoonWindowOrFractions) {
  EXPECT_THROW(ReceptionWindow(0, 10, 0.9, 0.5), InvalidArgument);
  EXPECT_THROW(ReceptionWindow(2, 0, 0.9, 0.5), InvalidArgument);
  EXPECT_THROW(ReceptionWindow(2, 10, 0.0, 0.0), InvalidArgument);
  EXPECT_THROW(ReceptionWindow(2, 10, 1.5, 0.5), InvalidArgument);
  EXPECT_THROW(ReceptionWindow(2, 10, 0.5, 0.9), InvalidArgument) << "leave above enter";
  EXPECT_THROW(ReceptionWindow(2, 10, 0.9, -0.1), InvalidArgument);
}

}  // namespace
}  // namespace fdi::services
