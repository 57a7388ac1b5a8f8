#include "handover_coordinator.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "fdi/services/steady_seconds.hpp"

namespace fdi::services {

HandoverCoordinator::HandoverCoordinator(std::string self, Options options)
    : self_(std::move(self)), o_(options) {}

bool HandoverCoordinator::Live(const Peer& p, Clock::time_point now) const {
  return now - p.heard <= SteadySeconds(o_.lease_s);
}

void HandoverCoordinator::OnPeer(const CoverageClaim& claim, Clock::time_point now) {
  if (claim.rsu == self_) return;
  const auto it = peers_.find(claim.rsu);
  const bool same_hearing = it != peers_.end() && it->second.claim.hears_all && claim.hears_all &&
                            it->second.claim.hearing_since_t_s == claim.hearing_since_t_s;
  peers_[claim.rsu] = Peer{claim, now, same_hearing ? it->second.hearing_seen : now};
  if (claim.responsible) max_term_seen_ = std::max(max_term_seen_, claim.term);
}

HandoverCoordinator::Decision HandoverCoordinator::Decide(bool hears_all, double since_t_s,
                                                          double platoon_t_s,
                                                          Clock::time_point now) {
  if (!hears_all) {
    hearing_all_since_.reset();
    if (std::isnan(not_hearing_since_t_s_)) not_hearing_since_t_s_ = platoon_t_s;
  } else {
    if (!hearing_all_since_) hearing_all_since_ = now;
    not_hearing_since_t_s_ = std::nan("");
  }
  // The live peer that began to hear every vehicle last (ties: the lowest name), among those
  // that began after `after_t_s`.
  const auto latest_hearer = [&](double after_t_s) -> const Peer* {
    const Peer* best = nullptr;
    for (const auto& [name, p] : peers_) {
      if (!Live(p, now) || !p.claim.hears_all || !(p.claim.hearing_since_t_s > after_t_s)) continue;
      if (!(platoon_t_s - p.claim.hearing_since_t_s >= o_.trigger_s)) continue;
      if (name == taken_from_ && now - p.hearing_seen < SteadySeconds(o_.hand_back_wait_s))
        continue;
      if (best == nullptr || p.claim.hearing_since_t_s > best->claim.hearing_since_t_s) best = &p;
    }
    return best;
  };
  Decision d;
  switch (state_) {
    case State::kResponsible: {
      for (const auto& [name, p] : peers_) {
        if (!Live(p, now) || !p.claim.responsible) continue;
        if (p.claim.term > term_ || (p.claim.term == term_ && name < self_)) {
          d.action = Action::kYield;
          return d;
        }
      }
      // A holder that stopped hearing the platoon hands it over once that has lasted trigger_s:
      // not at a moment's silence.
      if (!hears_all && !(platoon_t_s - not_hearing_since_t_s_ >= o_.trigger_s)) return d;
      const Peer* next = latest_hearer(hears_all ? since_t_s : -1e300);
      if (next != nullptr) {
        d.action = Action::kHandOver;
        d.to = next->claim.rsu;
        d.term = std::max(term_, max_term_seen_) + 1;
      }
      return d;
    }
    case State::kHandingOver: {
      const auto it = peers_.find(handed_to_);
      if (it != peers_.end() && it->second.claim.responsible &&
          it->second.claim.term >= handed_term_) {
        state_ = State::kIdle;  // taken up
        handed_to_.clear();
        return d;
      }
      // Refused, or the receiver is gone: the state is still here.
      if (it == peers_.end() || !Live(it->second, now) ||
          it->second.claim.refused_term == handed_term_) {
        d.action = Action::kResume;
      }
      return d;
    }
    case State::kIdle: {
      for (const auto& [name, p] : peers_) {
        if (Live(p, now) && p.claim.responsible) return d;  // someone holds it
      }
      if (!hears_all || now - *hearing_all_since_ < SteadySeconds(o_.startup_wait_s)) return d;
      // Nobody holds it: the one the plan's rule names claims it.
      for (const auto& [name, p] : peers_) {
        if (!Live(p, now) || !p.claim.hears_all) continue;
        const double s = p.claim.hearing_since_t_s;
        if (s > since_t_s || (s == since_t_s && name < self_)) return d;
      }
      d.action = Action::kClaim;
      d.term = max_term_seen_ + 1;
      return d;
    }
  }
  return d;
}

void HandoverCoordinator::Claimed(std::uint64_t term) {
  state_ = State::kResponsible;
  term_ = term;
  max_term_seen_ = std::max(max_term_seen_, term);
}

void HandoverCoordinator::HandedOver(const std::string& to, std::uint64_t term) {
  state_ = State::kHandingOver;
  handed_to_ = to;
  handed_term_ = term;
  // An attempt's term is spent even if it is taken back: a later one has the next.
  max_term_seen_ = std::max(max_term_seen_, term);
}

void HandoverCoordinator::Resumed() {
  state_ = State::kResponsible;
  handed_to_.clear();
}

void HandoverCoordinator::Yielded() { state_ = State::kIdle; }

void HandoverCoordinator::Adopted(std::uint64_t term, const std::string& from) {
  Claimed(term);
  taken_from_ = from;
}

}  // namespace fdi::services
