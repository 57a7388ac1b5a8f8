#pragma once
// The lab's radio on a motorway (deploy/netlab.sh radio --motorway): the link between one RSU's
// host and the host of one vehicle of one platoon is the motorway channel's preset, moved so
// that kLossAtRange of the frames are lost at the RSU's range_m (the plan's edge of coverage:
// there an RSU still receives the 90 % of a vehicle's samples its monitor needs to hear it,
// PlatoonMonitor::kHearingFraction; beyond, the vehicle is heard less and less), the RSU on the
// road at its position_m, and the vehicle where the motorway file puts it at the time its agent
// writes (MotorwayPlatoon::PositionAt: the road, not the scenario's own track, places it).
#include <cstdint>
#include <string>

#include "fdi/scenario/radio_setting.hpp"
#include "motorway_file.hpp"
#include "radio_link.hpp"
#include "radio_stage.hpp"

namespace fdi::motorway {

inline constexpr double kLossAtRange = 0.1;

struct MotorwayRadio {
  /// The preset, its shadowing and the RSU at (position_m, 0), the vehicles on the x axis (its
  /// range and seed unused: the range is set on `params`, the seed is shadowing_seed).
  scenario::RadioSetting setting;
  lab::RadioParams params;
  /// The road's shadowing as this RSU's links see it: the file's channel_seed and the RSU.
  std::uint64_t shadowing_seed = 0;
  /// The vehicle's position as the agent writes it → at its road position on the x axis (the
  /// arc length too, for the shadowing), at the same time.
  lab::RadioStage::Placement place;
};

/// @throws fdi::InvalidArgument naming an RSU, a platoon or a vehicle the file does not have.
MotorwayRadio MotorwayRadioOf(const Motorway& road, const std::string& rsu, int platoon,
                              int vehicle);

/// "radio 802.11p-highway, rsu_b at 900.0 m of the road, P_tx …, 10 % frame loss at 350.0 m,
/// 50 % at 427.1 m, shadowing 1.0 dB".
std::string Describe(const MotorwayRadio& radio, const std::string& rsu);

}  // namespace fdi::motorway
