#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "fdi/common/error.hpp"
#include "fdi/io/file_error.hpp"
#include "fdi/scenario/fdi_params.hpp"
#include "fdi/scenario/radio_setting.hpp"
#include "fdi/sim/simulation_config.hpp"

namespace fdi::scenario {

/// A scenario file, loaded and validated. The schema is documented in docs/FORMATS.md.
struct Scenario {
  std::string name;
  std::string source;  ///< The file it came from (or the name given to ParseScenario).
  sim::SimulationConfig sim;
  FdiParams fdi;
  /// The lab's radio channel to a roadside unit, if the file has a `radio` section.
  std::optional<RadioSetting> radio;
};

/// What the command line may override. A per-vehicle list in the file whose length differs
/// from an overridden vehicle count is an error; scalars stand for any count.
struct ScenarioOverrides {
  std::optional<int> vehicles;
  std::optional<std::uint64_t> seed;
};

/// A scenario that could not be loaded: names the file, the line and the key.
/// what() reads "FILE:LINE: KEY: problem" (LINE is omitted when the key has no line).
class ScenarioError : public io::FileError {
 public:
  using io::FileError::FileError;
};

/// The largest scenario file LoadScenarioFile reads: 1 MiB (the shipped ones are under 4 KiB; a
/// 10000-vehicle platoon with per-vehicle lists fits well within it). A larger file, or a
/// device or pipe that never ends, is refused before parsing instead of taking minutes.
constexpr std::size_t kMaxScenarioFileBytes = 1 << 20;

/// Reads and validates a scenario file.
/// @throws ScenarioError for an unreadable file, one over kMaxScenarioFileBytes, malformed
///         YAML, an unknown or duplicated key, a wrong type, a missing required key or any
///         out-of-range value (SimulationConfig::Validate: period_s, the tick count, ...).
Scenario LoadScenarioFile(const std::string& path, const ScenarioOverrides& overrides = {});

/// The same from YAML text; `source` names it in error messages.
Scenario ParseScenario(const std::string& yaml_text, const std::string& source,
                       const ScenarioOverrides& overrides = {});

}  // namespace fdi::scenario
