#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fdi/io/file_error.hpp"

namespace fdi::motorway {

/// A roadside unit along the road (deploy/motorways/*.yaml, services/motorway/README.md).
struct Rsu {
  std::string name;       ///< [a-z][a-z0-9_-]*, at most 31 characters: its monitor's name.
  double position_m = 0;  ///< Along the road from its start [m].
  double range_m = 0;     ///< It hears a vehicle within this distance of it [m].
  std::string host;       ///< The lab host of its monitor (default: its name).
  int line = 0;           ///< Its entry's line in the file.
};

/// The leader's speed along the road until `until_s` (the last segment: to the end) [m/s].
struct SpeedSegment {
  double until_s = 0;
  double speed_m_s = 0;
};

/// A platoon on the road. Its sensors, dynamics and FDI are its scenario's; the road only
/// places it, for which RSU hears it: the leader at start_m + ∫speed, vehicle i gap_m·i behind.
struct MotorwayPlatoon {
  int platoon = 0;
  std::string scenario;  ///< Absolute path (a relative one is taken from the file's folder).
  int vehicles = 0;      ///< The scenario's.
  double start_m = 0;
  double gap_m = 25;
  std::vector<SpeedSegment> speed;  ///< Piecewise constant, in time order; never empty.
  int line = 0;

  /// Where vehicle i is along the road at t_s ≥ 0 [m].
  double PositionAt(int vehicle, double t_s) const;
  /// The first time ≥ 0 at which the leader reaches `position_m` (NaN: never).
  double LeaderReaches(double position_m) const;
};

/// A sensor or actuator fault of one vehicle, from a time or from where its leader is.
struct MotorwayFault {
  int platoon = 0;
  int vehicle = 0;
  std::string component;        ///< A sim::Component name.
  std::string kind;             ///< A sim::FaultKind name.
  std::optional<double> value;  ///< Required but for stuck and dropout.
  double start_s = 0;           ///< From `start_s`, or when the leader reaches `at_m`.
  std::optional<double> at_m;   ///< The position it was given at, if it was.
  int line = 0;
};

/// A motorway file, loaded and checked.
struct Motorway {
  std::string name;
  std::string source;  ///< The file it came from.
  double road_length_m = 0;
  std::string channel;  ///< A radio preset of the lab's distance-driven channel.
  /// The lab channel's σ of log-normal shadowing [dB] (none: the preset's) and its seed.
  std::optional<double> shadowing_db;
  std::uint64_t channel_seed = 1;
  double duration_s = 0;  ///< The run's (given, or the longest scenario's).
  std::vector<Rsu> rsus;  ///< In order along the road.
  std::vector<MotorwayPlatoon> platoons;
  std::vector<MotorwayFault> faults;

  const MotorwayPlatoon& platoon(int id) const;  ///< @throws fdi::InvalidArgument.
};

/// Counts the vehicles of a scenario file and gives its duration (the loader takes them from
/// here so that tests can stand in). @throws fdi::InvalidArgument (a scenario error).
struct ScenarioFacts {
  int vehicles = 0;
  double duration_s = 0;
};
using ScenarioReader = ScenarioFacts (*)(const std::string& scenario_path);
ScenarioFacts ReadScenarioFacts(const std::string& scenario_path);

/// Reads and checks a motorway file: known keys only; a name; the road's length > 0; a channel
/// preset; RSUs with unique names, positions on the road (kept in order), ranges > 0; platoons
/// with unique ids, scenarios that load, starts on the road, gaps > 0, speeds ≥ 0 in time
/// order; faults of a listed platoon's vehicle, a known component and kind, a value where the
/// kind needs one, exactly one of start_s (within the run) and at_m (reached within the run).
/// @throws io::FileError "FILE:LINE: KEY: problem".
Motorway LoadMotorway(const std::string& path, ScenarioReader read = &ReadScenarioFacts);
/// The same from YAML text; `source` names it in messages, relative scenario paths are taken
/// from `base_dir`.
Motorway ParseMotorway(const std::string& yaml_text, const std::string& source,
                       const std::string& base_dir, ScenarioReader read = &ReadScenarioFacts);

}  // namespace fdi::motorway
