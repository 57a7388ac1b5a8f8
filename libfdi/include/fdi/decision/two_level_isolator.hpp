#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "fdi/common/state_archive.hpp"
#include "fdi/decision/candidate_likelihood.hpp"
#include "fdi/decision/component_signature.hpp"
#include "fdi/decision/fdi_event.hpp"
#include "fdi/decision/sensor_exclusion.hpp"

namespace fdi::decision {

/// Options of TwoLevelIsolator (DESIGN §6). Defaults: window 5 s (DESIGN §7), decision wait
/// 1.3 s (ComponentResponseBound of the DESIGN §7 component parameters), settle 1 s.
struct IsolatorOptions {
  /// Component flags raised within ± this of a system alarm belong to it; a provisional
  /// (actuator) diagnosis may be corrected until this long after the alarm [s].
  double window_s = 5.0;
  /// How long after a system alarm the isolator waits for a component signature before it
  /// concludes "actuator or unmonitored" (or the leader, when every residual is in alarm).
  /// It must cover the slowest component residual's response, not the whole window: see
  /// pipeline::ComponentResponseBound [s].
  double decision_wait_s = 1.3;
  /// A component-only signature (no system alarm) must hold this long before it is diagnosed,
  /// so that a signature still being completed (R5 after R2) is not reported half-way [s].
  double component_settle_s = 1.0;
  /// An outage (a frame without some vehicle's data) stops the evidence clock for at most this
  /// long: beyond it the silent vehicle is its own communication alarm, and the others'
  /// decisions go on [s].
  double max_outage_s = 10.0;
};

/// The two-level decision of DESIGN §6. A system alarm on r_j (the residual of follower j,
/// spacing d_{j−1}) makes vehicles j and j−1 candidates (j first); every residual raised
/// within one decision wait of each other makes the leader the candidate. The candidates' component
/// flags raised within ± window of the alarm are matched exactly against the signature rows: a
/// match names vehicle and component. Once decision_wait_s has passed, the flags of the
/// sequential test (OnSequentialFlag: a BlockCusum per residual, far below the fixed thresholds)
/// complete them, directions checked. With no match by then and the alarm still raised, vehicle
/// j's sensors are weighed against the size the alarm implies (SensorExclusion): "actuator"
/// (or unmonitored) when every one is excluded, else "undetermined" with the candidates still
/// open. Either conclusion is provisional until the window ends: a signature that completes
/// later, or an undetermined one whose last sensor is excluded, is reported as a
/// kDiagnosisCorrected event naming what it replaces. An alarm that has cleared by the decision
/// wait (its threshold caught up with it) concludes nothing until it is raised again. Flags raised
/// long before (a fault already diagnosed) do not count. Component flags of a vehicle that no
/// system diagnosis covers are diagnosed on their own once their signature (completed by the
/// sequential flags) matches and holds; one that matches no row a window after its first flag,
/// no system residual covering the vehicle being withheld, is "undetermined". Every
/// residual in alarm without a leader signature, where each residual's alarm has a signature of one
/// of its own candidates (vehicle j or j−1, not the leader), is several faults at once, not the
/// leader: each channel is resolved on its own (a monitor started mid-run sees every residual
/// already in alarm cross its threshold at its first decision).
///
/// Outages: every duration above (the window, the decision wait, the settle) is measured on an
/// evidence clock that runs only with frames carrying every vehicle's data (Advance). Evidence
/// split by an outage — a component flag raised before it, the system alarm after — is one
/// episode, and nothing is concluded while the data to conclude on is missing. The events carry
/// the frames' own times. A signature one of whose transient residuals (R3/R4) was blind over
/// the onset is matched without it, by direction (MatchSignatureAcrossBlindness), once the
/// decision wait has passed without an exact match.
class TwoLevelIsolator {
 public:
  /// @param channel_vehicle for each system channel, the vehicle it isolates (−1: infeasible).
  /// @param channel_name for each system channel, its residual's name (r1, r2, ...).
  TwoLevelIsolator(int vehicles, std::vector<int> channel_vehicle,
                   std::vector<std::string> channel_name, const IsolatorOptions& options);

  /// The frame at t_s begins; `observed`: it carries every vehicle's data. Called before the
  /// frame's OnSystemRaised/OnComponentFlag/Step; a caller that never calls it observes every
  /// frame.
  void Advance(double t_s, bool observed);
  /// @param withheld_from the evidence clock when the channel's decisions began to be
  ///        withheld (its inputs refused: an outage), if it was raised at its first decisions
  ///        after them: it may have crossed its threshold at any time since, so the window is
  ///        counted from there (NaN: raised now).
  void OnSystemRaised(int channel, double t_s, double withheld_from = NAN);
  /// The channel's decisions are withheld at t_s (an input refused or missing): its alarm may
  /// still come, so a component-only partial signature it covers is not concluded on until a
  /// decision wait after.
  void OnSystemWithheld(int channel, double t_s);
  /// The evidence clock now [s].
  double evidence_clock() const { return tau_; }
  /// @param value the filtered residual at the change (its sign is the fault's direction).
  void OnComponentFlag(int vehicle, int residual, bool active, double t_s, double value = 0.0);
  /// The residual of a present vehicle had no valid update at t_s (a refused reading, R3/R4's
  /// window started afresh after an outage): it could not respond then.
  void OnComponentBlind(int vehicle, int residual, double t_s);
  /// The sequential test of a component residual (BlockCusum) rose (sign: its side) or fell.
  void OnSequentialFlag(int vehicle, int residual, bool active, double t_s, int sign);
  /// A block of the sequential test had no valid sample: the residual was not watched.
  void OnSequentialGap(int vehicle, int residual, double t_s);
  /// The model that weighs a vehicle's sensors against a system alarm's size; without one
  /// (the default) no sensor is ever excluded and no conclusion is "actuator".
  void SetExclusion(SensorExclusion exclusion) { exclusion_ = std::move(exclusion); }
  /// The likelihood test between the sensors a component-only partial signature leaves open
  /// (DESIGN §6, "Telling the open candidates apart"); without one (the default) such an
  /// episode stays undetermined.
  void SetLikelihood(CandidateLikelihood likelihood) { likelihood_ = std::move(likelihood); }
  /// A valid raw sample of a component residual: the likelihood test's evidence.
  void OnResidualSample(int vehicle, int residual, double t_s, double raw) {
    if (likelihood_.enabled()) likelihood_.OnSample(vehicle, residual, t_s, raw);
  }
  /// Resolves what can be resolved at t_s; appends diagnoses to `events`.
  /// @param system_level each channel's filtered residual r̄_j: the equivalent fault f_j of its
  ///        own vehicle (DC gain 1), −f_0 of the leader's (DC gain −1, DESIGN §3.3).
  void Step(double t_s, const std::vector<bool>& system_active,
            const std::vector<double>& system_level, std::vector<FdiEvent>* events);
  /// Step without levels: nothing can be excluded.
  void Step(double t_s, const std::vector<bool>& system_active, std::vector<FdiEvent>* events);

  const IsolatorOptions& options() const { return o_; }

  /// The mutable state for pipeline::SavePipelineState: the likelihood test's blocks, the
  /// pendings, every vehicle's flags, the channels' last raises, the clocks and the diagnoses
  /// given (the vehicle count, the channels, the options and the exclusion model come from the
  /// constructor and the setters).
  /// @throws fdi::InvalidArgument (loading) if a pending names a channel or vehicle out of range.
  template <class Archive>
  void SerializeState(Archive& ar) {
    ar(likelihood_, state::ResizableLength(system_active_), state::ResizableLength(system_level_),
       state::ResizableLength(pending_), flags_, raised_at_, raised_at_s_, evidence_from_,
       withheld_at_, t_s_, tau_, unobserved_s_, state::ResizableLength(given_));
    if constexpr (Archive::is_loading::value) {
      CheckRestoredPendings();
      pending_.reserve(channel_vehicle_.size() + 1);
    }
  }

 private:
  struct Pending {
    double t_alarm = 0.0;  // on the evidence clock: the decision wait counts from it
    // The component flags raised within the window before this belong to it (t_alarm, or
    // when the channel's decisions began to be withheld before it).
    double evidence_from = 0.0;
    double onset_s = 0.0;  // the frame time of the alarm
    int channel = -1;      // −1 for the leader case
    int spacing = -1;
    std::array<int, 2> candidates{-1, -1};  // −1 where absent; the channel's own vehicle first
    // The provisional conclusion given ("actuator", "undetermined"), "" none yet; a
    // signature match (or, for "undetermined", the last exclusion) corrects it.
    std::string given;
    // Since when (evidence clock) the alarm has been raised without a break (NaN: not now):
    // a sensor's residual must have been watched and quiet over that time to be excluded.
    double raised_since = NAN;
    template <class Archive>
    void SerializeState(Archive& ar) {
      ar(t_alarm, evidence_from, onset_s, channel, spacing, candidates, given, raised_since);
    }
  };
  struct VehicleFlags {
    ResidualMask active = 0;
    std::array<double, residual::kComponentResidualCount> last_rise;    // evidence clock
    std::array<double, residual::kComponentResidualCount> last_rise_s;  // frame time
    std::array<double, residual::kComponentResidualCount> last_blind;   // evidence clock
    residual::ResidualDirection rise_sign{};  // the sign of each residual at its last rise
    // The sequential test (evidence clock): its last rise, its side then, its last gap.
    ResidualMask seq_active = 0;
    std::array<double, residual::kComponentResidualCount> last_seq_rise;
    std::array<double, residual::kComponentResidualCount> last_seq_gap;
    residual::ResidualDirection seq_sign{};
    ResidualMask last_ext_mask = 0;  // the component-only episode with the sequential flags
    double last_ext_change = -1e300;
    double last_change = -1e300;
    ResidualMask last_mask = 0;
    long last_weighed_block = -1;  // the likelihood test's last look (a block index)
    double last_named = -1e300;    // the last definite diagnosis of this vehicle (evidence clock)
    bool reported = false;         // a diagnosis (either level) named this vehicle in this episode
    std::string reported_component;  // what the component-level diagnosis of it said
    template <class Archive>
    void SerializeState(Archive& ar) {
      ar(active, last_rise, last_rise_s, last_blind, rise_sign, seq_active, last_seq_rise,
         last_seq_gap, seq_sign, last_ext_mask, last_ext_change, last_change, last_mask,
         last_weighed_block, last_named, reported, reported_component);
    }
  };

  /// Flags raised at or after `since` (the window of DESIGN §6), active or not.
  ResidualMask FlagsRaisedSince(int vehicle, double since) const;
  /// The residuals of `vehicle` that were blind at or after `since`.
  ResidualMask BlindSince(int vehicle, double since) const;
  /// The sequential flags of `vehicle` raised at or after `since`.
  ResidualMask SequentialSince(int vehicle, double since) const;
  /// The sequential flags of `vehicle` still up with no definite diagnosis of the vehicle since
  /// a window before they rose: evidence of a shift nothing has explained yet, however long ago
  /// they rose.
  ResidualMask UnexplainedSequential(int vehicle) const;
  /// The evidence clock of the first flag of `vehicle` (either kind) raised at or after `since`,
  /// or still up and unexplained (sequential); +∞ when none.
  double FirstFlagSince(int vehicle, double since) const;
  /// A match of the fixed-threshold flags `exact` completed by the sequential ones raised
  /// since `since`, directions checked (MatchSignatureAcrossBlindness, blind transients left
  /// out).
  std::optional<sim::Component> MatchWithSequential(int vehicle, ResidualMask exact, double since,
                                                    ResidualMask blind) const;
  /// The sign of each residual of `vehicle`: its fixed-threshold flag's at its rise for those
  /// in `exact`, its sequential test's side for the others.
  residual::ResidualDirection SignsOf(int vehicle, ResidualMask exact) const;
  /// The sensors of the pending's vehicle that the system alarm's size does not exclude
  /// (SensorExclusion): bit k for row k of kMonitoredSensorTable. Re-weighed every step while
  /// undetermined, so it allocates nothing.
  std::uint8_t OpenSensors(const Pending& p) const;
  /// The equivalent fault f of the pending's vehicle now (DESIGN §3.2), from the alarm's
  /// residual level: DC gain 1 for the channel's own vehicle, −1 for the leader (§3.3).
  double ImpliedLevel(const Pending& p) const;
  /// The pending's system alarm is raised now.
  bool AlarmActive(const Pending& p) const;
  /// A call at a new frame time t_s without Advance(): that frame is observed (callers that
  /// never call Advance() see every frame).
  void AdvanceTo(double t_s);
  /// The pending of an alarm of `channel` raised at `t_alarm`.
  Pending ChannelPending(int channel, double t_alarm, double onset_s, double evidence_from) const;
  /// Whether every feasible channel's last alarm has a matching signature on one of its
  /// candidates other than the leader (raised within the window before it, or since).
  bool EveryChannelExplainedByItsOwnCandidates() const;
  /// Replaces the channel pendings by one leader pending when every residual is in alarm.
  void DetectLeaderCase(double t_s, const std::vector<bool>& system_active);
  /// Resolves the pendings: a signature match, the provisional actuator conclusion, the end
  /// of the correction window.
  void ResolvePendings(double t_s, std::vector<FdiEvent>* events);
  /// Component-level diagnoses of vehicles that no system alarm covers.
  void DiagnoseComponentOnly(double t_s, std::vector<FdiEvent>* events);
  /// The system-level diagnosis (or correction) event of pending `p`.
  FdiEvent Conclusion(const Pending& p, int vehicle, const std::string& component, double t_s,
                      std::vector<std::string> candidates = {}) const;
  /// Appends `e` unless the same conclusion was given within the window.
  void Emit(FdiEvent e, std::vector<FdiEvent>* events);
  /// After a restore: every pending's channel and candidates index this isolator's channels and
  /// vehicles, and the step's vectors have its channel count (or are empty, before a step).
  /// @throws fdi::InvalidArgument naming the first that does not.
  void CheckRestoredPendings() const;

  int vehicles_;
  std::vector<int> channel_vehicle_;
  std::vector<std::string> channel_name_;
  IsolatorOptions o_;
  SensorExclusion exclusion_;
  CandidateLikelihood likelihood_;
  std::vector<bool> system_active_;   // the current step's
  std::vector<double> system_level_;  // the current step's (NaN: unknown)
  std::vector<Pending> pending_;
  std::vector<VehicleFlags> flags_;
  std::vector<double> raised_at_;      // per channel, the last raise (evidence clock)
  std::vector<double> raised_at_s_;    // the same in frame time
  std::vector<double> evidence_from_;  // per channel, the last raise's Pending::evidence_from
  std::vector<double> withheld_at_;  // per channel, the frame time its decisions were last withheld
  double t_s_ = NAN;                 // the current frame's time
  double tau_ = 0.0;                 // the evidence clock
  double unobserved_s_ = 0.0;        // how long the current outage has lasted
  struct Given {
    int vehicle;
    std::string component;
    double tau;
    template <class Archive>
    void SerializeState(Archive& ar) {
      ar(vehicle, component, tau);
    }
  };
  std::vector<Given> given_;  // system diagnoses of the last window: not repeated
};

}  // namespace fdi::decision
