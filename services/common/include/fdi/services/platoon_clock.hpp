#pragma once

#include <chrono>
#include <cstdint>
#include <limits>
#include <mutex>
#include <optional>
#include <vector>

#include "fdi/services/clock_estimator.hpp"

namespace fdi::services {

/// How far a host's realtime clock may be off the platoon clock [s]. The platoon's ticks do not
/// depend on it, but a host's logs, its alarm history and its certificates' validity do: beyond
/// it the host is misconfigured, not drifting — an agent refuses to start on it, the monitor
/// raises a clock_fault alarm for it.
inline constexpr double kMaxHostOffsetS = 10.0;

/// The platoon clock as this process sees it (docs/NETWORK.md "Clocks"): ns since 1970 on the
/// clock of the agent that keeps it, as a function of this process's steady clock.
///
/// The agent that decides the platoon's tick 0 keeps it (stratum 0): its platoon clock is its
/// steady clock plus the CLOCK_REALTIME − CLOCK_MONOTONIC it read when it began keeping it, so
/// a later step of its host's realtime clock (an NTP step, a wrong RTC corrected) does not move
/// the platoon's time. Every other process follows it (stratum n > 0) through a ClockEstimator
/// fed with the four-timestamp exchanges of ClockService, whose local times are steady-clock
/// times: a step of the follower's own realtime clock does not move its ticks either. What
/// the hosts' realtime clocks read is measured against it (HostOffsetNs) and reported.
///
/// Thread-safe: the exchanges arrive on a DDS listener thread, the ticks read it on the main one.
class PlatoonClock {
 public:
  using Steady = std::chrono::steady_clock;

  /// The estimator's window: 16 exchanges (≈ 16 s at ClockService's 1 s) keep the error within
  /// 2 ms beside 20 ± 5 ms of one-way delay (8: 2.7 ms at the worst; clock_estimator_table).
  static constexpr int kWindow = 16;
  PlatoonClock() : PlatoonClock(DefaultOptions()) {}
  explicit PlatoonClock(ClockEstimator::Options options) : estimator_(options) {}
  static ClockEstimator::Options DefaultOptions() {
    ClockEstimator::Options o;
    o.window = kWindow;
    return o;
  }

  /// From now on this process keeps the platoon clock (stratum 0).
  void Keep();
  /// Follows the exchanges of a server of `stratum` − 1 whose own uncertainty is
  /// `server_uncertainty_ns`. A change of server restarts the estimate from the new server's
  /// first accepted exchange (until then the old one stands: once known, the clock stays
  /// known). No-op while keeping.
  ClockEstimator::Outcome Add(const ClockExchange& e, int server, int server_stratum,
                              double server_uncertainty_ns);

  bool keeper() const;
  /// Whether the platoon clock is known here (kept, or at least one exchange accepted).
  bool synced() const;
  /// 0 keeping it, n following a server of stratum n − 1; −1 before it is known.
  int stratum() const;
  /// The server followed; −1 keeping it or before it is known.
  int server() const;

  /// The platoon clock now [ns since 1970]. Requires synced().
  std::int64_t NowNs() const;
  /// NowNs() in ms, or this host's realtime clock where the platoon clock is not known yet.
  std::int64_t NowMsOrRealtime() const;
  /// The platoon clock at steady time `t` [ns]. Requires synced().
  std::int64_t At(Steady::time_point t) const;
  /// The steady time at which the platoon clock reads `platoon_ns`. Requires synced().
  Steady::time_point ToSteady(std::int64_t platoon_ns) const;
  /// ± of NowNs() [ns]: the estimator's, plus the server's own (0 keeping it).
  double uncertainty_ns() const;
  /// The round trip of the exchange the estimate rests on [ns]; NaN keeping it or unknown.
  double round_trip_ns() const;
  /// The drift of this host's steady clock against the platoon clock [ppm]; 0 keeping it.
  double drift_ppm() const;
  /// This host's CLOCK_REALTIME − the platoon clock now [ns] (> 0: the host's clock is
  /// ahead). Requires synced().
  double HostOffsetNs() const;
  /// Steps of the server's time the estimator detected (re-converged each time).
  int steps() const;

 private:
  static std::int64_t SteadyNs(Steady::time_point t);
  std::int64_t AtLocked(std::int64_t steady_ns) const;

  mutable std::mutex mutex_;
  ClockEstimator estimator_;
  bool keeping_ = false;
  std::int64_t kept_base_ns_ = 0;  // platoon − steady, keeping it
  int server_ = -1;
  int server_stratum_ = -1;
  double server_uncertainty_ns_ = 0.0;
};

/// What the exchanges say of one agent of a platoon that answers for its clock.
struct PeerClock {
  int vehicle = -1;
  int stratum = -1;             ///< 0: keeps the platoon clock
  double host_offset_ns = 0.0;  ///< its host's CLOCK_REALTIME − the platoon clock
  double uncertainty_ns = 0.0;  ///< ± of its own platoon clock
  double round_trip_ns = 0.0;   ///< least round trip of this process's last exchanges with it
  std::chrono::steady_clock::time_point heard;
};

/// A process's view of a platoon's clocks: its own host's offset and uncertainty, and what the
/// agents answered (ClockService::Peers). NaN where not known.
struct ClockView {
  double host_offset_ns = std::numeric_limits<double>::quiet_NaN();
  double uncertainty_ns = std::numeric_limits<double>::quiet_NaN();
  std::vector<PeerClock> peers;
};
/// `clock`'s view with `peers`.
ClockView ViewOf(const PlatoonClock& clock, std::vector<PeerClock> peers);

}  // namespace fdi::services
