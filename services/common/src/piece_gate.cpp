#include "fdi/services/piece_gate.hpp"

#include <spdlog/fmt/fmt.h>

#include <utility>

#include "fdi/services/topics.hpp"

namespace fdi::services {

PieceGate::PieceGate(int vehicle, std::string stream, std::string partition,
                     const DiscoveredWriters& writers, const PlatoonSchedule& schedule,
                     Clock::duration takeover_after)
    : vehicle_(vehicle),
      stream_(std::move(stream)),
      partition_(std::move(partition)),
      writers_(&writers),
      schedule_(&schedule),
      owner_(takeover_after) {}

PieceGate::Verdict PieceGate::Admit(const Handle& writer, std::int64_t tick,
                                    std::int64_t now_unix_ms, Clock::time_point now) {
  // The owner passed the partition check when it became the owner: no lookup per piece.
  if (!owner_.Owns(writer) && !writers_->WritesOnlyIn(writer, partition_)) {
    return Verdict::kOutsidePartition;
  }
  if (!schedule_->known()) return Verdict::kUnscheduled;
  if (schedule_->Ahead(tick, now_unix_ms)) {
    return owner_.Disqualify(writer) ? Verdict::kDisqualified : Verdict::kAhead;
  }
  switch (owner_.Accept(writer, now)) {
    case WriterOwnership::Verdict::kOwner:
      return Verdict::kUse;
    case WriterOwnership::Verdict::kTakenOver:
      return Verdict::kTakenOver;
    case WriterOwnership::Verdict::kForeign:
      break;
  }
  return Verdict::kForeign;
}

std::string PieceGate::Subject() const {
  return vehicle_ >= 0 ? "vehicle " + std::to_string(vehicle_) : std::string("the roadside");
}

std::string PieceGate::Message(Verdict v, const Handle& writer, std::int64_t tick,
                               std::int64_t now_unix_ms) const {
  switch (v) {
    case Verdict::kUse:
      return "";
    case Verdict::kTakenOver:
      return fmt::format(
          "a new writer took over {}'s {} at tick {} (the old one went silent or lost its "
          "liveliness)",
          Subject(), stream_, tick);
    case Verdict::kOutsidePartition:
      return fmt::format(
          "a writer in the partition {} claims {} (partition {}): its {} are ignored",
          writers_->PartitionsOf(writer), Subject(), partition_, stream_);
    case Verdict::kUnscheduled:
      return fmt::format(
          "{} of {} arrive before any tick 0 is announced on {}: ignored until one is (a "
          "publisher that is not a vehicle agent of this platoon?)",
          stream_, Subject(), kPlatoonStartTopic);
    case Verdict::kDisqualified:
    case Verdict::kAhead:
      return schedule_->AheadMessage(vehicle_, stream_, tick, now_unix_ms);
    case Verdict::kForeign:
      return fmt::format("a second writer claims {}: its {} are ignored", Subject(), stream_);
  }
  return "";
}

}  // namespace fdi::services
