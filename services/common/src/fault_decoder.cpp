#include "fdi/services/fault_decoder.hpp"

#include <cmath>

#include "fdiPubSubTypes.h"

namespace fdi::services {

namespace {

std::optional<double> Given(double x) {
  if (!std::isfinite(x)) return std::nullopt;
  return x;
}

std::string Number(double x) {
  std::string s = std::to_string(x);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

DecodedFault Refused(std::string why) { return DecodedFault{std::nullopt, std::move(why)}; }

}  // namespace

FaultFields FieldsOf(const msg::FaultCommand& c) {
  return FaultFields{c.clear(),        c.component_name(), c.kind(),
                     Given(c.value()), Given(c.start_s()), Given(c.end_s())};
}

FaultFields FieldsOf(const msg::LoggedFault& w) {
  return FaultFields{w.clear(),
                     w.component_name().to_string(),
                     w.kind().to_string(),
                     Given(w.value()),
                     Given(w.start_s()),
                     Given(w.end_s())};
}

DecodedFault DecodeFault(const FaultFields& f, int vehicle, double now_s,
                         const FaultFieldNames& names) {
  std::optional<sim::Component> component;
  if (!f.component.empty()) {
    component = sim::ParseComponent(f.component);
    if (!component) {
      return Refused("unknown component '" + f.component + "' (" + sim::ComponentNames() + ")");
    }
  }
  FaultAction a;
  a.clear = f.clear;
  if (f.clear) {
    a.component = component;
    return DecodedFault{a, ""};
  }
  if (!component) return Refused("a fault needs a component (" + sim::ComponentNames() + ")");
  const std::optional<sim::FaultKind> kind = sim::ParseFaultKind(f.kind);
  if (!kind) return Refused("unknown fault kind '" + f.kind + "' (" + sim::FaultKindNames() + ")");
  if (sim::NeedsValue(*kind) && !f.value)
    return Refused("a " + f.kind + " fault needs " + names.value);
  for (const auto& [name, x] :
       {std::pair{&names.value, f.value}, {&names.start, f.start_s}, {&names.end, f.end_s}}) {
    if (x && !std::isfinite(*x)) return Refused(*name + " must be a finite number");
  }
  sim::FaultSpec& s = a.fault;
  s.vehicle = vehicle;
  s.component = *component;
  s.kind = *kind;
  s.value = f.value;
  s.start_s = f.start_s.value_or(now_s);
  s.end_s = f.end_s.value_or(sim::kForever);
  if (f.end_s && !(s.end_s > s.start_s)) {
    return Refused(names.end + " (" + Number(s.end_s) + " s) must be after " + names.start + " (" +
                   Number(s.start_s) + " s)");
  }
  return DecodedFault{a, ""};
}

}  // namespace fdi::services
