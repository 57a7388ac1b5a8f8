#include "fault_log.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "fdi/sim/sensor_fault_injector.hpp"
#include "fdi/sim/simulated_vehicle.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {

namespace {

bool SameValue(const std::optional<double>& a, const std::optional<double>& b) {
  return a.has_value() == b.has_value() && (!a || *a == *b);
}

auto Order(const LoggedFault& e) { return std::make_tuple(e.tick, e.vehicle, e.index); }

}  // namespace

bool SameAction(const FaultAction& a, const FaultAction& b) {
  if (a.clear != b.clear) return false;
  if (a.clear) return a.component == b.component;
  const sim::FaultSpec &f = a.fault, &g = b.fault;
  return f.vehicle == g.vehicle && f.component == g.component && f.kind == g.kind &&
         SameValue(f.value, g.value) && f.start_s == g.start_s && f.end_s == g.end_s;
}

std::string Describe(const LoggedFault& e) {
  if (!e.action.clear) return sim::Describe(e.action.fault);
  return "clear vehicle " + std::to_string(e.vehicle) + " " +
         (e.action.component ? std::string(sim::ComponentName(*e.action.component))
                             : std::string("every component"));
}

FaultLog::Merge FaultLog::Add(const LoggedFault& e) {
  for (const LoggedFault& known : entries_) {
    if (known.vehicle != e.vehicle || known.index != e.index) continue;
    return known.tick == e.tick && SameAction(known.action, e.action) ? Merge::kKnown
                                                                      : Merge::kConflict;
  }
  if (full()) return Merge::kFull;
  const auto at =
      std::upper_bound(entries_.begin(), entries_.end(), e,
                       [](const auto& a, const auto& b) { return Order(a) < Order(b); });
  entries_.insert(at, e);
  return Merge::kAdded;
}

int FaultLog::NextIndex(int vehicle) const {
  int next = 0;
  for (const LoggedFault& e : entries_) {
    if (e.vehicle == vehicle) next = std::max(next, e.index + 1);
  }
  return next;
}

void Apply(const FaultAction& a, sim::SimulatedVehicle* vehicle) {
  if (a.clear) {
    vehicle->ClearFaults(a.component);
  } else {
    vehicle->AddFault(a.fault);
  }
}

void Apply(const FaultAction& a, sim::SensorFaultInjector* injector) {
  if (a.clear) {
    injector->Clear(a.component);
  } else {
    injector->Add(a.fault);
  }
}

void ToMessage(const FaultLog& log, msg::PlatoonStart* m) {
  const double nan = std::nan("");
  m->faults().clear();
  for (const LoggedFault& e : log.entries()) {
    msg::LoggedFault w;
    w.vehicle_id(static_cast<std::uint32_t>(e.vehicle));
    w.index(static_cast<std::uint32_t>(e.index));
    w.tick(e.tick);
    w.clear(e.action.clear);
    if (e.action.clear) {
      if (e.action.component)
        w.component_name(std::string(sim::ComponentName(*e.action.component)));
      w.value(nan);
      w.start_s(nan);
      w.end_s(nan);
    } else {
      const sim::FaultSpec& f = e.action.fault;
      w.component_name(std::string(sim::ComponentName(f.component)));
      w.kind(std::string(sim::FaultKindName(f.kind)));
      w.value(f.value.value_or(nan));
      w.start_s(f.start_s);
      w.end_s(std::isfinite(f.end_s) ? f.end_s : nan);
    }
    m->faults().push_back(w);
  }
}

std::vector<LoggedFault> FromMessage(const msg::PlatoonStart& m, int vehicles,
                                     std::vector<std::string>* problems) {
  std::vector<LoggedFault> entries;
  for (const msg::LoggedFault& w : m.faults()) {
    const std::string which = "vehicle " + std::to_string(w.vehicle_id()) + "'s run-time fault " +
                              std::to_string(w.index());
    const auto refuse = [&](const std::string& why) { problems->push_back(which + ": " + why); };
    if (w.vehicle_id() >= static_cast<std::uint32_t>(vehicles)) {
      refuse("no such vehicle in a platoon of " + std::to_string(vehicles));
      continue;
    }
    if (w.index() >= FaultLog::kCapacity || w.tick() < 0) {
      refuse("index or tick out of range");
      continue;
    }
    LoggedFault e;
    e.vehicle = static_cast<int>(w.vehicle_id());
    e.index = static_cast<int>(w.index());
    e.tick = w.tick();
    const FaultFields fields = FieldsOf(w);
    // A logged fault's start is resolved (the time it was applied from): none is refused below.
    DecodedFault decoded = DecodeFault(fields, e.vehicle, -sim::kForever);
    if (!decoded) {
      refuse(decoded.error);
      continue;
    }
    if (!fields.clear && !fields.start_s) {
      refuse("no start time (a logged fault starts at a time resolved when it was applied)");
      continue;
    }
    e.action = *decoded.action;
    entries.push_back(e);
  }
  return entries;
}

}  // namespace fdi::services
