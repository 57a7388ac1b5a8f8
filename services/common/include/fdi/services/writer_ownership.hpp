#pragma once

#include <fastdds/rtps/common/InstanceHandle.h>

#include <algorithm>
#include <chrono>
#include <vector>

namespace fdi::services {

/// How long an owner must be silent before another writer may take its vehicle over.
inline constexpr std::chrono::steady_clock::duration kOwnerTakeover = std::chrono::seconds(5);

/// Which DDS writer one vehicle's stream (its samples, or its truth) is taken from. The first
/// writer heard owns it; another one takes over only after the owner was silent for
/// `takeover_after` (an agent restarted), never while both talk: a second process claiming the
/// vehicle (a misconfigured agent, a flood of garbage that delays the owner's samples) must not
/// win it. Used by the RSU monitor for samples and truth and by each vehicle agent for its
/// neighbours' truth. Plain data: no DDS entity is needed (tests use made-up handles).
class WriterOwnership {
 public:
  using Clock = std::chrono::steady_clock;
  using Handle = eprosima::fastrtps::rtps::InstanceHandle_t;
  enum class Verdict {
    kOwner,      ///< From the owner (or the first writer heard, now the owner): take it.
    kTakenOver,  ///< From a new owner, after the old one was silent: take it.
    kForeign,    ///< From another writer while the owner talks: ignore it.
  };

  explicit WriterOwnership(Clock::duration takeover_after = kOwnerTakeover)
      : takeover_after_(takeover_after) {}

  /// Judges one sample of `writer` received at `now`.
  Verdict Accept(const Handle& writer, Clock::time_point now) {
    if (IsDisqualified(writer)) return Verdict::kForeign;
    if (has_owner_ && owner_ == writer) {
      last_ = now;
      released_ = false;  // it was only late (a stopped process that resumed)
      return Verdict::kOwner;
    }
    if (has_owner_ && !released_ && now - last_ <= takeover_after_) return Verdict::kForeign;
    released_ = false;
    const bool takeover = has_owner_;
    has_owner_ = true;
    owner_ = writer;
    last_ = now;
    return takeover ? Verdict::kTakenOver : Verdict::kOwner;
  }
  bool has_owner() const { return has_owner_; }
  /// Whether `writer` owns the stream now.
  bool Owns(const Handle& writer) const { return has_owner_ && owner_ == writer; }

  /// `writer` wrote what no agent of the platoon's run writes (a tick ahead of its schedule,
  /// PlatoonSchedule): it never owns this stream from now on, and if it owned it, the next
  /// writer heard takes the stream over at once. A rogue publisher started before the agents
  /// does not keep the vehicle. At most kMaxDisqualified writers are remembered (the oldest
  /// forgotten first). @return true the first time for `writer` (to be logged).
  bool Disqualify(const Handle& writer) {
    if (IsDisqualified(writer)) return false;
    if (disqualified_.size() >= kMaxDisqualified) disqualified_.erase(disqualified_.begin());
    disqualified_.push_back(writer);
    if (Owns(writer)) {
      has_owner_ = false;
      released_ = false;
    }
    return true;
  }
  bool IsDisqualified(const Handle& writer) const {
    return std::find(disqualified_.begin(), disqualified_.end(), writer) != disqualified_.end();
  }
  static constexpr std::size_t kMaxDisqualified = 64;

  /// The participant of `writer` (any writer of it: a DDS GUID prefix names the participant)
  /// is gone — its sample writer lost its liveliness: if it owns this stream, the next writer
  /// heard takes it over at once (kTakenOver) instead of after `takeover_after`. An agent
  /// restarted within seconds is heard again at once, not refused as a second source.
  /// @return whether the owner was released.
  bool ReleaseParticipantOf(const Handle& writer) {
    if (!has_owner_ || !SameParticipant(owner_, writer)) return false;
    released_ = true;
    return true;
  }

 private:
  Clock::duration takeover_after_;
  static bool SameParticipant(const Handle& a, const Handle& b) {
    // InstanceHandle_t of a GUID: the 12-byte prefix, then the entity id.
    for (int i = 0; i < 12; ++i) {
      if (a.value[i] != b.value[i]) return false;
    }
    return true;
  }

  bool has_owner_ = false;
  bool released_ = false;
  Handle owner_{};
  Clock::time_point last_{};
  std::vector<Handle> disqualified_;
};

}  // namespace fdi::services
