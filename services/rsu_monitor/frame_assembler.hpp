#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fdi/decision/sliding_max.hpp"
#include "fdi/pipeline/monitor_frame.hpp"
#include "fdi/sim/sensor_sample.hpp"

namespace fdi::services {

/// What a frame's roadside spacings z are made of, and so what the assembler waits for beside
/// the samples: nothing (a replayed log holds them), every vehicle's truth (the roadside sensor
/// emulated in the monitor), or the tick's one fdi/roadside_scan (a roadside sensor publishing
/// on its own, as a real RSU's radar: one message per tick instead of n).
enum class RoadsidePiece { kNone, kVehicleTruth, kScan };

/// The pieces of one tick's frame gathered so far.
struct PendingFrame {
  std::int64_t tick = 0;
  std::chrono::steady_clock::time_point first_arrival{};
  std::vector<sim::SensorSample> samples;  ///< n; meaningful where `have`.
  std::vector<char> have;
  std::vector<double> position_m;  ///< n; simulation truth, meaningful where `have_truth`.
  std::vector<char> have_truth;
  std::vector<double> scan_gap_m;  ///< n−1; the roadside scan's z, meaningful if `have_scan`.
  bool have_scan = false;
  std::int64_t newest_stamp_ns = 0;  ///< Publication stamp of the newest sample.
  /// A tick of which no piece of any vehicle arrived (FrameAssembler fills the gap with it).
  bool nothing_arrived = false;

  /// The vehicles whose sample is missing, " 1 3" (for logs).
  std::string MissingList() const;
};

/// Assembles one frame per tick from the vehicles' samples and its roadside piece
/// (RoadsidePiece) with a bounded wait (DESIGN §1): the oldest pending tick is released once every
/// expected vehicle's pieces are there, or the frame wait after its first piece arrived, whichever
/// comes first. A missing piece is not waited for once a newer piece of the same vehicle and kind
/// has come: DDS delivers one writer's samples in order (RELIABLE: a gap is repaired or given up
/// before a newer sample is delivered; BEST_EFFORT: an older one is dropped), so the older one
/// will never come. Ticks are released in order; a sample for a tick already released is late, a
/// second sample of one vehicle and tick a duplicate (both refused and counted by the caller). No
/// DDS: time is given.
///
/// A tick of which no piece at all arrived between two released ones (every vehicle's sample
/// and truth lost, or a stall longer than the readers' history) is still a tick: it is
/// released as a frame of missing pieces (nothing_arrived) just before the next tick that did
/// get pieces, once that one is ready, so that the FDI steps once per tick (its discrete-time
/// filters assume it) and the gap shows as missing data rather than silently (a
/// monitor once skipped 336 ticks, 3.4 s, with no alarm). At most kMaxFilledTicks in a row;
/// a longer gap is left out (the FDI's state jumps).
///
/// The frame wait adapts to the network: it is 1.5 × the largest lag seen over the
/// last `kLagWindow` samples — a sample's lag is how long after the first piece of its frame it
/// arrived, late ones included — within [frame_wait, max_frame_wait]. A network that delays and
/// reorders (repairs of a reliable stream arrive a round trip after the gap) thus gets frames
/// complete rather than every sample of a vehicle late; frame_wait() says what it is now.
class FrameAssembler {
 public:
  using Clock = std::chrono::steady_clock;
  enum class Added { kAccepted, kLate, kDuplicate };

  /// Samples over which the largest lag is taken.
  static constexpr int kLagWindow = 3000;
  /// The longest gap of ticks without any piece that is filled with missing frames.
  static constexpr std::int64_t kMaxFilledTicks = 10000;

  /// @param roadside what the frames wait for beside the samples.
  /// @param frame_wait the least wait; @param max_frame_wait the most (default: frame_wait, no
  ///        adaptation).
  FrameAssembler(int vehicles, RoadsidePiece roadside, Clock::duration frame_wait,
                 Clock::duration max_frame_wait = Clock::duration::zero());

  /// A sample `s` (s.vehicle in the roster, s.tick) published at `stamp_ns`.
  Added AddSample(const sim::SensorSample& s, std::int64_t stamp_ns, Clock::time_point now);
  /// A vehicle's true position at `tick`; false (ignored) if that tick was released.
  bool AddTruth(int vehicle, std::int64_t tick, double position_m, Clock::time_point now);
  /// The roadside scan of `tick` (n−1 spacings); false (ignored) if that tick was released or
  /// its scan is there already.
  bool AddScan(std::int64_t tick, const std::vector<double>& gap_m, Clock::time_point now);

  /// Releases the oldest pending frame into `*out` if it is ready at `now`. A vehicle for
  /// which `not_expected(v)` holds (a silent one) is not waited for.
  bool PopReady(Clock::time_point now, const std::function<bool(int)>& not_expected,
                PendingFrame* out);

  /// When the oldest pending frame is released whatever else arrives (its first piece's
  /// arrival + the frame wait); none while nothing is pending. The monitor sleeps until then
  /// unless a piece wakes it (no polling).
  std::optional<Clock::time_point> NextDeadline() const;

  /// The newest tick released (−1 before any).
  std::int64_t last_released() const { return last_released_; }
  /// Frames released with nothing in them (gaps filled), and ticks left out (gaps too long).
  std::uint64_t filled_ticks() const { return filled_ticks_; }
  std::uint64_t skipped_ticks() const { return skipped_ticks_; }
  /// The frame wait now.
  Clock::duration frame_wait() const { return wait_; }
  RoadsidePiece roadside() const { return roadside_; }

 private:
  PendingFrame& PendingFor(std::int64_t tick, Clock::time_point now);
  /// Makes `*p` the frame of `tick` with every piece missing.
  void StartFrame(std::int64_t tick, Clock::time_point first_arrival, PendingFrame* p) const;
  /// Vehicle v's pieces of `p` are there or will never come (a newer one came).
  bool Settled(const PendingFrame& p, std::size_t v) const;
  /// The scan of `p` is there, will never come, or is not waited for.
  bool ScanSettled(const PendingFrame& p) const;
  /// A piece of tick `tick` arrived `lag` after the first piece of its frame.
  void RecordLag(Clock::duration lag);

  int n_;
  RoadsidePiece roadside_;
  Clock::duration min_wait_, max_wait_, wait_;
  std::map<std::int64_t, PendingFrame> pending_;
  std::int64_t last_released_ = -1;
  // The newest tick of each vehicle's sample and truth seen (−1: none).
  std::vector<std::int64_t> newest_sample_, newest_truth_;
  std::int64_t newest_scan_ = -1;
  // First arrival of the recently released ticks (for the lag of a late sample), oldest first.
  std::deque<std::pair<std::int64_t, Clock::time_point>> released_;
  decision::SlidingMax lag_s_{kLagWindow};
  std::uint64_t filled_ticks_ = 0, skipped_ticks_ = 0;
};

/// The pipeline's frame of a released tick: each vehicle's sample (every reading NaN where it
/// is missing), stamped with the tick and t = tick·T; the roadside spacings are the caller's.
/// Returns whether every sample was there.
bool FillSamples(const PendingFrame& p, double period_s, pipeline::MonitorFrame* frame);

}  // namespace fdi::services
