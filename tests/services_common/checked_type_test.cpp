// CheckedPubSubType: the generated type support throws Fast CDR's BadParamException
// out of deserialize() for a bool byte other than 0 or 1 (cdr_fuzzer's first finding: a sample
// whose gps_fresh byte is 0xff); the services' type support drops such a payload instead.
#include "fdi/services/checked_type.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include "fdiPubSubTypes.h"

namespace fdi::services {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

SerializedPayload_t Payload(const std::vector<char>& bytes) {
  SerializedPayload_t p(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(p.data, bytes.data(), bytes.size());
  p.length = static_cast<std::uint32_t>(bytes.size());
  return p;
}

// A well-formed sample, serialized; `fresh_offset` is where its gps_fresh byte lies.
std::vector<char> GoodSample(std::size_t* fresh_offset) {
  msg::SensorSample s;
  s.vehicle_id(1);
  s.tick(42);
  s.gps_fresh(true);
  s.v_ref_m_s(0.2);
  msg::SensorSamplePubSubType type;
  SerializedPayload_t p(type.getSerializedSizeProvider(&s)());
  EXPECT_TRUE(type.serialize(&s, &p));
  std::vector<char> bytes(p.data, p.data + p.length);
  // gps_fresh is followed by v_ref_m_s (8 bytes, aligned): the one byte equal to 1 before it.
  *fresh_offset = bytes.size() - 8;
  while (*fresh_offset > 0 && bytes[*fresh_offset] != 1) --*fresh_offset;
  return bytes;
}

TEST(CheckedPubSubType, AWellFormedPayloadDecodesAsBefore) {
  std::size_t at = 0;
  SerializedPayload_t p = Payload(GoodSample(&at));
  CheckedPubSubType<msg::SensorSamplePubSubType> type;
  msg::SensorSample out;
  ASSERT_TRUE(type.deserialize(&p, &out));
  EXPECT_EQ(out.tick(), 42);
  EXPECT_TRUE(out.gps_fresh());
  EXPECT_DOUBLE_EQ(out.v_ref_m_s(), 0.2);
}

TEST(CheckedPubSubType, ABoolByteOtherThan0Or1IsRefusedNotThrown) {
  std::size_t at = 0;
  std::vector<char> bytes = GoodSample(&at);
  ASSERT_GT(at, 0u);
  bytes[at] = 2;
  SerializedPayload_t p = Payload(bytes);
  msg::SensorSample out;
  msg::SensorSamplePubSubType generated;
  EXPECT_THROW(generated.deserialize(&p, &out), eprosima::fastcdr::exception::Exception)
      << "the generated type support throws: what CheckedPubSubType is for";
  CheckedPubSubType<msg::SensorSamplePubSubType> checked;
  EXPECT_FALSE(checked.deserialize(&p, &out));
}

TEST(CheckedPubSubType, TheFuzzersInputIsRefused) {
  std::ifstream in(FDI_SOURCE_DIR "/tests/fuzz/corpus/cdr_fuzzer/finding_bool_byte_not_0_or_1.bin",
                   std::ios::binary);
  ASSERT_TRUE(in) << "the finding's input is in the corpus";
  std::vector<char> input((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(input.size(), 1u);
  ASSERT_EQ(input[0] % 7, 0) << "type byte 0: a SensorSample";
  SerializedPayload_t p = Payload(std::vector<char>(input.begin() + 1, input.end()));
  CheckedPubSubType<msg::SensorSamplePubSubType> checked;
  msg::SensorSample out;
  EXPECT_FALSE(checked.deserialize(&p, &out));
}

}  // namespace
}  // namespace fdi::services
