#include "fdi/services/platoon_clock.hpp"

#include <time.h>

#include <cmath>
#include <limits>

namespace fdi::services {

namespace {
std::int64_t ReadNs(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}
}  // namespace

std::int64_t PlatoonClock::SteadyNs(Steady::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

void PlatoonClock::Keep() {
  std::lock_guard<std::mutex> lock(mutex_);
  // realtime − steady read back to back (steady_clock is CLOCK_MONOTONIC here).
  const std::int64_t before = SteadyNs(Steady::now());
  const std::int64_t real = ReadNs(CLOCK_REALTIME);
  const std::int64_t after = SteadyNs(Steady::now());
  kept_base_ns_ = real - (before + (after - before) / 2);
  keeping_ = true;
  server_ = -1;
  server_stratum_ = -1;
  server_uncertainty_ns_ = 0.0;
  estimator_.Reset();
}

ClockEstimator::Outcome PlatoonClock::Add(const ClockExchange& e, int server, int server_stratum,
                                          double server_uncertainty_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (keeping_) return ClockEstimator::Outcome::kInvalid;
  if (server != server_) {
    // Another server: a fresh estimate, taken over only once it holds an exchange, so that the
    // clock, once known, never becomes unknown (the ticks read it without asking).
    ClockEstimator fresh(estimator_.options());
    const ClockEstimator::Outcome outcome = fresh.Add(e);
    if (!fresh.synced()) return outcome;
    estimator_ = std::move(fresh);
    server_ = server;
    server_stratum_ = server_stratum;
    server_uncertainty_ns_ = std::isfinite(server_uncertainty_ns) ? server_uncertainty_ns : 0.0;
    return outcome;
  }
  server_stratum_ = server_stratum;
  server_uncertainty_ns_ = std::isfinite(server_uncertainty_ns) ? server_uncertainty_ns : 0.0;
  return estimator_.Add(e);
}

bool PlatoonClock::keeper() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return keeping_;
}

bool PlatoonClock::synced() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return keeping_ || estimator_.synced();
}

int PlatoonClock::stratum() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (keeping_) return 0;
  return estimator_.synced() ? server_stratum_ + 1 : -1;
}

int PlatoonClock::server() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return keeping_ || !estimator_.synced() ? -1 : server_;
}

std::int64_t PlatoonClock::AtLocked(std::int64_t steady_ns) const {
  return keeping_ ? steady_ns + kept_base_ns_ : estimator_.ToReference(steady_ns);
}

std::int64_t PlatoonClock::At(Steady::time_point t) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return AtLocked(SteadyNs(t));
}

std::int64_t PlatoonClock::NowNs() const { return At(Steady::now()); }

std::int64_t PlatoonClock::NowMsOrRealtime() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::int64_t ns =
      keeping_ || estimator_.synced() ? AtLocked(SteadyNs(Steady::now())) : ReadNs(CLOCK_REALTIME);
  return ns / 1000000;
}

PlatoonClock::Steady::time_point PlatoonClock::ToSteady(std::int64_t platoon_ns) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::int64_t steady_ns =
      keeping_ ? platoon_ns - kept_base_ns_ : estimator_.ToLocal(platoon_ns);
  return Steady::time_point(std::chrono::nanoseconds(steady_ns));
}

double PlatoonClock::uncertainty_ns() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (keeping_) return 0.0;
  if (!estimator_.synced()) return std::numeric_limits<double>::quiet_NaN();
  return estimator_.Estimate(SteadyNs(Steady::now())).uncertainty_ns + server_uncertainty_ns_;
}

double PlatoonClock::round_trip_ns() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (keeping_ || !estimator_.synced()) return std::numeric_limits<double>::quiet_NaN();
  return estimator_.Estimate(SteadyNs(Steady::now())).round_trip_ns;
}

double PlatoonClock::drift_ppm() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (keeping_ || !estimator_.synced()) return 0.0;
  return estimator_.Estimate(SteadyNs(Steady::now())).drift_ppm;
}

double PlatoonClock::HostOffsetNs() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::int64_t before = SteadyNs(Steady::now());
  const std::int64_t real = ReadNs(CLOCK_REALTIME);
  const std::int64_t after = SteadyNs(Steady::now());
  return static_cast<double>(real - AtLocked(before + (after - before) / 2));
}

int PlatoonClock::steps() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return estimator_.steps();
}

ClockView ViewOf(const PlatoonClock& clock, std::vector<PeerClock> peers) {
  ClockView v;
  if (clock.synced()) {
    v.host_offset_ns = clock.HostOffsetNs();
    v.uncertainty_ns = clock.uncertainty_ns();
  }
  v.peers = std::move(peers);
  return v;
}

}  // namespace fdi::services
