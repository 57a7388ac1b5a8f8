// ReceptionWindow: an RSU hears a vehicle well once its samples arrived in at least the
// fraction of the window's frames — not while it is heard only now and then.
#include "reception_window.hpp"

#include <gtest/gtest.h>

#include "fdi/common/error.hpp"

namespace fdi::services {
namespace {

TEST(ReceptionWindow, NotGoodUntilTheWindowIsFull) {
  ReceptionWindow w(2, 10, 0.9);
  for (int i = 0; i < 9; ++i) w.Add({1, 1});
  EXPECT_FALSE(w.AllGood());
  EXPECT_DOUBLE_EQ(w.Fraction(0), 1.0);
  w.Add({1, 1});
  EXPECT_TRUE(w.AllGood());
}

TEST(ReceptionWindow, AVehicleMissingMoreThanTheFractionAllowsIsNotGood) {
  // 0.9 of 10 frames: 9 must have the sample. One missing is good, two are not.
  ReceptionWindow w(2, 10, 0.9);
  for (int i = 0; i < 10; ++i) w.Add({1, static_cast<char>(i == 3 ? 0 : 1)});
  EXPECT_TRUE(w.Good(1));
  w.Add({1, 0});
  EXPECT_FALSE(w.Good(1));
  EXPECT_TRUE(w.Good(0));
  EXPECT_FALSE(w.AllGood());
  EXPECT_DOUBLE_EQ(w.Fraction(1), 0.8);
}

TEST(ReceptionWindow, OldFramesLeaveTheWindow) {
  ReceptionWindow w(1, 4, 1.0);
  for (int i = 0; i < 4; ++i) w.Add({0});
  EXPECT_FALSE(w.Good(0));
  for (int i = 0; i < 3; ++i) w.Add({1});
  EXPECT_FALSE(w.Good(0));  // one of the four still without it
  w.Add({1});
  EXPECT_TRUE(w.Good(0));
}

TEST(ReceptionWindow, AVehicleHeardOnlyNowAndThenIsNeverGood) {
  // Half its samples lost, as at the edge of a radio's coverage: alive, but not heard well.
  ReceptionWindow w(3, 50, 0.9);
  for (int i = 0; i < 500; ++i) w.Add({1, 1, static_cast<char>(i % 2)});
  EXPECT_TRUE(w.Good(0));
  EXPECT_FALSE(w.Good(2));
  EXPECT_NEAR(w.Fraction(2), 0.5, 1e-12);
}

TEST(ReceptionWindow, ClearForgetsEverything) {
  ReceptionWindow w(1, 3, 1.0);
  for (int i = 0; i < 3; ++i) w.Add({1});
  ASSERT_TRUE(w.Good(0));
  w.Clear();
  EXPECT_FALSE(w.Good(0));
  EXPECT_DOUBLE_EQ(w.Fraction(0), 0.0);
  for (int i = 0; i < 3; ++i) w.Add({1});
  EXPECT_TRUE(w.Good(0));
}

TEST(ReceptionWindow, AShortHaveVectorCountsAsMissingAndBadIdsAreNotGood) {
  ReceptionWindow w(2, 2, 1.0);
  w.Add({1});
  w.Add({1});
  EXPECT_TRUE(w.Good(0));
  EXPECT_FALSE(w.Good(1));
  EXPECT_FALSE(w.Good(-1));
  EXPECT_FALSE(w.Good(2));
}

TEST(ReceptionWindow, RefusesAnEmptyPlatoonWindowOrFraction) {
  EXPECT_THROW(ReceptionWindow(0, 10, 0.9), InvalidArgument);
  EXPECT_THROW(ReceptionWindow(2, 0, 0.9), InvalidArgument);
  EXPECT_THROW(ReceptionWindow(2, 10, 0.0), InvalidArgument);
  EXPECT_THROW(ReceptionWindow(2, 10, 1.5), InvalidArgument);
}

}  // namespace
}  // namespace fdi::services
