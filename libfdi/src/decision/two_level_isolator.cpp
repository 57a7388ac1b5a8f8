#include "fdi/decision/two_level_isolator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "fdi/common/error.hpp"

namespace fdi::decision {

namespace {
constexpr const char* kActuator = "actuator";
const std::string kUndetermined(kUndeterminedComponent);

static_assert(residual::kMonitoredSensorCount <= 8, "OpenSensors holds one bit per sensor");

// The names of the open sensors (OpenSensors' bits), then "actuator": an undetermined
// diagnosis's candidates.
std::vector<std::string> CandidateNames(std::uint8_t open) {
  std::vector<std::string> names;
  for (int k = 0; k < residual::kMonitoredSensorCount; ++k) {
    if (open & (1u << k))
      names.emplace_back(sim::ComponentName(residual::kMonitoredSensorTable[k].component));
  }
  names.emplace_back(kActuator);
  return names;
}

// The residuals that respond to some sensor's fault for W only (R3, R4).
constexpr ResidualMask TransientResiduals() {
  ResidualMask mask = 0;
  for (const residual::MonitoredSensorInfo& row : residual::kMonitoredSensorTable) {
    mask = static_cast<ResidualMask>(mask | row.transient);
  }
  return mask;
}
constexpr ResidualMask kTransientResiduals = TransientResiduals();

// The residuals whose time in `at` (per residual) is at or after `since`.
ResidualMask AtOrAfter(const std::array<double, residual::kComponentResidualCount>& at,
                       double since) {
  ResidualMask mask = 0;
  for (int r = 0; r < residual::kComponentResidualCount; ++r) {
    if (at[r] >= since) mask |= Bit(r);
  }
  return mask;
}
}  // namespace

TwoLevelIsolator::TwoLevelIsolator(int vehicles, std::vector<int> channel_vehicle,
                                   std::vector<std::string> channel_name,
                                   const IsolatorOptions& options)
    : vehicles_(vehicles),
      channel_vehicle_(std::move(channel_vehicle)),
      channel_name_(std::move(channel_name)),
      o_(options) {
  channel_name_.resize(channel_vehicle_.size());
  flags_.resize(vehicles);
  for (VehicleFlags& f : flags_) {
    f.last_rise.fill(-1e300);
    f.last_rise_s.fill(-1e300);
    f.last_blind.fill(-1e300);
    f.last_seq_rise.fill(-1e300);
    f.last_seq_gap.fill(-1e300);
  }
  pending_.reserve(channel_vehicle_.size() + 1);
  raised_at_.assign(channel_vehicle_.size(), -1e300);
  raised_at_s_ = raised_at_;
  evidence_from_ = raised_at_;
  withheld_at_ = raised_at_;
}

void TwoLevelIsolator::OnSystemWithheld(int channel, double t_s) {
  AdvanceTo(t_s);
  withheld_at_[channel] = t_s_;
}

ResidualMask TwoLevelIsolator::FlagsRaisedSince(int vehicle, double since) const {
  return AtOrAfter(flags_[vehicle].last_rise, since);
}

ResidualMask TwoLevelIsolator::BlindSince(int vehicle, double since) const {
  return AtOrAfter(flags_[vehicle].last_blind, since);
}

ResidualMask TwoLevelIsolator::SequentialSince(int vehicle, double since) const {
  return AtOrAfter(flags_[vehicle].last_seq_rise, since);
}

ResidualMask TwoLevelIsolator::UnexplainedSequential(int vehicle) const {
  // A CUSUM falls within h/k blocks of its shift's end: one still raised is the same shift,
  // unless a diagnosis has named the vehicle since a window before it rose (an earlier fault,
  // still present: its flags rise around its diagnosis).
  const VehicleFlags& f = flags_[vehicle];
  ResidualMask mask = 0;
  for (int r = 0; r < residual::kComponentResidualCount; ++r) {
    if ((f.seq_active & Bit(r)) && f.last_named < f.last_seq_rise[r] - o_.window_s) mask |= Bit(r);
  }
  return mask;
}

double TwoLevelIsolator::FirstFlagSince(int vehicle, double since) const {
  const VehicleFlags& f = flags_[vehicle];
  const ResidualMask unexplained = UnexplainedSequential(vehicle);
  double first = 1e300;
  for (int r = 0; r < residual::kComponentResidualCount; ++r) {
    if (f.last_rise[r] >= since) first = std::min(first, f.last_rise[r]);
    if (f.last_seq_rise[r] >= since || (unexplained & Bit(r)))
      first = std::min(first, f.last_seq_rise[r]);
  }
  return first;
}

std::optional<sim::Component> TwoLevelIsolator::MatchWithSequential(int vehicle, ResidualMask exact,
                                                                    double since,
                                                                    ResidualMask blind) const {
  const ResidualMask sequential =
      static_cast<ResidualMask>(SequentialSince(vehicle, since) | UnexplainedSequential(vehicle));
  return MatchSignatureAcrossBlindness(static_cast<ResidualMask>(exact | sequential), blind,
                                       SignsOf(vehicle, exact));
}

residual::ResidualDirection TwoLevelIsolator::SignsOf(int vehicle, ResidualMask exact) const {
  const VehicleFlags& f = flags_[vehicle];
  residual::ResidualDirection signs{};
  for (int r = 0; r < residual::kComponentResidualCount; ++r) {
    signs[r] = (exact & Bit(r)) ? f.rise_sign[r] : f.seq_sign[r];
  }
  return signs;
}

bool TwoLevelIsolator::AlarmActive(const Pending& p) const {
  if (p.channel >= 0) {
    return p.channel < static_cast<int>(system_active_.size()) && system_active_[p.channel];
  }
  return std::any_of(system_active_.begin(), system_active_.end(), [](bool a) { return a; });
}

double TwoLevelIsolator::ImpliedLevel(const Pending& p) const {
  for (size_t j = 0; j < system_level_.size(); ++j) {
    if (channel_vehicle_[j] < 0) continue;
    if (p.channel >= 0 && static_cast<int>(j) != p.channel) continue;
    return p.channel >= 0 ? system_level_[j] : -system_level_[j];
  }
  return NAN;
}

std::uint8_t TwoLevelIsolator::OpenSensors(const Pending& p) const {
  const int v = p.candidates[0];
  // The size the alarm implies now. A sensor's step fault raises r̄ monotonically towards its
  // f (one real pole and a first-order filter, DC gain 1), while that sensor's residual moves by
  // the whole fault from the onset, before the raise: had it a fault explaining |r̄| now, its
  // residual would have been shifted by at least that fault's response since the raise.
  const double f = std::abs(ImpliedLevel(p));
  const double watched_from = std::isnan(p.raised_since) ? tau_ : p.raised_since;
  const VehicleFlags& flags = flags_[v];
  const double since = p.evidence_from - o_.window_s;
  const ResidualMask raised = static_cast<ResidualMask>(
      FlagsRaisedSince(v, since) | SequentialSince(v, since) | flags.active | flags.seq_active);
  std::uint8_t open = 0;
  for (int k = 0; k < residual::kMonitoredSensorCount; ++k) {
    const residual::MonitoredSensorInfo& row = residual::kMonitoredSensorTable[k];
    bool excluded = false;
    if (v < exclusion_.vehicles()) {
      excluded = exclusion_.CannotEnterLoop(v, row.component);
      // A steady residual of its signature, watched since the alarm and quiet, that its
      // implied fault would have moved by a shift the sequential test detects.
      for (int r = 0; r < residual::kComponentResidualCount && !excluded && std::isfinite(f); ++r) {
        if (!(row.signature & Bit(r)) || (row.transient & Bit(r)) || (raised & Bit(r))) continue;
        if (flags.last_seq_gap[r] >= watched_from) continue;
        excluded = tau_ - watched_from >= exclusion_.QuietTimeToExclude(v, row.component, f, r);
      }
    }
    if (!excluded) open |= static_cast<std::uint8_t>(1u << k);
  }
  return open;
}

void TwoLevelIsolator::AdvanceTo(double t_s) {
  if (t_s != t_s_) Advance(t_s, true);
}

void TwoLevelIsolator::OnComponentBlind(int vehicle, int r, double t_s) {
  AdvanceTo(t_s);
  flags_[vehicle].last_blind[r] = tau_;
}

void TwoLevelIsolator::OnComponentFlag(int vehicle, int r, bool active, double t_s, double value) {
  VehicleFlags& f = flags_[vehicle];
  AdvanceTo(t_s);
  if (active) {
    f.active |= Bit(r);
    f.last_rise[r] = tau_;
    f.last_rise_s[r] = t_s_;
    f.rise_sign[r] = static_cast<std::int8_t>(value > 0.0 ? 1 : value < 0.0 ? -1 : 0);
  } else {
    f.active &= static_cast<ResidualMask>(~Bit(r));
  }
}

void TwoLevelIsolator::OnSequentialFlag(int vehicle, int r, bool active, double t_s, int sign) {
  VehicleFlags& f = flags_[vehicle];
  AdvanceTo(t_s);
  if (active) {
    f.seq_active |= Bit(r);
    f.last_seq_rise[r] = tau_;
    f.seq_sign[r] = static_cast<std::int8_t>(sign > 0 ? 1 : sign < 0 ? -1 : 0);
  } else {
    f.seq_active &= static_cast<ResidualMask>(~Bit(r));
  }
}

void TwoLevelIsolator::OnSequentialGap(int vehicle, int r, double t_s) {
  AdvanceTo(t_s);
  flags_[vehicle].last_seq_gap[r] = tau_;
}

TwoLevelIsolator::Pending TwoLevelIsolator::ChannelPending(int channel, double t_alarm,
                                                           double onset_s,
                                                           double evidence_from) const {
  const int vehicle = channel_vehicle_[channel];
  // One channel per follower; the residual of follower j watches spacing d_{j−1}.
  Pending p;
  p.t_alarm = t_alarm;
  p.evidence_from = evidence_from;
  p.onset_s = onset_s;
  p.channel = channel;
  p.spacing = vehicle - 1;
  p.candidates = {vehicle, vehicle - 1};
  p.raised_since = t_alarm;
  return p;
}

void TwoLevelIsolator::OnSystemRaised(int channel, double t_s, double withheld_from) {
  AdvanceTo(t_s);
  const double from = std::isnan(withheld_from) ? tau_ : std::min(tau_, withheld_from);
  raised_at_[channel] = tau_;
  raised_at_s_[channel] = t_s_;
  evidence_from_[channel] = from;
  pending_.push_back(ChannelPending(channel, tau_, t_s_, from));
}

void TwoLevelIsolator::Advance(double t_s, bool observed) {
  // The evidence clock (DESIGN §6, outages): it runs with the frames that carry every
  // vehicle's data, and stops while one is absent, for at most max_outage_s per outage.
  if (std::isfinite(t_s_) && t_s > t_s_) {
    const double dt = t_s - t_s_;
    if (observed) {
      unobserved_s_ = 0.0;
      tau_ += dt;
    } else {
      unobserved_s_ += dt;
      if (unobserved_s_ > o_.max_outage_s) tau_ += dt;
    }
  }
  t_s_ = t_s;
}

bool TwoLevelIsolator::EveryChannelExplainedByItsOwnCandidates() const {
  for (size_t j = 0; j < channel_vehicle_.size(); ++j) {
    if (channel_vehicle_[j] < 0) continue;
    const Pending p =
        ChannelPending(static_cast<int>(j), raised_at_[j], raised_at_s_[j], evidence_from_[j]);
    bool explained = false;
    for (int v : p.candidates) {
      explained |= v > 0 && MatchSignature(FlagsRaisedSince(v, p.evidence_from - o_.window_s));
    }
    if (!explained) return false;
  }
  return true;
}

FdiEvent TwoLevelIsolator::Conclusion(const Pending& p, int vehicle, const std::string& component,
                                      double t_s, std::vector<std::string> candidates) const {
  FdiEvent e;
  e.t_s = t_s;
  e.type = EventType::kDiagnosis;
  e.level = EventLevel::kSystem;
  e.vehicle = vehicle;
  e.component = component;
  e.candidates = std::move(candidates);
  e.onset_s = p.onset_s;
  e.spacing = p.spacing;
  if (p.channel >= 0) e.residual = channel_name_[p.channel];
  const std::string where =
      p.channel < 0 ? "every residual in alarm"
                    : e.residual + " in alarm (spacing d" + std::to_string(p.spacing) + ")";
  e.message = where + ": vehicle " + std::to_string(vehicle) + " " + component;
  if (component == kActuator) {
    e.message += " (every sensor excluded at the alarm's size: actuator or unmonitored fault)";
  } else if (component == kUndetermined) {
    std::string list;
    for (const std::string& c : e.candidates) list += (list.empty() ? "" : ", ") + c;
    e.message += " component (no signature, not every sensor excluded; still open: " + list + ")";
  }
  // A conclusion that replaces the provisional one is an event of its own.
  if (!p.given.empty() && !(vehicle == p.candidates[0] && component == p.given)) {
    e.type = EventType::kDiagnosisCorrected;
    e.corrects_vehicle = p.candidates[0];
    e.corrects_component = p.given;
    e.message += "; corrects the earlier diagnosis vehicle " + std::to_string(p.candidates[0]) +
                 " " + p.given;
  }
  return e;
}

void TwoLevelIsolator::Emit(FdiEvent e, std::vector<FdiEvent>* events) {
  VehicleFlags& f = flags_[e.vehicle];
  // The system alarm confirms what the component level already concluded in this episode (a
  // late system alarm, e.g. over a lossy network): not a second diagnosis.
  const bool confirms = f.reported && !f.reported_component.empty() &&
                        f.reported_component == e.component && e.type == EventType::kDiagnosis;
  f.reported = true;
  // The same conclusion reached again within the window (e.g. r1 first, then every residual
  // for a leader fault) is not repeated.
  given_.erase(std::remove_if(given_.begin(), given_.end(),
                              [&](const Given& g) { return tau_ - g.tau > o_.window_s; }),
               given_.end());
  for (const Given& g : given_) {
    if (g.vehicle == e.vehicle && g.component == e.component) return;
  }
  given_.push_back({e.vehicle, e.component, tau_});
  if (e.component != kUndetermined) f.last_named = tau_;
  if (confirms) return;
  events->push_back(std::move(e));
}

void TwoLevelIsolator::DetectLeaderCase(double t_s, const std::vector<bool>& system_active) {
  // Leader case (DESIGN §3.3): with two or more feasible residuals, all of them in alarm is the
  // signature of a leader fault; it replaces the per-channel pendings. A leader fault reaches
  // every r_j with the same response (DC gain −1 and the same pole in every channel), so they
  // cross their thresholds together, within the decision wait: a residual raised later is a
  // consequence of another fault (the platoon's reaction), and one raised long before (an
  // earlier fault) does not count either.
  int feasible = 0, active = 0;
  double first_raise = 1e300, last_raise = -1e300;
  for (size_t j = 0; j < channel_vehicle_.size(); ++j) {
    if (channel_vehicle_[j] < 0) continue;
    ++feasible;
    active += system_active[j] ? 1 : 0;
    first_raise = std::min(first_raise, raised_at_[j]);
    last_raise = std::max(last_raise, raised_at_[j]);
  }
  if (feasible < 2 || active != feasible || last_raise - first_raise > o_.decision_wait_s) return;
  Pending leader;
  leader.t_alarm = t_s;  // the earliest channel alarm, below
  leader.evidence_from = t_s;
  leader.onset_s = t_s_;
  leader.channel = -1;
  leader.spacing = -1;
  leader.candidates = {0, -1};
  bool had_channel_pending = false;
  for (const Pending& p : pending_) {
    if (p.channel < 0) continue;
    // Raised within the decision wait of each other, no channel has concluded yet.
    leader.evidence_from = std::min(leader.evidence_from, p.evidence_from);
    if (p.t_alarm < leader.t_alarm) {
      leader.t_alarm = p.t_alarm;
      leader.onset_s = p.onset_s;
    }
    had_channel_pending = true;
  }
  if (!had_channel_pending) return;
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                [](const Pending& p) { return p.channel >= 0; }),
                 pending_.end());
  leader.raised_since = leader.t_alarm;
  pending_.push_back(leader);
}

void TwoLevelIsolator::ResolvePendings(double t_s, std::vector<FdiEvent>* events) {
  for (size_t k = 0; k < pending_.size();) {
    Pending& p = pending_[k];
    const bool waited = t_s >= p.t_alarm + o_.decision_wait_s;
    if (!AlarmActive(p)) {
      p.raised_since = NAN;
    } else if (std::isnan(p.raised_since)) {
      p.raised_since = t_s;
    }
    bool done = false;
    for (int v : p.candidates) {
      if (v < 0 || v >= vehicles_) continue;
      const double since = p.evidence_from - o_.window_s;
      auto match = MatchSignature(FlagsRaisedSince(v, since));
      // Once every residual has had time to respond — a decision wait after the alarm, or after
      // the candidate's first flag of the episode (the onset is no later) when R3/R4 were not
      // blind since (they are after an outage, which delays every response) — a transient one
      // blind over the onset, and the sequential flags beside the fixed ones.
      const bool responded = waited || ((BlindSince(v, since) & kTransientResiduals) == 0 &&
                                        t_s >= FirstFlagSince(v, since) + o_.decision_wait_s);
      if (!match && responded) {
        match = MatchSignatureAcrossBlindness(FlagsRaisedSince(v, since), BlindSince(v, since),
                                              flags_[v].rise_sign);
      }
      if (!match && responded) {
        match = MatchWithSequential(v, FlagsRaisedSince(v, since), since, BlindSince(v, since));
      }
      if (match) {
        Emit(Conclusion(p, v, std::string(sim::ComponentName(*match)), t_s_), events);
        done = true;
        break;
      }
    }
    if (!done && p.given.empty() && waited && p.channel < 0 &&
        EveryChannelExplainedByItsOwnCandidates()) {
      // No leader signature, but every residual's alarm has a follower's signature of its own:
      // several faults at once (residuals already in alarm when a monitor starts mid-run all
      // cross their thresholds at its first decision), not the leader. One pending per channel
      // again, resolved below in this step.
      pending_.erase(pending_.begin() + static_cast<long>(k));
      for (size_t j = 0; j < channel_vehicle_.size(); ++j) {
        if (channel_vehicle_[j] >= 0) {
          pending_.push_back(ChannelPending(static_cast<int>(j), raised_at_[j], raised_at_s_[j],
                                            evidence_from_[j]));
        }
      }
      continue;
    }
    if (!done && waited && p.given != kActuator && AlarmActive(p)) {
      // Every component residual has had time to respond (decision_wait_s covers the slowest),
      // and no signature matched: "actuator or unmonitored" once every sensor is excluded at
      // the alarm's size, "undetermined" with the open candidates until then.
      const std::uint8_t open = OpenSensors(p);
      if (open == 0) {
        Emit(Conclusion(p, p.candidates[0], kActuator, t_s_), events);
        p.given = kActuator;
      } else if (p.given.empty()) {
        Emit(Conclusion(p, p.candidates[0], kUndetermined, t_s_, CandidateNames(open)), events);
        p.given = kUndetermined;
      }
    }
    if (!done && t_s >= p.t_alarm + o_.window_s) done = true;
    if (done) {
      pending_.erase(pending_.begin() + static_cast<long>(k));
    } else {
      ++k;
    }
  }
}

void TwoLevelIsolator::DiagnoseComponentOnly(double t_s, std::vector<FdiEvent>* events) {
  for (int v = 0; v < vehicles_; ++v) {
    VehicleFlags& f = flags_[v];
    // The episode's flags: those active now and those raised within the last window.
    const ResidualMask mask = f.active | FlagsRaisedSince(v, t_s - o_.window_s);
    // With the sequential flags: they count only once a fixed-threshold flag names the vehicle,
    // from a window before its episode's first flag (as a system alarm's, ±window around it):
    // an onset's transient (R3/R4 over W) is often over when the first fixed flag comes.
    double first_rise = tau_;
    for (int r = 0; r < residual::kComponentResidualCount; ++r) {
      if (mask & Bit(r)) first_rise = std::min(first_rise, f.last_rise[r]);
    }
    const double evidence_from = first_rise - o_.window_s;  // first_rise ≤ t_s (= τ)
    const ResidualMask ext =
        mask == 0 ? 0 : (mask | f.seq_active | SequentialSince(v, evidence_from));
    if (mask != f.last_mask) {
      f.last_mask = mask;
      f.last_change = t_s;
    }
    if (ext != f.last_ext_mask) {
      f.last_ext_mask = ext;
      f.last_ext_change = t_s;
    }
    if (mask == 0) {
      f.reported = false;
      f.reported_component.clear();
      continue;
    }
    bool candidate_of_pending = false;
    for (const Pending& p : pending_) {
      candidate_of_pending |= p.candidates[0] == v || p.candidates[1] == v;
    }
    // An undetermined conclusion of this episode may still be completed.
    const bool undetermined = f.reported && f.reported_component == kUndetermined;
    if ((f.reported && !undetermined) || candidate_of_pending) continue;
    auto match = MatchSignature(mask);
    if (match && t_s - f.last_change < o_.component_settle_s) continue;
    if (!match) {
      if (t_s - f.last_ext_change < o_.component_settle_s) continue;
      match = MatchWithSequential(v, mask, evidence_from, 0);
    }
    double onset = t_s_;
    for (int r = 0; r < residual::kComponentResidualCount; ++r) {
      if (mask & Bit(r)) onset = std::min(onset, f.last_rise_s[r]);
    }
    // No row matches even with the sequential flags: weigh the open candidates against each
    // other on the residuals' block means since a window before the first flag, once per block.
    LikelihoodDecision weighed;
    if (!match && likelihood_.enabled() && likelihood_.BlockOf(t_s_) != f.last_weighed_block) {
      f.last_weighed_block = likelihood_.BlockOf(t_s_);
      weighed = likelihood_.Decide(v, SensorsConsistentWith(ext, SignsOf(v, mask)),
                                   onset - o_.window_s, t_s_);
      match = weighed.chosen;
    }
    FdiEvent e;
    e.t_s = t_s_;
    e.type = undetermined ? EventType::kDiagnosisCorrected : EventType::kDiagnosis;
    e.level = EventLevel::kComponent;
    e.vehicle = v;
    e.onset_s = onset;
    if (weighed.chosen) {
      e.component = std::string(sim::ComponentName(*match));
      char figures[96];
      std::snprintf(figures, sizeof figures, "ln Λ = %.1f against %s; fit %.0f over %d block means",
                    weighed.log_ratio, std::string(sim::ComponentName(weighed.runner_up)).c_str(),
                    weighed.fit, weighed.terms);
      e.message = "component flags of vehicle " + std::to_string(v) +
                  " match no signature; the residuals' block means name " + e.component + " (" +
                  figures + "; no system alarm)";
    } else if (match) {
      e.component = std::string(sim::ComponentName(*match));
      e.message = "component flags of vehicle " + std::to_string(v) + " match " + e.component +
                  " (no system alarm: the control loop has not felt it)";
    } else {
      // No row matches, and no system alarm has come to resolve it, within a window of the
      // first flag: the vehicle, and the sensors whose signature the flags are part of.
      if (undetermined || tau_ - first_rise < o_.window_s) continue;
      // A system residual that covers the vehicle could not decide within the last decision
      // wait: its alarm may still come (it confirms over N_c samples once it decides again).
      bool withheld = false;
      for (size_t j = 0; j < channel_vehicle_.size(); ++j) {
        const bool covers = channel_vehicle_[j] == v || channel_vehicle_[j] == v + 1;
        withheld |= covers && withheld_at_[j] >= t_s_ - o_.decision_wait_s;
      }
      if (withheld) continue;
      for (sim::Component c : SensorsConsistentWith(ext, SignsOf(v, mask))) {
        e.candidates.emplace_back(sim::ComponentName(c));
      }
      if (e.candidates.empty()) continue;  // no single sensor's signature holds them
      e.component = kUndetermined;
      std::string list;
      for (const std::string& c : e.candidates) list += (list.empty() ? "" : ", ") + c;
      e.message = "component flags of vehicle " + std::to_string(v) +
                  " match no signature (no system alarm); still open: " + list;
    }
    if (undetermined) {
      e.corrects_vehicle = v;
      e.corrects_component = kUndetermined;
      e.message +=
          "; corrects the earlier diagnosis vehicle " + std::to_string(v) + " " + kUndetermined;
    }
    f.reported_component = e.component;
    if (e.component != kUndetermined) f.last_named = tau_;
    events->push_back(std::move(e));
    f.reported = true;
  }
}

void TwoLevelIsolator::CheckRestoredPendings() const {
  const int channels = static_cast<int>(channel_vehicle_.size());
  auto refuse = [](const std::string& what) {
    throw InvalidArgument("pipeline state is malformed: the isolator's " + what);
  };
  for (const Pending& p : pending_) {
    if (p.channel < -1 || p.channel >= channels) {
      refuse("pending of channel " + std::to_string(p.channel) + " (it has " +
             std::to_string(channels) + ")");
    }
    for (size_t k = 0; k < p.candidates.size(); ++k) {
      const int v = p.candidates[k];
      if (v < (k == 0 ? 0 : -1) || v >= vehicles_) {
        refuse("pending with candidate vehicle " + std::to_string(v) + " (it has " +
               std::to_string(vehicles_) + ")");
      }
    }
  }
  for (size_t size : {system_active_.size(), system_level_.size()}) {
    if (size != 0 && size != channel_vehicle_.size()) {
      refuse("step of " + std::to_string(size) + " channels (it has " + std::to_string(channels) +
             ")");
    }
  }
}

void TwoLevelIsolator::Step(double t_s, const std::vector<bool>& system_active,
                            std::vector<FdiEvent>* events) {
  Step(t_s, system_active, std::vector<double>(system_active.size(), NAN), events);
}

void TwoLevelIsolator::Step(double t_s, const std::vector<bool>& system_active,
                            const std::vector<double>& system_level,
                            std::vector<FdiEvent>* events) {
  AdvanceTo(t_s);
  system_active_ = system_active;
  system_level_ = system_level;
  // Every time below is on the evidence clock; the events carry the frame's time.
  DetectLeaderCase(tau_, system_active);
  ResolvePendings(tau_, events);
  DiagnoseComponentOnly(tau_, events);
}

}  // namespace fdi::decision
