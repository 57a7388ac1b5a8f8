#pragma once

#include <string>
#include <vector>

#include "fdi/services/runtime.hpp"

namespace fdi::services {

/// The platoons one roadside unit watches (`rsu_monitor --fleet FILE`), each with
/// its own scenario (roster, parameters, roadside sensor), run and alarms:
///
///   platoons:
///     - {platoon: 0, scenario: ../scenarios/paper_c.yaml}   # relative to the file's folder
///     - {platoon: 1, scenario: ../scenarios/paper_a.yaml, duration_s: 40, seed: 7, vehicles: 3}
///
/// `platoon` and `scenario` are required; `duration_s`, `seed` and `vehicles` override the
/// scenario's as the single-platoon options do (`--duration`, `--seed`, `--vehicles`).
/// @throws fdi::InvalidArgument naming the file, the line and the key: an unreadable file or
///         not YAML, a key other than these, no platoon, a platoon id twice or not in
///         0 … 2³² − 1, a scenario that is not a file, a duration not finite and > 0, a seed
///         < 0, vehicles < 2.
std::vector<RunSelection> LoadFleetFile(const std::string& path);

}  // namespace fdi::services
