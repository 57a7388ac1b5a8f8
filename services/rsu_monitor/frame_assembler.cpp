#include "frame_assembler.hpp"

#include <algorithm>
#include <cmath>

namespace fdi::services {

std::string PendingFrame::MissingList() const {
  std::string missing;
  for (std::size_t v = 0; v < have.size(); ++v) {
    if (!have[v]) missing += " " + std::to_string(v);
  }
  return missing;
}

namespace {
// Released ticks remembered for the lag of late samples.
constexpr std::size_t kReleasedKept = 4096;
}  // namespace

FrameAssembler::FrameAssembler(int vehicles, RoadsidePiece roadside, Clock::duration frame_wait,
                               Clock::duration max_frame_wait)
    : n_(vehicles),
      roadside_(roadside),
      min_wait_(frame_wait),
      max_wait_(std::max(frame_wait, max_frame_wait)),
      wait_(frame_wait),
      newest_sample_(static_cast<std::size_t>(vehicles), -1),
      newest_truth_(static_cast<std::size_t>(vehicles), -1) {}

bool FrameAssembler::Settled(const PendingFrame& p, std::size_t v) const {
  const bool sample = p.have[v] || newest_sample_[v] > p.tick;
  const bool truth =
      roadside_ != RoadsidePiece::kVehicleTruth || p.have_truth[v] || newest_truth_[v] > p.tick;
  return sample && truth;
}

bool FrameAssembler::ScanSettled(const PendingFrame& p) const {
  return roadside_ != RoadsidePiece::kScan || p.have_scan || newest_scan_ > p.tick;
}

void FrameAssembler::RecordLag(Clock::duration lag) {
  const double worst = lag_s_.Push(std::chrono::duration<double>(lag).count());
  const auto wanted =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.5 * worst));
  wait_ = std::clamp(wanted, min_wait_, max_wait_);
}

void FrameAssembler::StartFrame(std::int64_t tick, Clock::time_point first_arrival,
                                PendingFrame* p) const {
  const auto n = static_cast<std::size_t>(n_);
  p->tick = tick;
  p->first_arrival = first_arrival;
  p->samples.assign(n, sim::SensorSample{});
  p->have.assign(n, 0);
  p->position_m.assign(n, std::nan(""));
  p->have_truth.assign(n, 0);
  p->scan_gap_m.assign(n > 0 ? n - 1 : 0, std::nan(""));
  p->have_scan = false;
  p->newest_stamp_ns = 0;
  p->nothing_arrived = false;
}

PendingFrame& FrameAssembler::PendingFor(std::int64_t tick, Clock::time_point now) {
  auto [it, inserted] = pending_.try_emplace(tick);
  if (inserted) StartFrame(tick, now, &it->second);
  return it->second;
}

FrameAssembler::Added FrameAssembler::AddSample(const sim::SensorSample& s, std::int64_t stamp_ns,
                                                Clock::time_point now) {
  if (s.tick <= last_released_) {
    // How late: from the first piece of its (released) frame.
    const auto it = std::lower_bound(released_.begin(), released_.end(), s.tick,
                                     [](const std::pair<std::int64_t, Clock::time_point>& r,
                                        std::int64_t t) { return r.first < t; });
    if (it != released_.end() && it->first == s.tick) RecordLag(now - it->second);
    return Added::kLate;
  }
  PendingFrame& p = PendingFor(s.tick, now);
  RecordLag(now - p.first_arrival);
  const auto v = static_cast<std::size_t>(s.vehicle);
  newest_sample_[v] = std::max(newest_sample_[v], s.tick);
  if (p.have[v]) return Added::kDuplicate;
  p.have[v] = 1;
  p.samples[v] = s;
  p.newest_stamp_ns = std::max(p.newest_stamp_ns, stamp_ns);
  return Added::kAccepted;
}

bool FrameAssembler::AddTruth(int vehicle, std::int64_t tick, double position_m,
                              Clock::time_point now) {
  if (tick <= last_released_) return false;
  PendingFrame& p = PendingFor(tick, now);
  newest_truth_[static_cast<std::size_t>(vehicle)] =
      std::max(newest_truth_[static_cast<std::size_t>(vehicle)], tick);
  p.position_m[static_cast<std::size_t>(vehicle)] = position_m;
  p.have_truth[static_cast<std::size_t>(vehicle)] = 1;
  return true;
}

bool FrameAssembler::AddScan(std::int64_t tick, const std::vector<double>& gap_m,
                             Clock::time_point now) {
  if (tick <= last_released_) return false;
  PendingFrame& p = PendingFor(tick, now);
  newest_scan_ = std::max(newest_scan_, tick);
  if (p.have_scan) return false;
  p.scan_gap_m = gap_m;
  p.have_scan = true;
  return true;
}

std::optional<FrameAssembler::Clock::time_point> FrameAssembler::NextDeadline() const {
  if (pending_.empty()) return std::nullopt;
  return pending_.begin()->second.first_arrival + wait_;
}

bool FrameAssembler::PopReady(Clock::time_point now, const std::function<bool(int)>& not_expected,
                              PendingFrame* out) {
  if (pending_.empty()) return false;
  auto it = pending_.begin();
  const PendingFrame& p = it->second;
  bool settled = ScanSettled(p);  // every expected piece there, or never to come
  for (int v = 0; v < n_ && settled; ++v) {
    if (not_expected && not_expected(v)) continue;
    settled = Settled(p, static_cast<std::size_t>(v));
  }
  if (!settled && now - p.first_arrival < wait_) return false;
  const std::int64_t gap = last_released_ >= 0 ? it->first - last_released_ - 1 : 0;
  if (gap > 0 && gap <= kMaxFilledTicks) {
    // A tick between the last released and this one got no piece at all: released first,
    // empty (every piece missing), as the tick it is.
    StartFrame(last_released_ + 1, p.first_arrival, out);
    out->nothing_arrived = true;
    last_released_ = out->tick;
    ++filled_ticks_;
    return true;
  }
  if (gap > kMaxFilledTicks) skipped_ticks_ += static_cast<std::uint64_t>(gap);
  released_.emplace_back(it->first, p.first_arrival);
  if (released_.size() > kReleasedKept) released_.pop_front();
  *out = std::move(it->second);
  last_released_ = it->first;
  pending_.erase(it);
  return true;
}

bool FillSamples(const PendingFrame& p, double period_s, pipeline::MonitorFrame* frame) {
  const double t = static_cast<double>(p.tick) * period_s;
  const std::size_t n = p.samples.size();
  frame->tick = p.tick;
  frame->t_s = t;
  frame->samples.resize(n);
  bool complete = true;
  for (std::size_t v = 0; v < n; ++v) {
    sim::SensorSample& s = frame->samples[v];
    if (p.have[v]) {
      s = p.samples[v];
    } else {
      s = sim::SensorSample{};  // every reading NaN
      complete = false;
    }
    s.vehicle = static_cast<int>(v);
    s.tick = p.tick;
    s.t_s = t;
  }
  return complete;
}

}  // namespace fdi::services
