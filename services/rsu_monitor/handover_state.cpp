#include "handover_state.hpp"

#include <cereal/archives/portable_binary.hpp>
#include <cereal/types/map.hpp>
#include <cereal/types/set.hpp>
#include <cereal/types/string.hpp>
#include <cereal/types/vector.hpp>
#include <sstream>

#include "fdi/common/error.hpp"

namespace fdi::services {
namespace {

constexpr std::uint32_t kFormatVersion = 1;

// A deferred diagnosis, field by field.
struct EventFields {
  decision::FdiEvent* e;
  template <class Archive>
  void serialize(Archive& ar) {
    int type = static_cast<int>(e->type), level = static_cast<int>(e->level);
    ar(e->t_s, type, level, e->residual, e->spacing, e->vehicle, e->component, e->candidates,
       e->value, e->threshold, e->onset_s, e->reason, e->corrects_vehicle, e->corrects_component,
       e->message);
    if (type < 0 || type >= decision::kEventTypeCount || level < 0 ||
        level >= decision::kEventLevelCount) {
      throw InvalidArgument("a deferred diagnosis of an unknown kind");
    }
    e->type = static_cast<decision::EventType>(type);
    e->level = static_cast<decision::EventLevel>(level);
  }
};

template <class Archive>
void Visit(Archive& ar, std::uint32_t& version, PlatoonHandoverState& s) {
  ar(version);
  if (version != kFormatVersion) return;
  ar(s.tick, s.vehicles, s.pipeline, s.alarms.seq, s.alarms.active);
  std::uint64_t deferred = s.alarms.deferred.size();
  ar(deferred);
  if (deferred > 10000)
    throw InvalidArgument("a state of " + std::to_string(deferred) + " deferred diagnoses");
  s.alarms.deferred.resize(deferred);
  for (decision::FdiEvent& e : s.alarms.deferred) ar(EventFields{&e});
}

}  // namespace

std::vector<std::uint8_t> EncodeHandoverState(const PlatoonHandoverState& state) {
  std::ostringstream out(std::ios::binary);
  {
    cereal::PortableBinaryOutputArchive ar(out);
    std::uint32_t version = kFormatVersion;
    PlatoonHandoverState copy = state;
    Visit(ar, version, copy);
  }
  const std::string bytes = out.str();
  return {bytes.begin(), bytes.end()};
}

PlatoonHandoverState DecodeHandoverState(const std::vector<std::uint8_t>& bytes) {
  std::istringstream in(std::string(bytes.begin(), bytes.end()), std::ios::binary);
  PlatoonHandoverState s;
  std::uint32_t version = 0;
  try {
    cereal::PortableBinaryInputArchive ar(in);
    Visit(ar, version, s);
  } catch (const InvalidArgument&) {
    throw;
  } catch (const std::exception& e) {
    throw InvalidArgument(std::string("a handover state that cannot be read (") + e.what() + ")");
  }
  if (version != kFormatVersion) {
    throw InvalidArgument("a handover state of format " + std::to_string(version) +
                          ", this monitor reads format " + std::to_string(kFormatVersion));
  }
  if (in.peek() != std::char_traits<char>::eof()) {
    throw InvalidArgument("a handover state with bytes after its end");
  }
  return s;
}

}  // namespace fdi::services
