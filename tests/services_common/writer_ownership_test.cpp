// WriterOwnership: the first writer owns a vehicle's stream; another one is refused while the
// owner talks and takes over only after the owner was silent for the takeover time.
#include "fdi/services/writer_ownership.hpp"

#include <gtest/gtest.h>

namespace fdi::services {
namespace {

using Verdict = WriterOwnership::Verdict;
using namespace std::chrono_literals;

WriterOwnership::Handle MakeHandle(unsigned char id) {
  WriterOwnership::Handle h;
  h.value[0] = id;
  h.value[15] = 1;
  return h;
}

TEST(WriterOwnership, TheFirstWriterOwnsTheStream) {
  WriterOwnership o(5s);
  const auto t0 = WriterOwnership::Clock::now();
  EXPECT_FALSE(o.has_owner());
  EXPECT_EQ(o.Accept(MakeHandle(1), t0), Verdict::kOwner);
  EXPECT_TRUE(o.has_owner());
  EXPECT_EQ(o.Accept(MakeHandle(1), t0 + 10s), Verdict::kOwner);
}

TEST(WriterOwnership, ASecondWriterIsRefusedWhileTheOwnerTalks) {
  WriterOwnership o(5s);
  const auto t0 = WriterOwnership::Clock::now();
  o.Accept(MakeHandle(1), t0);
  // A flood from another writer, for longer than the takeover time: the owner keeps talking.
  for (int k = 1; k <= 100; ++k) {
    const auto t = t0 + k * 100ms;
    EXPECT_EQ(o.Accept(MakeHandle(2), t), Verdict::kForeign) << k;
    EXPECT_EQ(o.Accept(MakeHandle(1), t), Verdict::kOwner) << k;
  }
}

TEST(WriterOwnership, AnotherWriterTakesOverOnlyAfterTheOwnerWasSilent) {
  WriterOwnership o(5s);
  const auto t0 = WriterOwnership::Clock::now();
  o.Accept(MakeHandle(1), t0);
  EXPECT_EQ(o.Accept(MakeHandle(2), t0 + 4900ms), Verdict::kForeign);
  EXPECT_EQ(o.Accept(MakeHandle(2), t0 + 5100ms), Verdict::kTakenOver);
  // The new owner now holds it; the old one is the foreign writer.
  EXPECT_EQ(o.Accept(MakeHandle(2), t0 + 5200ms), Verdict::kOwner);
  EXPECT_EQ(o.Accept(MakeHandle(1), t0 + 5300ms), Verdict::kForeign);
}

}  // namespace
}  // namespace fdi::services
