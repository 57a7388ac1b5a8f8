#pragma once

#include <cstdint>
#include <vector>

#include "fdi/pipeline/monitor_frame.hpp"
#include "fdi/sim/sensor_sample.hpp"
#include "frame_assembler.hpp"

namespace fdi::services {

/// Bridges short network gaps (a missing or late sample is a gap, never data, and
/// one missing vehicle must not throw the whole frame away). A vehicle whose sample is missing
/// from a released frame gets its last received sample again (its GPS fix not repeated), and a
/// roadside spacing that is missing because a vehicle's truth or the roadside scan is gets its
/// last value — for at most `max_gap_ticks` frames in a row. A longer gap is left missing: NaN
/// readings, which the pipeline refuses as a dropout, and the alarms beside the vehicle are
/// suppressed (absent()).
///
/// Why a hold of 0.2 s (the monitor's default) is harmless: the stuck check needs 50 identical
/// readings (0.5 s), and every component and system residual is low-pass filtered over
/// ≥ 0.5 s, so a held reading neither looks stuck nor moves a filtered residual by more than a
/// fraction of the reading's change over the gap (tests/rsu_monitor/gap_bridge_test.cpp;
/// the lab tests under loss show it end to end).
class GapBridge {
 public:
  GapBridge(int vehicles, int max_gap_ticks);

  /// Fills the gaps of frame `f` (samples and roadside spacings already filled from `p`).
  /// @param roadside where the spacings come from: a missing truth or scan is a gap; replayed
  ///        spacings (kNone) are data and never bridged.
  void Bridge(const PendingFrame& p, RoadsidePiece roadside, pipeline::MonitorFrame* f);

  /// Vehicle v's data is absent from the last bridged frame (missing beyond the bridge).
  bool absent(int v) const { return absent_[static_cast<std::size_t>(v)] != 0; }
  std::uint64_t bridged_samples() const { return bridged_samples_; }
  int max_gap_ticks() const { return max_gap_ticks_; }

 private:
  int max_gap_ticks_;
  std::vector<sim::SensorSample> last_sample_;
  std::vector<char> have_last_;
  std::vector<int> sample_gap_;  // consecutive frames without the vehicle's sample
  std::vector<double> last_z_;
  std::vector<int> z_gap_;
  std::vector<char> absent_;
  std::uint64_t bridged_samples_ = 0;
};

}  // namespace fdi::services
