#pragma once

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace fdi::services {

/// A fastddsgen PubSubType whose deserialize() refuses a malformed payload instead of
/// throwing. The generated code catches only Fast CDR's NotEnoughMemoryException; a bool byte
/// other than 0 or 1, for one, throws BadParamException out of it (found by cdr_fuzzer, issue
/// #13: a single such sample from anyone on the domain would end the process that reads it).
/// Every topic of DdsNode is registered with it: a payload that does not decode is dropped as
/// Fast DDS drops one whose deserialize() returns false.
template <class PubSubType>
class CheckedPubSubType : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSubType::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

}  // namespace fdi::services
