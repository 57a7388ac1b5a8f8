#pragma once
// The scenario's `radio` section: where the roadside unit stands and which radio links the
// vehicles to it, for the lab's distance-driven channel (deploy/netlab.sh radio; the model is
// deploy/tools/radio_channel.hpp, its equations in docs/NETWORK.md "Distance-driven loss"). The
// simulation and the FDI never read it.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace fdi::scenario {

struct RadioSetting {
  /// One of RadioPresetNames().
  std::string preset;
  /// The roadside unit, east and north of the GPS origin [m] (the frame of the truth's x_m, y_m).
  double rsu_x_m = 0.0, rsu_y_m = 0.0;
  /// The distance at which a packet is lost with probability ½ without shadowing [m]: the
  /// preset's transmit power is moved to put it there (a weaker or stronger radio). None: the
  /// preset's own power.
  std::optional<double> range_m;
  /// σ of the log-normal shadowing [dB]; none: the preset's.
  std::optional<double> shadowing_db;
  /// The channel's seed (shadowing and losses); none: the scenario's seed.
  std::optional<std::uint64_t> seed;
};

/// The presets of the lab's radio channel, in the order --help lists them.
inline std::vector<std::string> RadioPresetNames() { return {"802.11p-highway", "802.15.4"}; }

}  // namespace fdi::scenario
