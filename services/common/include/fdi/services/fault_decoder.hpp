#pragma once

#include <optional>
#include <string>

#include "fdi/sim/fault.hpp"

namespace fdi::msg {
class FaultCommand;
class LoggedFault;
}  // namespace fdi::msg

namespace fdi::services {

/// What a fault command does once decoded: add a fault (its start resolved to a time), or clear
/// the faults of a component (every component when `component` is empty).
struct FaultAction {
  bool clear = false;
  std::optional<sim::Component> component;  ///< clear only; a fault names its own
  sim::FaultSpec fault;                     ///< !clear
};

/// A fault or a clear as a command states it (fdi/fault_command, a logged fault of
/// fdi/platoon_start, `host_console fault`'s options), each number given or not.
struct FaultFields {
  bool clear = false;
  std::string component;  ///< "" with clear: every component
  std::string kind;       ///< bias, gain, stuck, drift, noise, dropout; unused with clear
  std::optional<double> value, start_s, end_s;
};
/// The fields of a wire command or log entry: a number that is not finite is not given (the
/// IDL's NaN: no value, start now, end never).
FaultFields FieldsOf(const msg::FaultCommand& c);
FaultFields FieldsOf(const msg::LoggedFault& w);

/// How the source of the fields calls its numbers in messages (the console: its options).
struct FaultFieldNames {
  std::string value = "a value";
  std::string start = "the start";
  std::string end = "the end";
};

/// The action the fields make, or why they make none.
struct DecodedFault {
  std::optional<FaultAction> action;
  std::string error;  ///< a specific message when !action
  explicit operator bool() const { return action.has_value(); }
};

/// Decodes a fault of `vehicle` (or a clear) from `fields`. A start not given is `now_s` (the
/// time the command is applied at; −sim::kForever where it is not known, so that an end is
/// checked against a given start only); an end not given is sim::kForever. Refused, with a
/// message naming the field: an unknown component; a fault without a known component and kind;
/// a kind that needs a value (sim::FaultKind) without one; a given number that is not finite;
/// an end not after the start.
DecodedFault DecodeFault(const FaultFields& fields, int vehicle, double now_s,
                         const FaultFieldNames& names = {});

}  // namespace fdi::services
