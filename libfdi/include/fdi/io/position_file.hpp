#pragma once
// A vehicle's position as a small file, rewritten as it moves: how an emulated vehicle tells
// the lab's radio channel where it is (vehicle_agent --position-file; deploy/netlab.sh radio
// reads it), outside the network that channel impairs. One line:
//   t_s s_m x_m y_m
// the scenario time [s], the arc length along the road [m] (the truth's position_m) and the
// east/north position [m]. Each write replaces the file whole (a rename), so a reader never
// sees half a line.
#include <optional>
#include <string>

namespace fdi::io {

struct VehiclePosition {
  double t_s = 0.0;
  double s_m = 0.0;
  double x_m = 0.0, y_m = 0.0;
};

/// Writes `at` to `path` (through `path`.tmp and a rename).
/// @throws fdi::InvalidArgument naming the file when it cannot be written.
void WritePositionFile(const std::string& path, const VehiclePosition& at);

/// The position in `path`; none if the file is absent, or does not hold four finite numbers.
std::optional<VehiclePosition> ReadPositionFile(const std::string& path);

}  // namespace fdi::io
