#include "network_stats.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fdi::services {

double NearestRankPercentile(std::vector<double>* values, double p) {
  if (values->empty()) return std::nan("");
  // Nearest rank: the smallest value with at least p % of the values at or below it.
  const auto n = values->size();
  auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(n)));
  rank = std::clamp<std::size_t>(rank, 1, n);
  auto it = values->begin() + static_cast<std::ptrdiff_t>(rank - 1);
  std::nth_element(values->begin(), it, values->end());
  return *it;
}

NetworkStats::NetworkStats(int vehicles, Clock::duration window) : window_(window) {
  if (vehicles < 0) throw std::invalid_argument("NetworkStats: vehicles must be ≥ 0");
  if (window <= Clock::duration::zero()) {
    throw std::invalid_argument("NetworkStats: the window must be > 0");
  }
  const auto n = static_cast<std::size_t>(vehicles);
  run_.assign(n, LinkStats());
  numbering_.assign(n, Numbering());
  window_arrivals_.resize(n);
}

std::size_t NetworkStats::Index(int v) const {
  if (v < 0 || v >= vehicles()) {
    throw std::out_of_range("NetworkStats: vehicle " + std::to_string(v) +
                            " not in the roster of " + std::to_string(vehicles()));
  }
  return static_cast<std::size_t>(v);
}

std::uint64_t NetworkStats::Received(int v, std::uint64_t seq, double latency_s, bool new_writer,
                                     Clock::time_point now) {
  const std::size_t i = Index(v);
  Numbering& num = numbering_[i];
  LinkStats& run = run_[i];
  ++run.samples;
  std::uint64_t gap = 0;
  if (!num.started || new_writer) {
    // The first sample heard of a numbering: what came before is not known.
    if (num.started) ++run.restarts;
    num.started = true;
    num.highest = seq;
  } else if (seq > num.highest && seq - num.highest - 1 <= kMaxGap) {
    gap = seq - num.highest - 1;
    num.highest = seq;
  } else if (seq != num.highest) {
    // Backwards (in-order delivery: a new numbering) or an impossible jump.
    ++run.restarts;
    num.highest = seq;
  }
  run.lost += gap;
  std::deque<Arrival>& a = window_arrivals_[i];
  a.push_back({now, latency_s, gap});
  if (a.size() > kMaxWindowSamples) a.pop_front();
  return gap;
}

void NetworkStats::Frame(bool complete, Clock::time_point now) {
  frames_.emplace_back(now, complete);
  while (!frames_.empty() && frames_.front().first <= now - window_) frames_.pop_front();
}

void NetworkStats::Expire(std::deque<Arrival>* a, Clock::time_point now) const {
  while (!a->empty() && a->front().t <= now - window_) a->pop_front();
}

LinkStats NetworkStats::Link(int v, Clock::time_point now) {
  const std::size_t i = Index(v);
  std::deque<Arrival>& a = window_arrivals_[i];
  Expire(&a, now);
  LinkStats s = run_[i];
  scratch_.clear();
  for (const Arrival& x : a) {
    ++s.window_samples;
    s.window_lost += x.gap;
    if (std::isfinite(x.latency_s)) scratch_.push_back(1e3 * x.latency_s);
  }
  const std::uint64_t expected = s.window_samples + s.window_lost;
  s.loss_pct = expected > 0
                   ? 100.0 * static_cast<double>(s.window_lost) / static_cast<double>(expected)
                   : std::nan("");
  s.latency_p50_ms = NearestRankPercentile(&scratch_, 50.0);
  s.latency_p99_ms = NearestRankPercentile(&scratch_, 99.0);
  return s;
}

FrameWindow NetworkStats::Frames(Clock::time_point now) {
  while (!frames_.empty() && frames_.front().first <= now - window_) frames_.pop_front();
  FrameWindow w;
  for (const auto& f : frames_) {
    ++w.frames;
    if (!f.second) ++w.incomplete;
  }
  return w;
}

}  // namespace fdi::services
