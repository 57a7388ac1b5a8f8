#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <limits>
#include <vector>

namespace fdi::services {

/// How the sample latency is measured (FleetStatus.latency_method, the console shows it).
inline constexpr const char* kLatencyMethod =
    "one-way: the monitor's platoon clock at take minus the writer's DDS source_timestamp, "
    "which the agents write in the platoon clock; within the two clocks' uncertainties";

/// The network figures of one vehicle's sample stream. Window figures cover the samples that
/// arrived in the last NetworkStats window; "run" figures the whole run.
struct LinkStats {
  std::uint64_t window_samples = 0;  ///< Samples that arrived in the window.
  std::uint64_t window_lost = 0;     ///< Sequence numbers skipped by the samples in the window.
  /// window_lost / (window_samples + window_lost) in %; NaN with nothing in the window.
  double loss_pct = std::numeric_limits<double>::quiet_NaN();
  double latency_p50_ms = std::numeric_limits<double>::quiet_NaN();  ///< Median one-way latency in
                                                                     ///< the window; NaN if none.
  double latency_p99_ms =
      std::numeric_limits<double>::quiet_NaN();  ///< 99th percentile (nearest rank); NaN if none.
  std::uint64_t samples = 0;    ///< Run: samples received (accepted, late, duplicate, invalid).
  std::uint64_t accepted = 0;   ///< Run: samples accepted into a frame.
  std::uint64_t lost = 0;       ///< Run: sequence numbers never received.
  std::uint64_t late = 0;       ///< Run: samples for a frame already assembled.
  std::uint64_t duplicate = 0;  ///< Run: a second sample of one vehicle and tick.
  std::uint32_t restarts = 0;   ///< Run: times the writer's numbering started again.
};

/// Frames in the window, and of them incomplete.
struct FrameWindow {
  std::uint64_t frames = 0;
  std::uint64_t incomplete = 0;
};

/// Per-vehicle network statistics of the sample stream, over a sliding window of
/// wall-clock time (10 s by default) of sample arrivals. No DDS: times and latencies are given.
///
/// **Loss** comes from the writer's sequence numbers (SensorSample.seq, +1 per sample): a
/// sample numbered s after the highest h so far means s − h − 1 samples never arrived; they
/// are counted at the arrival of s. DDS delivers one writer's samples in order (reliable or
/// not), so a number that does not go forward is never a late fill-in: s = h is the same sample
/// again (not counted), s < h is a new numbering — a restarted agent whose writer took the
/// vehicle over, a replay started again — and so is a jump beyond kMaxGap, and the first sample
/// of a new writer (`new_writer`); a new numbering counts no loss (restarts). Samples before
/// the first one heard of a numbering (the monitor started late) and after the last one (a
/// vehicle gone silent: VehicleLiveness's communication alarm) are not loss. With a RELIABLE
/// stream a lost packet is repaired and shows as latency; loss is what the writer's history
/// (KEEP_LAST 64) no longer had to resend, i.e. what the FDI never got.
///
/// **Latency** is whatever the caller measures (the monitor: kLatencyMethod); p50 and p99 are
/// nearest-rank percentiles of the window's samples. Late and duplicate samples are the
/// FrameAssembler's verdicts, counted here per vehicle (Late(), Duplicate()).
///
/// At most kMaxWindowSamples arrivals per vehicle are kept: beyond that rate (3200/s per
/// vehicle with the 10 s window) the window is shorter.
class NetworkStats {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr Clock::duration kDefaultWindow = std::chrono::seconds(10);
  static constexpr std::size_t kMaxWindowSamples = 32768;
  /// A forward jump of the numbering larger than this is a new numbering, not loss.
  static constexpr std::uint64_t kMaxGap = 1000000;

  /// @throws std::invalid_argument if vehicles < 0 or window ≤ 0.
  explicit NetworkStats(int vehicles, Clock::duration window = kDefaultWindow);

  /// Sample number `seq` of vehicle `v` (in the roster) arrived at `now`, `latency_s` after it
  /// was written (NaN: unknown). `new_writer`: it is the first sample of a writer that took
  /// the vehicle over. Returns the sequence numbers it reveals as lost (0 for a new numbering).
  std::uint64_t Received(int v, std::uint64_t seq, double latency_s, bool new_writer,
                         Clock::time_point now);
  /// The FrameAssembler's verdict on a sample of vehicle v already Received().
  void Accepted(int v) { ++run_[Index(v)].accepted; }
  void Late(int v) { ++run_[Index(v)].late; }
  void Duplicate(int v) { ++run_[Index(v)].duplicate; }
  /// A frame was released at `now`, complete or not.
  void Frame(bool complete, Clock::time_point now);

  /// Vehicle v's figures at `now` (drops what left the window).
  LinkStats Link(int v, Clock::time_point now);
  FrameWindow Frames(Clock::time_point now);

  int vehicles() const { return static_cast<int>(run_.size()); }
  double window_s() const { return std::chrono::duration<double>(window_).count(); }

 private:
  struct Arrival {
    Clock::time_point t;
    double latency_s;
    std::uint64_t gap;  // sequence numbers skipped just before this one
  };
  struct Numbering {
    bool started = false;
    std::uint64_t highest = 0;
  };
  std::size_t Index(int v) const;
  void Expire(std::deque<Arrival>* a, Clock::time_point now) const;

  Clock::duration window_;
  std::vector<LinkStats> run_;  // run figures only
  std::vector<Numbering> numbering_;
  std::vector<std::deque<Arrival>> window_arrivals_;
  std::deque<std::pair<Clock::time_point, bool>> frames_;
  std::vector<double> scratch_;
};

/// Nearest-rank percentile p (0 < p ≤ 100) of `values` (reordered); NaN if empty.
double NearestRankPercentile(std::vector<double>* values, double p);

}  // namespace fdi::services
