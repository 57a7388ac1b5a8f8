#pragma once

#include <string>

#include "fdi/decision/fdi_event.hpp"

namespace fdi::services {

/// The id of the alarm an event changes (the key of fdi/alarm), built here and nowhere else:
///
///   p<platoon>/system/r<j>                    system residual r_j
///   p<platoon>/component/v<i>/R<k>            component residual R_k of vehicle i
///   p<platoon>/diagnosis/v<i>/<component>     a (corrected) diagnosis
///   p<platoon>/data/v<i>/<sensor>             refused readings of a vehicle's sensor
///   p<platoon>/data/d<j>/roadside             refused roadside spacings d_j
///   p<platoon>/communication/v<i>             vehicle i silent
///   p<platoon>/communication/v<i>/duplicate_source   two writers claim vehicle i
///   p<platoon>/communication/unknown_vehicle  samples of vehicles outside the roster
///   p<platoon>/clock/v<i>                     vehicle i's host clock stepped or too far off
std::string AlarmIdOf(int platoon, const decision::FdiEvent& e);

/// Whether `id` is well-formed: p<platoon>/<segment>[/<segment>...] of letters, digits and
/// '_', at most 200 characters.
bool IsWellFormedAlarmId(const std::string& id);

}  // namespace fdi::services
