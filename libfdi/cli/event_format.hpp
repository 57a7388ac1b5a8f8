#pragma once

#include <string>

#include "fdi/decision/fdi_event.hpp"

namespace fdi::cli {

/// One readable line for an event, e.g.
/// "  28.71 s  system     alarm_raised   r1 (spacing d0)  value 0.0132  threshold 0.0121".
std::string FormatEvent(const decision::FdiEvent& e);

}  // namespace fdi::cli
