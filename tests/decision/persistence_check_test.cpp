// PersistenceCheck: N_c consecutive samples to raise, hysteresis to clear (DESIGN §6).
#include "fdi/decision/persistence_check.hpp"

#include <gtest/gtest.h>

namespace fdi::decision {
namespace {

TEST(PersistenceCheck, RaisesAfterNAndClearsWithHysteresis) {
  PersistenceCheck p(3, 2);
  using T = PersistenceCheck::Transition;
  EXPECT_EQ(p.Update(true, false), T::kNone);
  EXPECT_EQ(p.Update(true, false), T::kNone);
  EXPECT_EQ(p.Update(false, false), T::kNone);  // the count restarts
  EXPECT_EQ(p.Update(true, false), T::kNone);
  EXPECT_EQ(p.Update(true, false), T::kNone);
  EXPECT_EQ(p.Update(true, false), T::kRaised);
  EXPECT_TRUE(p.active());
  EXPECT_EQ(p.Update(false, false), T::kNone);  // below the threshold, above the clear level
  EXPECT_EQ(p.Update(false, true), T::kNone);
  EXPECT_EQ(p.Update(false, true), T::kCleared);
  EXPECT_FALSE(p.active());
}

}  // namespace
}  // namespace fdi::decision
