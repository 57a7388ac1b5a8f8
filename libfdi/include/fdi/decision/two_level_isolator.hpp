#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "fdi/decision/component_signature.hpp"
#include "fdi/decision/fdi_event.hpp"

namespace fdi::decision {

/// Options of TwoLevelIsolator (DESIGN §6).
struct IsolatorOptions {
  double window_s = 5.0;            ///< Component flags within ± this of a system alarm count.
  double component_settle_s = 1.0;  ///< A component-only signature must hold this long.
};

/// The two-level decision of DESIGN §6. A system alarm on r_j (the residual of follower j,
/// spacing d_{j−1}) makes vehicles j and j−1 candidates (j first); every residual raised
/// within one window makes the leader the candidate. The candidates' component flags raised
/// within ± window of the alarm are matched exactly against the signature rows: a match names
/// vehicle and component; no match by the end of the window means an actuator or unmonitored
/// fault of vehicle j. Flags raised long before (a fault already diagnosed) do not count.
/// Component flags of a vehicle that no system diagnosis covers are diagnosed on their own
/// once their signature matches and holds (a sensor fault the loop has not felt).
class TwoLevelIsolator {
 public:
  /// @param channel_vehicle for each system channel, the vehicle it isolates (−1: infeasible).
  TwoLevelIsolator(int vehicles, std::vector<int> channel_vehicle, const IsolatorOptions& options);

  void OnSystemRaised(int channel, double t_s);
  void OnComponentFlag(int vehicle, int residual, bool active, double t_s);
  /// Resolves what can be resolved at t_s; appends diagnoses to `events`.
  void Step(double t_s, const std::vector<bool>& system_active, std::vector<FdiEvent>* events);

 private:
  struct Pending {
    double t_alarm;
    int channel;  // −1 for the leader case
    int spacing;
    std::array<int, 2> candidates;  // −1 where absent; the channel's own vehicle first
  };
  struct VehicleFlags {
    ResidualMask active = 0;
    std::array<double, residual::kComponentResidualCount> last_rise;
    double last_change = -1e300;
    ResidualMask last_mask = 0;
    bool reported = false;  // a diagnosis (either level) named this vehicle in this episode
  };

  /// Flags raised at or after `since` (the window of DESIGN §6), active or not.
  ResidualMask FlagsRaisedSince(int vehicle, double since) const;
  void Diagnose(const Pending& p, int vehicle, const char* component, double t_s,
                std::vector<FdiEvent>* events);

  int vehicles_;
  std::vector<int> channel_vehicle_;
  IsolatorOptions o_;
  std::vector<Pending> pending_;
  std::vector<VehicleFlags> flags_;
  std::vector<double> raised_at_;  // per channel, the last raise
  struct Given {
    int vehicle;
    std::string component;
    double t_s;
  };
  std::vector<Given> given_;  // system diagnoses of the last window: not repeated
};

}  // namespace fdi::decision
