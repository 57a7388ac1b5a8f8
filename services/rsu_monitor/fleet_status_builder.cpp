#include "fleet_status_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "fdi/residual/component_table.hpp"

namespace fdi::services {

FleetStatusBuilder::FleetStatusBuilder(int platoon, const pipeline::FdiPipeline& pipeline,
                                       const std::string& monitor_run, std::int64_t started_unix_ms)
    : pipeline_(pipeline) {
  status_.platoon_id(static_cast<std::uint32_t>(platoon));
  status_.monitor_run(monitor_run);
  status_.monitor_started_unix_ms(started_unix_ms);
  status_.spacing_band_m(pipeline::kSpacingPlotBand_m);
  status_.residual_name(pipeline.channel_name());
  status_.latency_method(kLatencyMethod);
  for (const residual::ComponentResidualInfo& r : residual::kComponentResidualTable) {
    status_.component_residual_name().emplace_back(r.name);
    status_.component_residual_label().emplace_back(r.label);
  }
  status_.vehicles().resize(static_cast<std::size_t>(pipeline.vehicles()));
  for (std::size_t i = 0; i < status_.vehicles().size(); ++i) {
    status_.vehicles()[i].vehicle_id(static_cast<std::uint32_t>(i));
  }
  SetClocks(ClockView());
}

void FleetStatusBuilder::SetClocks(const ClockView& clocks) {
  constexpr double kMs = 1e-6;
  status_.monitor_clock_offset_ms(kMs * clocks.host_offset_ns);
  status_.monitor_clock_uncertainty_ms(kMs * clocks.uncertainty_ns);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (msg::VehicleStatus& x : status_.vehicles()) {
    x.host_clock_offset_ms(nan);
    x.clock_uncertainty_ms(nan);
    x.clock_round_trip_ms(nan);
    x.clock_stratum(-1);
  }
  for (const PeerClock& p : clocks.peers) {
    if (p.vehicle < 0 || p.vehicle >= static_cast<int>(status_.vehicles().size())) continue;
    msg::VehicleStatus& x = status_.vehicles()[static_cast<std::size_t>(p.vehicle)];
    x.host_clock_offset_ms(kMs * p.host_offset_ns);
    x.clock_uncertainty_ms(kMs * p.uncertainty_ns);
    x.clock_round_trip_ms(kMs * p.round_trip_ns);
    x.clock_stratum(p.stratum);
  }
}

msg::FleetStatus& FleetStatusBuilder::Build(std::int64_t tick,
                                            const std::function<bool(int)>& stale,
                                            const MonitorCounters& c,
                                            const std::vector<LinkStats>& links,
                                            const FrameWindow& frames, double window_s) {
  const pipeline::PipelineSnapshot& s = pipeline_.snapshot();
  status_.tick(tick);
  status_.t_s(s.t_s);
  status_.first_frame_t_s(s.first_t_s);
  status_.warmed_up(s.warm);
  status_.desired_spacing_m(s.desired_gap_m);
  auto copy = [](const Eigen::VectorXd& v, std::vector<double>* out) {
    out->assign(v.data(), v.data() + v.size());
  };
  copy(s.spacing_m, &status_.spacing_m());
  copy(s.residual, &status_.residual());
  copy(s.threshold, &status_.threshold());
  for (std::size_t i = 0; i < status_.vehicles().size(); ++i) {
    msg::VehicleStatus& x = status_.vehicles()[i];
    double worst = 0.0;
    x.component_ratio().clear();
    if (i < s.component_ratio.size()) {
      for (double r : s.component_ratio[i]) {
        x.component_ratio().push_back(r);
        if (std::isfinite(r)) worst = std::max(worst, r);
      }
    }
    const bool flagged = i < s.component_flags.size() && s.component_flags[i] != 0;
    x.state(stale(static_cast<int>(i)) ? msg::VEHICLE_STALE
            : flagged                  ? msg::VEHICLE_ERROR
            : worst > kWarnRatio       ? msg::VEHICLE_WARN
                                       : msg::VEHICLE_OK);
    const LinkStats l = i < links.size() ? links[i] : LinkStats();
    x.loss_pct(l.loss_pct);
    x.latency_p50_ms(l.latency_p50_ms);
    x.latency_p99_ms(l.latency_p99_ms);
    x.samples_received(l.samples);
    x.samples_lost(l.lost);
    x.late_samples(l.late);
    x.duplicate_samples(l.duplicate);
    x.seq_restarts(l.restarts);
  }
  status_.frames(c.frames);
  status_.incomplete_frames(c.incomplete_frames);
  status_.late_samples(c.late);
  status_.duplicate_samples(c.duplicate);
  status_.unknown_samples(c.unknown);
  status_.foreign_writer_samples(c.foreign_writer);
  status_.invalid_samples(c.invalid);
  status_.network_window_s(window_s);
  status_.window_frames(frames.frames);
  status_.window_incomplete_frames(frames.incomplete);
  status_.bridged_samples(c.bridged_samples);
  return status_;
}

}  // namespace fdi::services
