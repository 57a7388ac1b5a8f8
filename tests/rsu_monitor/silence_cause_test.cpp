// ClassifySilence: the sample that ends a vehicle's silence says whether its agent was behind
// (its tick written late), samples were lost or delayed on the way, its agent skipped ticks or
// was restarted; DescribeSilence names the figures that show it.
#include "silence_cause.hpp"

#include <gtest/gtest.h>

namespace fdi::services {
namespace {

constexpr double kLate = 0.15;  // the monitor's: half the 0.3 s silence timeout

// A silence of 0.5 s after tick 1000 that the next tick, written and delivered on time, ends.
ReturnEvidence OnTime() {
  ReturnEvidence e;
  e.last_tick = 1000;
  e.tick = 1001;
  e.silent_s = 0.5;
  e.written_late_s = 0.002;
  e.latency_s = 0.001;
  return e;
}

TEST(SilenceCause, ATickWrittenLateIsTheAgentBehindNotTheNetwork) {
  ReturnEvidence e = OnTime();
  e.written_late_s = 0.512;
  EXPECT_EQ(ClassifySilence(e, kLate), SilenceCause::kAgentBehind);
  const std::string d = DescribeSilence(SilenceCause::kAgentBehind, e);
  EXPECT_NE(d.find("tick 1001 was written 0.512 s after it was due"), std::string::npos) << d;
  EXPECT_NE(d.find("not the network"), std::string::npos) << d;
  // Late by less than the allowance (an agent waiting up to 0.1 s for a neighbour): on time.
  e.written_late_s = 0.1;
  EXPECT_EQ(ClassifySilence(e, kLate), SilenceCause::kUnexplained);
}

TEST(SilenceCause, SkippedSequenceNumbersAreSamplesLostOnTheWay) {
  ReturnEvidence e = OnTime();
  e.tick = 1051;
  e.lost = 50;
  EXPECT_EQ(ClassifySilence(e, kLate), SilenceCause::kLostInDelivery);
  const std::string d = DescribeSilence(SilenceCause::kLostInDelivery, e);
  EXPECT_NE(d.find("50 sample(s) its agent wrote meanwhile never arrived"), std::string::npos) << d;
}

TEST(SilenceCause, ATickWrittenOnTimeThatArrivedLateIsADelayedDelivery) {
  ReturnEvidence e = OnTime();
  e.latency_s = 0.48;
  EXPECT_EQ(ClassifySilence(e, kLate), SilenceCause::kDelayedDelivery);
  const std::string d = DescribeSilence(SilenceCause::kDelayedDelivery, e);
  EXPECT_NE(d.find("tick 1001 was written on time and arrived 0.480 s later"), std::string::npos)
      << d;
}

TEST(SilenceCause, TicksSkippedWithNoNumberMissingWereNotPublishedByTheAgent) {
  ReturnEvidence e = OnTime();
  e.tick = 1400;
  EXPECT_EQ(ClassifySilence(e, kLate), SilenceCause::kAgentSkipped);
  const std::string d = DescribeSilence(SilenceCause::kAgentSkipped, e);
  EXPECT_NE(d.find("ticks 1001..1399"), std::string::npos) << d;
}

TEST(SilenceCause, ANewWriterIsARestartedAgentWhateverItsTimestamps) {
  ReturnEvidence e = OnTime();
  e.new_writer = true;
  e.written_late_s = 1.5;  // a restarted agent catching up writes late too
  EXPECT_EQ(ClassifySilence(e, kLate), SilenceCause::kAgentRestarted);
}

// A tick written late explains the silence even when some samples were lost or slow too: the
// agent wrote nothing while it was behind, whatever the way did with the rest.
TEST(SilenceCause, LatenessOfTheWriterComesBeforeLossAndDelay) {
  ReturnEvidence e = OnTime();
  e.written_late_s = 0.4;
  e.latency_s = 0.45;
  e.lost = 3;
  EXPECT_EQ(ClassifySilence(e, kLate), SilenceCause::kAgentBehind);
}

TEST(SilenceCause, UnknownFiguresShowNothing) {
  ReturnEvidence e;
  e.last_tick = 1000;
  e.tick = 1001;
  EXPECT_EQ(ClassifySilence(e, kLate), SilenceCause::kUnexplained);
  EXPECT_STREQ(SilenceCauseName(SilenceCause::kUnexplained), "unexplained");
  EXPECT_STREQ(SilenceCauseName(SilenceCause::kAgentBehind), "agent_behind");
}

}  // namespace
}  // namespace fdi::services
