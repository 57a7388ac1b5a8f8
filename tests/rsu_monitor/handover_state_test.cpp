// The bytes of a motorway's handover (fdi/monitor_handover's state).
#include "handover_state.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fdi/common/error.hpp"

namespace fdi::services {
namespace {

PlatoonHandoverState Example() {
  PlatoonHandoverState s;
  s.tick = 2499;
  s.vehicles = 3;
  s.pipeline = std::string("\0\1\2pipeline\xff", 12);
  s.alarms.seq = {{"p0/system/r1", 3}, {"p0/communication/v2", 2}};
  s.alarms.active = {"p0/system/r1"};
  decision::FdiEvent e;
  e.t_s = 24.5;
  e.type = decision::EventType::kDiagnosis;
  e.level = decision::EventLevel::kSystem;
  e.vehicle = 1;
  e.spacing = 0;
  e.component = "ir_front";
  e.candidates = {"ir_front", "gps"};
  e.onset_s = 24.0;
  e.message = "vehicle 1: ir_front";
  s.alarms.deferred = {e};
  return s;
}

TEST(HandoverState, RoundTripsEveryField) {
  const PlatoonHandoverState s = Example();
  const PlatoonHandoverState r = DecodeHandoverState(EncodeHandoverState(s));
  EXPECT_EQ(r.tick, s.tick);
  EXPECT_EQ(r.vehicles, s.vehicles);
  EXPECT_EQ(r.pipeline, s.pipeline);
  EXPECT_EQ(r.alarms.seq, s.alarms.seq);
  EXPECT_EQ(r.alarms.active, s.alarms.active);
  ASSERT_EQ(r.alarms.deferred.size(), 1u);
  const decision::FdiEvent& e = r.alarms.deferred[0];
  EXPECT_EQ(e.type, decision::EventType::kDiagnosis);
  EXPECT_EQ(e.component, "ir_front");
  EXPECT_EQ(e.candidates, s.alarms.deferred[0].candidates);
  EXPECT_EQ(e.onset_s, 24.0);
  EXPECT_TRUE(std::isnan(e.value));
  EXPECT_EQ(e.message, s.alarms.deferred[0].message);
}

TEST(HandoverState, TruncatedOrForeignBytesAreRefusedNeverCrash) {
  const std::vector<std::uint8_t> bytes = EncodeHandoverState(Example());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const std::vector<std::uint8_t> prefix(bytes.begin(), bytes.begin() + static_cast<long>(n));
    EXPECT_THROW(DecodeHandoverState(prefix), InvalidArgument) << n << " bytes";
  }
  std::vector<std::uint8_t> longer = bytes;
  longer.push_back(0);
  EXPECT_THROW(DecodeHandoverState(longer), InvalidArgument);
  std::vector<std::uint8_t> other_version = bytes;
  other_version[1] ^= 0x7f;  // after cereal's one endianness byte, the version
  try {
    DecodeHandoverState(other_version);
    FAIL() << "another format version was read";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("format"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fdi::services
