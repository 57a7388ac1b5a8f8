#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace fdi::services {

/// What one roadside unit says of one platoon (fdi/rsu_coverage), as a peer receives it.
struct CoverageClaim {
  std::string rsu;
  bool hears_all = false;
  double hearing_since_t_s = 0;  ///< Platoon time; meaningful while hears_all.
  bool responsible = false;      ///< It holds the platoon (publishing, or handing it over).
  std::uint64_t term = 0;
  std::string handing_over_to;      ///< The RSU it hands the platoon to, "" if none …
  std::uint64_t handover_term = 0;  ///< … with this term.
  std::uint64_t refused_term = 0;   ///< The last handover to it it could not adopt.
};

/// Who is responsible for one platoon of a motorway (docs/MOTORWAY.md "Handover"), decided by
/// each roadside unit from its own coverage and what its peers say on fdi/rsu_coverage. The
/// rule is the motorway plan's: the responsible RSU is the one that began to hear every vehicle
/// of the platoon last (the next one takes over as the platoon enters its coverage), kept while
/// it hears them; while none hears them all (a coverage gap) the last one stays responsible —
/// it holds the state, and its monitor raises the communication alarms.
///  - The responsible RSU hands over (HandOver) to a live peer that hears every vehicle and
///    began to later than itself — or began at all, when it does not hear them itself; the
///    receiver adopts the state and claims the next term — once the peer has heard them for
///    trigger_s of platoon time, and, when the holder does not hear them, once that has lasted
///    trigger_s too (a reception that comes and goes at the edge of a radio's coverage is not a
///    platoon entering or leaving it). Not back to the RSU it took the
///    platoon from until that one has heard every vehicle for hand_back_wait_s without a break:
///    where a radio fades out (the lab's), the RSU the platoon leaves hears it again now and
///    then, each time "beginning to hear it" anew, and would take it back and lose it again. The
///    sender holds the platoon until then (no other RSU claims it), and takes it back (Resume: it
///    still has its state and frames) only if the receiver refuses the state or its messages stop
///    for lease_s — never on a timeout while the receiver lives, which could have both publish the
///    same frames.
///  - With no live responsible peer (at the start, or one whose messages stopped for lease_s:
///    its monitor died and its state with it), the RSU that hears every vehicle and began to
///    last (ties: the lowest name) claims a new term once it has heard them for startup_wait_s
///    (Claim): a new monitoring run, which the consoles treat as a monitor restart.
///  - Two responsible at once (claims that crossed): the higher term stays, the lower name on a
///    tie; the other yields (Yield) and discards its state.
/// No DDS and no clock of its own: time is given.
class HandoverCoordinator {
 public:
  using Clock = std::chrono::steady_clock;
  struct Options {
    double lease_s = 2.0;  ///< A peer not heard for this long is gone [s of wall clock].
    double startup_wait_s = 1.0;
    double hand_back_wait_s = 2.0;  ///< [s of wall clock]
    double trigger_s = 0.5;         ///< [s of platoon time]
  };
  enum class Action { kNone, kClaim, kHandOver, kResume, kYield };
  struct Decision {
    Action action = Action::kNone;
    std::string to;          ///< kHandOver: the next RSU.
    std::uint64_t term = 0;  ///< kClaim, kHandOver: the new term.
  };

  HandoverCoordinator(std::string self, Options options);

  const std::string& self() const { return self_; }
  bool responsible() const { return state_ == State::kResponsible; }
  /// A handover was sent and not yet taken up; to whom, with which term.
  bool handing_over() const { return state_ == State::kHandingOver; }
  const std::string& handing_over_to() const { return handed_to_; }
  std::uint64_t handover_term() const { return handed_term_; }
  /// It holds the platoon: responsible, or handing it over (RsuCoverage.responsible).
  bool holds() const { return state_ != State::kIdle; }
  std::uint64_t term() const { return term_; }
  /// The last handover to this RSU it could not adopt (0: none).
  std::uint64_t refused_term() const { return refused_term_; }

  /// What a peer said (its own messages are ignored).
  void OnPeer(const CoverageClaim& claim, Clock::time_point now);
  /// What peer `rsu` said last (nullptr: nothing yet).
  const CoverageClaim* PeerClaim(const std::string& rsu) const {
    const auto it = peers_.find(rsu);
    return it == peers_.end() ? nullptr : &it->second.claim;
  }
  const Options& options() const { return o_; }
  /// What to do now, given whether this RSU hears every vehicle of the platoon and since when,
  /// and the platoon time now (`platoon_t_s`, NaN: not known yet).
  Decision Decide(bool hears_all, double hearing_since_t_s, double platoon_t_s,
                  Clock::time_point now);

  // What the monitor did of a decision (or of a handover it received).
  void Claimed(std::uint64_t term);
  void HandedOver(const std::string& to, std::uint64_t term);
  void Resumed();
  void Yielded();
  /// A handover of `term` to this RSU: whether to adopt it (a term above every one it knows).
  bool ShouldAdopt(std::uint64_t term) const { return term > max_term_seen_; }
  /// It adopted the handover of `term` from RSU `from`.
  void Adopted(std::uint64_t term, const std::string& from);
  void Refused(std::uint64_t term) { refused_term_ = term; }

 private:
  enum class State { kIdle, kResponsible, kHandingOver };
  struct Peer {
    CoverageClaim claim;
    Clock::time_point heard;
    Clock::time_point hearing_seen;  ///< When its current hearing (hearing_since) was first said.
  };
  bool Live(const Peer& p, Clock::time_point now) const;

  std::string self_;
  Options o_;
  State state_ = State::kIdle;
  std::uint64_t term_ = 0;
  std::uint64_t max_term_seen_ = 0;
  std::map<std::string, Peer> peers_;
  std::optional<Clock::time_point> hearing_all_since_;  // wall clock, while hears_all
  double not_hearing_since_t_s_ = std::nan("");         // platoon time, while not
  std::string handed_to_;
  std::uint64_t handed_term_ = 0;
  std::string taken_from_;  ///< The RSU it adopted the platoon from last.
  std::uint64_t refused_term_ = 0;
};

}  // namespace fdi::services
