#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fdi/io/run_csv_reader.hpp"
#include "fdi/pipeline/monitor_frame.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/sim/roadside_sensor.hpp"
#include "frame_assembler.hpp"

namespace fdi::services {

/// Where the monitor's roadside spacings z come from (DESIGN §1). In simulation either the
/// RSU's own ranging sensor is emulated from the vehicles' truth with noise
/// (sim::RoadsideSensor, the only use of truth in the monitor), or a roadside sensor publishes
/// its scan of every tick (fdi/roadside_scan, `scan`). With a recorded log (`replay`), its
/// roadside column.
class RoadsideSource {
 public:
  /// @throws fdi::InvalidArgument if the log's vehicle count differs from the scenario's, or
  ///         both `replay` and `scan` are asked for; what io::RunCsvReader throws for an
  ///         unreadable or malformed log.
  RoadsideSource(const scenario::Scenario& s, const std::optional<std::string>& replay,
                 bool scan = false);

  /// What the frames wait for beside the samples: the vehicles' truth (emulation), the scan,
  /// or nothing (replay).
  RoadsidePiece piece() const { return piece_; }
  /// z of frame `p` into frame->roadside_gap_m (n−1; NaN where a truth or a log row is missing).
  void Measure(const PendingFrame& p, pipeline::MonitorFrame* frame);

 private:
  RoadsidePiece piece_;
  std::vector<double> length_m_;
  sim::RoadsideSensor sensor_;
  std::vector<double> true_gap_m_;
  std::unique_ptr<io::RunCsvReader> replay_;
  pipeline::MonitorFrame replay_frame_;
  bool replay_has_frame_ = false;
};

}  // namespace fdi::services
