#pragma once

#include <chrono>
#include <vector>

#include "fdi/decision/fdi_event.hpp"
#include "fdi/services/platoon_clock.hpp"

namespace fdi::services {

/// The monitor's watch on the agents' host clocks (docs/NETWORK.md "Clocks"). The platoon's
/// ticks run on the platoon clock, so a host clock that steps or is far off does not disturb
/// the FDI — but that host's timestamps (its logs, what it stores) are off, and an operator
/// should know. A clock_fault alarm (level communication, p<P>/clock/v<i>) is raised for a
/// vehicle whose host offset (PeerClock::host_offset_ns) changed by more than kStepS (and the
/// two answers' uncertainties) between two answers once it is warm (kWarmUpAnswers) — cleared
/// kSettleS after its last step — or lies beyond kMaxHostOffsetS —
/// cleared once it is back within. An agent that stops answering keeps its state.
class ClockWatch {
 public:
  using Clock = std::chrono::steady_clock;
  /// A change of a host's offset between two answers that is a step, not drift (500 ppm over
  /// the 1 s between two answers is 0.5 ms) nor the estimate's noise (well under 10 ms even
  /// beside 20 ± 5 ms of delay).
  static constexpr double kStepS = 0.05;
  static constexpr double kSettleS = 5.0;
  /// A vehicle's first answers are its agent's clock converging (under a loaded machine its
  /// first estimate was 75 ms off): steps are judged from its kWarmUpAnswers-th answer on, and
  /// only beyond kStepS plus both answers' uncertainties.
  static constexpr int kWarmUpAnswers = 5;

  explicit ClockWatch(int vehicles);
  /// The agents' answers as they stand at `now` (simulated time `t_s`); the changes of the
  /// vehicles' clock_fault alarms are appended to `changes`.
  void Observe(const std::vector<PeerClock>& peers, double t_s, Clock::time_point now,
               std::vector<decision::FdiEvent>* changes);
  bool faulty(int vehicle) const;

 private:
  struct Host {
    bool known = false;
    int answers = 0;
    double offset_ns = 0.0;
    double uncertainty_ns = 0.0;
    Clock::time_point heard;
    bool stepped = false;  // within kSettleS of a step
    Clock::time_point last_step;
    bool beyond = false;  // beyond kMaxHostOffsetS
    bool raised = false;
  };
  std::vector<Host> hosts_;
};

}  // namespace fdi::services
