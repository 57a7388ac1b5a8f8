#include "motorway_radio.hpp"

#include <cstdio>

#include "fdi/common/error.hpp"

namespace fdi::motorway {

MotorwayRadio MotorwayRadioOf(const Motorway& road, const std::string& rsu, int platoon,
                              int vehicle) {
  std::size_t index = road.rsus.size();
  for (std::size_t k = 0; k < road.rsus.size(); ++k) {
    if (road.rsus[k].name == rsu) index = k;
  }
  if (index == road.rsus.size()) {
    throw InvalidArgument("no RSU '" + rsu + "' in the motorway " + road.source);
  }
  const MotorwayPlatoon& p = road.platoon(platoon);
  if (vehicle < 0 || vehicle >= p.vehicles) {
    throw InvalidArgument("platoon " + std::to_string(platoon) + " of " + road.source + " has " +
                          std::to_string(p.vehicles) + " vehicles: no vehicle " +
                          std::to_string(vehicle));
  }
  const Rsu& r = road.rsus[index];
  MotorwayRadio out;
  out.setting.preset = road.channel;
  out.setting.rsu_x_m = r.position_m;
  out.setting.rsu_y_m = 0;
  out.setting.shadowing_db = road.shadowing_db;
  out.params = lab::RadioOf(out.setting);
  lab::SetRange(&out.params, r.range_m, kLossAtRange);
  out.shadowing_seed = road.channel_seed * 1000003u + index;
  out.place = [p, vehicle](const io::VehiclePosition& written) {
    const double s = p.PositionAt(vehicle, written.t_s);
    return io::VehiclePosition{written.t_s, s, s, 0.0};
  };
  return out;
}

std::string Describe(const MotorwayRadio& radio, const std::string& rsu) {
  char buffer[200];
  std::snprintf(buffer, sizeof buffer,
                "radio %s, %s at %.1f m of the road, P_tx %.1f dBm, %.0f %% frame loss at %.1f m, "
                "50 %% at %.1f m, shadowing %.1f dB",
                radio.params.name.c_str(), rsu.c_str(), radio.setting.rsu_x_m,
                radio.params.tx_power_dbm, 100 * kLossAtRange,
                lab::RangeOf(radio.params, kLossAtRange), lab::RangeOf(radio.params),
                radio.params.shadowing_db);
  return buffer;
}

}  // namespace fdi::motorway
