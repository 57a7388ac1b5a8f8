// Header, connection and monitor badges.

import { $, isNum } from './helpers.js';
import { state } from './state.js';

export function setConnection(s) {
  const b = $('#connection');
  if (b.dataset.state === s) return;
  b.dataset.state = s;
  b.textContent = { connecting: 'connecting…', live: 'live', reconnecting: 'reconnecting…' }[s];
}

export function setMonitor(live) {
  state.monitorLive = live !== false;
  const b = $('#monitor');
  b.dataset.state = state.monitorLive ? 'live' : 'silent';
  b.textContent = state.monitorLive ? 'monitor live' : 'monitor silent';
  $('#banner-monitor').hidden = state.monitorLive;
  $('#tiles').classList.toggle('monitor-silent', !state.monitorLive);
}

// The monitor run behind the status: its id and start in the badge's title, and
// "warming up" while it decides nothing yet (after a start or a restart).
function renderMonitorRun(run) {
  const b = $('#monitor');
  if (!run || !run.id) return;
  const since = isNum(run.started_unix_ms) ? new Date(run.started_unix_ms).toLocaleTimeString() : '?';
  b.title = `FleetStatus from the RSU monitor: run ${run.id}, started ${since}` +
    (isNum(run.first_frame_t_s) && run.first_frame_t_s > 0 ? `, joined the platoon at t = ${run.first_frame_t_s.toFixed(1)} s` : '');
  if (state.monitorLive) b.textContent = run.warmed_up ? 'monitor live' : 'monitor warming up';
}

// A motorway's: the RSU responsible for the shown platoon now.
function renderRsu(rsu) {
  const b = $('#rsu');
  b.hidden = !rsu;
  b.textContent = rsu ? `RSU ${rsu}` : '';
}

export function renderHeader() {
  const s = state.status;
  renderMonitorRun(s?.monitor_run);
  renderRsu(s?.rsu);
  $('#platoon-id').textContent = isNum(state.shownPlatoon) ? String(state.shownPlatoon) : '—';
  $('#sim-time').textContent = s && isNum(s.t_s) ? `${s.t_s.toFixed(1)} s` : '—';
  $('#frames').textContent = s && isNum(s.frames)
    ? (s.incomplete_frames ? `${s.frames} (${s.incomplete_frames} incomplete)` : String(s.frames)) : '—';
  $('#rejected').textContent = s && isNum(s.rejected_samples) ? String(s.rejected_samples) : '—';
}
