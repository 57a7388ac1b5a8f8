// SlidingMax: the max-hold of the adaptive threshold (DESIGN §6) equals a brute-force max.
#include "fdi/decision/sliding_max.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <random>

namespace fdi::decision {
namespace {

TEST(SlidingMax, MatchesBruteForceOnRandomData) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int window : {1, 2, 7, 50}) {
    SlidingMax m(window);
    std::deque<double> last;
    for (int k = 0; k < 2000; ++k) {
      const double x = u(rng);
      last.push_back(x);
      if (static_cast<int>(last.size()) > window) last.pop_front();
      EXPECT_EQ(m.Push(x), *std::max_element(last.begin(), last.end())) << "window " << window;
    }
  }
}

}  // namespace
}  // namespace fdi::decision
