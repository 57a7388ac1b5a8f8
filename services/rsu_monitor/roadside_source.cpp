#include "roadside_source.hpp"

#include <cmath>

#include "fdi/common/error.hpp"

namespace fdi::services {

RoadsideSource::RoadsideSource(const scenario::Scenario& s,
                               const std::optional<std::string>& replay, bool scan)
    : piece_(replay ? RoadsidePiece::kNone
                    : (scan ? RoadsidePiece::kScan : RoadsidePiece::kVehicleTruth)),
      length_m_(s.sim.platoon.length_m),
      sensor_(s.sim.seed, s.sim.platoon.vehicles() - 1, s.sim.noise.roadside_m),
      true_gap_m_(static_cast<std::size_t>(s.sim.platoon.vehicles() - 1)) {
  if (replay && scan) {
    throw InvalidArgument("a replayed log holds its roadside spacings: no roadside scan with it");
  }
  if (!replay) return;
  replay_ = std::make_unique<io::RunCsvReader>(*replay);
  replay_has_frame_ = replay_->Next(&replay_frame_);
  const int n = s.sim.platoon.vehicles();
  if (replay_has_frame_ && replay_->vehicles() != n) {
    throw InvalidArgument(*replay + " has " + std::to_string(replay_->vehicles()) +
                          " vehicles, the scenario " + std::to_string(n));
  }
}

void RoadsideSource::Measure(const PendingFrame& p, pipeline::MonitorFrame* frame) {
  std::vector<double>& z = frame->roadside_gap_m;
  z.resize(true_gap_m_.size());
  if (replay_) {
    while (replay_has_frame_ && replay_frame_.tick < p.tick) {
      replay_has_frame_ = replay_->Next(&replay_frame_);
    }
    const bool row = replay_has_frame_ && replay_frame_.tick == p.tick;
    for (std::size_t j = 0; j < z.size(); ++j) {
      z[j] = row ? replay_frame_.roadside_gap_m[j] : std::nan("");
    }
    return;
  }
  if (piece_ == RoadsidePiece::kScan) {
    for (std::size_t j = 0; j < z.size(); ++j) z[j] = p.have_scan ? p.scan_gap_m[j] : std::nan("");
    return;
  }
  // d_j = P_j − P_{j+1} − L_{j+1}; NaN where a vehicle's truth is missing.
  for (std::size_t j = 0; j < true_gap_m_.size(); ++j) {
    true_gap_m_[j] = p.have_truth[j] && p.have_truth[j + 1]
                         ? p.position_m[j] - p.position_m[j + 1] - length_m_[j + 1]
                         : std::nan("");
  }
  sensor_.Measure(true_gap_m_, &z);
}

}  // namespace fdi::services
