#include "vehicle_liveness.hpp"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <string>

#include "fdi/services/steady_seconds.hpp"

namespace fdi::services {

using decision::CommunicationChange;
using decision::EventType;

VehicleLiveness::VehicleLiveness(int vehicles, const LivenessOptions& options)
    : o_(options), vehicles_(static_cast<std::size_t>(vehicles)) {}

void VehicleLiveness::Heard(int v, std::int64_t tick, Clock::time_point now,
                            std::vector<decision::FdiEvent>* changes,
                            const SampleDelivery& delivery) {
  Vehicle& x = vehicles_[static_cast<std::size_t>(v)];
  if (x.stale && !x.heard) {
    // Lost at the startup grace, never heard before: no silence of its own to explain.
    x.stale = false;
    changes->push_back(CommunicationChange(
        0.0, EventType::kCommunicationRestored, v,
        fmt::format("vehicle {} is heard from at last, at tick {} (not heard within the startup "
                    "grace of {} s)",
                    v, tick, o_.startup_grace_s)));
  } else if (x.stale) {
    ReturnEvidence e;
    static_cast<SampleDelivery&>(e) = delivery;
    e.last_tick = x.last_tick;
    e.tick = tick;
    e.silent_s = std::chrono::duration<double>(now - x.last_heard).count();
    // An agent writes a tick up to its neighbour wait (0.1 s) after it is due: half the
    // silence timeout is well above that and well below a silence.
    const SilenceCause cause = ClassifySilence(e, 0.5 * o_.silence_timeout_s);
    ++silences_[static_cast<std::size_t>(cause)];
    x.stale = false;
    changes->push_back(CommunicationChange(
        0.0, EventType::kCommunicationRestored, v,
        fmt::format("vehicle {} is heard from again at tick {} after {:.3f} s silent (last heard: "
                    "tick {}): {}",
                    v, tick, e.silent_s, e.last_tick, DescribeSilence(cause, e))));
  }
  x.last_heard = now;
  x.heard = true;
  x.last_tick = std::max(x.last_tick, tick);
  max_tick_seen_ = std::max(max_tick_seen_, tick);
  if (!traffic_) {
    traffic_ = true;
    first_traffic_ = now;
  }
  // The owner talks while another writer claims the vehicle: two writers at once.
  if (x.foreign_pending && !x.duplicate) RaiseDuplicate(v, changes);
}

void VehicleLiveness::RaiseDuplicate(int v, std::vector<decision::FdiEvent>* changes) {
  Vehicle& x = vehicles_[static_cast<std::size_t>(v)];
  x.duplicate = true;
  x.foreign_pending = false;
  changes->push_back(CommunicationChange(0.0, EventType::kDuplicateSource, v,
                                         "two writers claim vehicle " + std::to_string(v)));
}

bool VehicleLiveness::ForeignWriter(int v, Clock::time_point now) {
  Vehicle& x = vehicles_[static_cast<std::size_t>(v)];
  // While the owner is silent (communication lost: its agent died, and the restarted one speaks
  // before the old writer's liveliness lease ran out) two writers do not claim the vehicle at
  // once: the new one's samples wait for the release, without an alarm.
  if (x.stale) return false;
  x.foreign_last = now;
  if (x.duplicate || x.foreign_pending) return false;
  // Not yet two writers at once: an agent restarted within the silence timeout speaks before
  // its old writer is called silent. The alarm is raised when the owner is heard after this
  // (Heard); if the owner stays silent, it is lost instead.
  x.foreign_pending = true;
  return true;
}

bool VehicleLiveness::UnknownVehicle(std::int64_t id, std::vector<decision::FdiEvent>* changes) {
  if (unknown_ids_.empty()) {
    changes->push_back(CommunicationChange(
        0.0, EventType::kUnknownVehicle, -1,
        "samples of vehicle id " + std::to_string(id) + " which is not in the roster"));
  }
  return unknown_ids_.insert(id).second;
}

void VehicleLiveness::MeasureTickRate(Clock::time_point now) {
  if (rate_tick_ < 0) {
    rate_tick_ = max_tick_seen_;
    rate_time_ = now;
  } else if (now - rate_time_ >= std::chrono::seconds(1)) {
    const double dt = std::chrono::duration<double>(now - rate_time_).count();
    const double rate = static_cast<double>(max_tick_seen_ - rate_tick_) / dt;
    tick_rate_ = tick_rate_ > 0.0 ? 0.5 * (tick_rate_ + rate) : rate;
    rate_tick_ = max_tick_seen_;
    rate_time_ = now;
  }
}

std::optional<VehicleLiveness::Clock::time_point> VehicleLiveness::NextDeadline(
    Clock::time_point now) const {
  if (!traffic_) return std::nullopt;
  const auto timeout = SteadySeconds(o_.silence_timeout_s);
  std::optional<Clock::time_point> next;
  const auto consider = [&](Clock::time_point t) {
    if (t > now && (!next || t < *next)) next = t;
  };
  for (const Vehicle& x : vehicles_) {
    if (x.foreign_pending || x.duplicate)
      consider(x.foreign_last + SteadySeconds(o_.duplicate_clear_s));
    if (x.stale) continue;
    if (x.heard) {
      // Past the timeout, a vehicle is lost once the others go on (a piece wakes the monitor)
      // or at 4 × the timeout at the latest (Check).
      consider(x.last_heard + timeout);
      consider(x.last_heard + 4 * timeout);
    } else {
      consider(first_traffic_ + SteadySeconds(o_.startup_grace_s));
    }
  }
  return next;
}

void VehicleLiveness::Check(Clock::time_point now, std::vector<decision::FdiEvent>* changes) {
  if (!traffic_) return;
  MeasureTickRate(now);
  const auto timeout = SteadySeconds(o_.silence_timeout_s);
  // The ticks the others must have gone on by while a vehicle was silent: a good part of what
  // the timeout allows at the measured pace.
  const auto progressed =
      std::max<std::int64_t>(2, static_cast<std::int64_t>(0.5 * tick_rate_ * o_.silence_timeout_s));
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    Vehicle& x = vehicles_[i];
    const int v = static_cast<int>(i);
    if (x.foreign_pending && now - x.foreign_last > SteadySeconds(o_.duplicate_clear_s)) {
      x.foreign_pending = false;  // the other writer stopped before the owner was heard again
    }
    if (x.duplicate && now - x.foreign_last > SteadySeconds(o_.duplicate_clear_s)) {
      x.duplicate = false;
      changes->push_back(
          CommunicationChange(0.0, EventType::kDuplicateSourceCleared, v,
                              "only one writer claims vehicle " + std::to_string(v) + " again"));
    }
    if (x.stale) continue;
    bool lost = false;
    if (x.heard) {
      const auto silent = now - x.last_heard;
      lost =
          silent > timeout && (max_tick_seen_ - x.last_tick >= progressed || silent > 4 * timeout);
    } else {
      lost = now - first_traffic_ > SteadySeconds(o_.startup_grace_s);
    }
    if (!lost) continue;
    x.stale = true;
    // Another writer that spoke while the owner fell silent is its restarted agent, not a
    // second one talking at once: once it owns the vehicle, its samples are no duplicate.
    x.foreign_pending = false;
    changes->push_back(
        CommunicationChange(0.0, EventType::kCommunicationLost, v,
                            x.heard ? "vehicle " + std::to_string(v) + " went silent after tick " +
                                          std::to_string(x.last_tick)
                                    : "vehicle " + std::to_string(v) + " was never heard from"));
  }
}

}  // namespace fdi::services
