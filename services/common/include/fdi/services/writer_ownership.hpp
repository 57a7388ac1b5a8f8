#pragma once

#include <fastdds/rtps/common/InstanceHandle.h>

#include <chrono>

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
    if (has_owner_ && owner_ == writer) {
      last_ = now;
      return Verdict::kOwner;
    }
    if (has_owner_ && now - last_ <= takeover_after_) return Verdict::kForeign;
    const bool takeover = has_owner_;
    has_owner_ = true;
    owner_ = writer;
    last_ = now;
    return takeover ? Verdict::kTakenOver : Verdict::kOwner;
  }
  bool has_owner() const { return has_owner_; }

 private:
  Clock::duration takeover_after_;
  bool has_owner_ = false;
  Handle owner_{};
  Clock::time_point last_{};
};

}  // namespace fdi::services
