#include "gap_bridge.hpp"

#include <cmath>

namespace fdi::services {

GapBridge::GapBridge(int vehicles, int max_gap_ticks)
    : max_gap_ticks_(max_gap_ticks),
      last_sample_(static_cast<std::size_t>(vehicles)),
      have_last_(static_cast<std::size_t>(vehicles), 0),
      sample_gap_(static_cast<std::size_t>(vehicles), 0),
      last_z_(static_cast<std::size_t>(vehicles > 0 ? vehicles - 1 : 0), std::nan("")),
      z_gap_(last_z_.size(), 0),
      absent_(static_cast<std::size_t>(vehicles), 0) {}

void GapBridge::Bridge(const PendingFrame& p, RoadsidePiece roadside, pipeline::MonitorFrame* f) {
  const std::size_t n = last_sample_.size();
  for (std::size_t v = 0; v < n; ++v) {
    absent_[v] = 0;
    if (p.have[v]) {
      last_sample_[v] = f->samples[v];
      have_last_[v] = 1;
      sample_gap_[v] = 0;
      continue;
    }
    ++sample_gap_[v];
    if (have_last_[v] && sample_gap_[v] <= max_gap_ticks_) {
      sim::SensorSample& s = f->samples[v];
      const std::int64_t tick = s.tick;
      const double t = s.t_s;
      s = last_sample_[v];
      s.tick = tick;
      s.t_s = t;
      s.gps_fresh = false;  // a fix is never repeated
      ++bridged_samples_;
    } else {
      absent_[v] = 1;
    }
  }
  if (roadside == RoadsidePiece::kNone) return;
  std::vector<double>& z = f->roadside_gap_m;
  for (std::size_t j = 0; j < z.size() && j < last_z_.size(); ++j) {
    const bool missing = roadside == RoadsidePiece::kScan
                             ? !p.have_scan || !std::isfinite(p.scan_gap_m[j])
                             : !p.have_truth[j] || !p.have_truth[j + 1];
    if (!missing) {
      last_z_[j] = z[j];
      z_gap_[j] = 0;
      continue;
    }
    ++z_gap_[j];
    if (std::isfinite(last_z_[j]) && z_gap_[j] <= max_gap_ticks_) {
      z[j] = last_z_[j];
    } else {
      // Beyond the bridge the spacing is absent: both vehicles beside it are.
      absent_[j] = 1;
      absent_[j + 1] = 1;
    }
  }
}

}  // namespace fdi::services
