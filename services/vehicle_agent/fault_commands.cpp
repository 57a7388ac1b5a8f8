#include "fault_commands.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <string>

#include "fdi/common/error.hpp"
#include "fdi/services/fault_decoder.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {

void FaultTarget::Apply(const FaultAction& a) const {
  if (simulated != nullptr) {
    services::Apply(a, simulated);
  } else {
    services::Apply(a, replayed);
  }
}

FaultCommands::FaultCommands(int platoon, int vehicle, int vehicles)
    : platoon_(platoon), vehicle_(vehicle), vehicles_(vehicles) {}

bool FaultCommands::Take(const msg::FaultCommand& c, std::int64_t tick, double t_s,
                         const FaultTarget& target) {
  if (static_cast<int>(c.platoon_id()) != platoon_ ||
      static_cast<int>(c.vehicle_id()) != vehicle_) {
    return false;
  }
  if (log_.full()) {
    spdlog::warn(
        "fault command refused: the platoon has had {} run-time fault commands, the most its "
        "fault log keeps for an agent that restarts",
        FaultLog::kCapacity);
    return false;
  }
  const DecodedFault decoded = DecodeFault(FieldsOf(c), vehicle_, t_s);
  if (!decoded) {
    spdlog::warn("fault command refused: {}", decoded.error);
    return false;
  }
  const FaultAction& action = *decoded.action;
  const bool replayed = target.simulated == nullptr;
  if (!action.clear && replayed &&
      (action.fault.component == sim::Component::kGps ||
       action.fault.component == sim::Component::kActuator)) {
    spdlog::warn(
        "fault command refused: a replayed vehicle takes no {} fault (its recorded readings have "
        "no GPS fix or actuator to falsify)",
        sim::ComponentName(action.fault.component));
    return false;
  }
  try {
    target.Apply(action);
  } catch (const InvalidArgument& e) {
    spdlog::warn("fault command refused: {}", e.what());
    return false;
  }
  if (action.clear) {
    spdlog::info("fault command: cleared the {}faults of {}", replayed ? "run-time " : "",
                 action.component ? std::string(sim::ComponentName(*action.component))
                                  : std::string("every component"));
  } else {
    spdlog::info("fault command: {}", sim::Describe(action.fault));
  }
  // Logged (and announced by the caller): an agent restarted later replays it at this tick.
  log_.Add(LoggedFault{vehicle_, log_.NextIndex(vehicle_), tick, action});
  return true;
}

bool FaultCommands::Merge(const msg::PlatoonStart& m) {
  // A flood of bad announcements is said a few times, not once each.
  const auto warn = [&](const std::string& line) {
    if (++merge_warnings_ <= 5) spdlog::warn("{}", line);
  };
  std::vector<std::string> problems;
  bool learned = false, own = false;
  for (const LoggedFault& e : FromMessage(m, vehicles_, &problems)) {
    switch (log_.Add(e)) {
      case FaultLog::Merge::kAdded:
        learned = true;
        if (e.vehicle == vehicle_) {
          own_past_.push_back(e);
          own = true;
        }
        break;
      case FaultLog::Merge::kKnown:
        break;
      case FaultLog::Merge::kConflict:
        warn(
            fmt::format("vehicle {} announces '{}' as vehicle {}'s run-time fault {}, unlike the "
                        "one known: ignored",
                        m.vehicle_id(), Describe(e), e.vehicle, e.index));
        break;
      case FaultLog::Merge::kFull:
        warn(fmt::format("the platoon's fault log holds {} entries already: '{}' not kept",
                         FaultLog::kCapacity, Describe(e)));
        break;
    }
  }
  for (const std::string& p : problems) {
    warn(fmt::format("vehicle {} announces {}: left out", m.vehicle_id(), p));
  }
  if (own) {
    std::stable_sort(own_past_.begin(), own_past_.end(),
                     [](const LoggedFault& a, const LoggedFault& b) { return a.tick < b.tick; });
  }
  return learned;
}

void FaultCommands::ApplyOwnPast(std::int64_t tick, const FaultTarget& target) {
  std::size_t applied = 0;
  for (; applied < own_past_.size() && own_past_[applied].tick <= tick; ++applied) {
    const LoggedFault& e = own_past_[applied];
    try {
      target.Apply(e.action);
    } catch (const InvalidArgument& ex) {
      spdlog::warn("a run-time fault of this vehicle's past not applied: {}", ex.what());
      continue;
    }
    if (e.tick < tick) {
      spdlog::warn("{}: learned late, applied at tick {} instead of tick {}", Describe(e), tick,
                   e.tick);
    } else {
      spdlog::info("fault of this vehicle's past, applied again at tick {}: {}", tick, Describe(e));
    }
  }
  own_past_.erase(own_past_.begin(), own_past_.begin() + static_cast<std::ptrdiff_t>(applied));
}

}  // namespace fdi::services
