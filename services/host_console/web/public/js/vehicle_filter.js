// The vehicle filter: a tile's (or heat-map row's) click shows only the alarms that concern
// that vehicle.

import { $, isNum } from './helpers.js';
import { schedule } from './scheduler.js';
import { state } from './state.js';

/** Whether an alarm concerns a vehicle: its own alarms, or a spacing it borders (d_j: j, j+1). */
export function concernsVehicle(a, v) {
  if (a.vehicle === v) return true;
  return !(a.vehicle >= 0) && isNum(a.spacing) && a.spacing >= 0 && (a.spacing === v || a.spacing + 1 === v);
}

export function toggleVehicleFilter(id) {
  state.vehicleFilter = state.vehicleFilter === id ? null : id;
  const chip = $('#filter-vehicle');
  chip.hidden = state.vehicleFilter === null;
  chip.textContent = state.vehicleFilter === null ? '' : `vehicle v${state.vehicleFilter} ✕`;
  schedule('tiles');
  schedule('alarms');
}
