// Fleet: every platoon the console hears (each from its monitor's FleetStatus, Fleet in
// API.md), with its alarms counted here from the board; a row's click drills down to it.

import { notAcked } from './alarms.js';
import { $, el, fmt, isNum } from './helpers.js';
import { connect } from './live.js';
import { buildPlots, resetBuffers } from './plots.js';
import { renderRoad } from './road.js';
import { schedule } from './scheduler.js';
import { state } from './state.js';

const SEVERITY_RANK = { low: 1, medium: 2, high: 3, critical: 4 };

/** Per platoon: unacknowledged, needing attention (not cleared) and the worst severity of those. */
function alarmCountsByPlatoon() {
  const out = new Map();
  for (const a of state.alarms.values()) {
    if (!isNum(a.platoon)) continue;
    const c = out.get(a.platoon) ?? { unacknowledged: 0, attention: 0, worst: null };
    if (notAcked(a)) c.unacknowledged++;
    if (a.isa_state !== 'cleared') {
      c.attention++;
      if ((SEVERITY_RANK[a.severity] ?? 0) > (SEVERITY_RANK[c.worst] ?? 0)) c.worst = a.severity;
    }
    out.set(a.platoon, c);
  }
  return out;
}

/** What a platoon's monitor is doing, in one word, from its Fleet entry. */
function monitorWord(p) {
  if (!p.status) return 'none';
  if (p.status.run_ended) return 'ended';
  if (!p.monitor?.live) return 'silent';
  return p.status.warmed_up === false ? 'warming' : 'live';
}

export function renderFleet() {
  const counts = alarmCountsByPlatoon();
  const byId = new Map((state.fleet?.platoons ?? []).filter(p => isNum(p?.platoon)).map(p => [p.platoon, p]));
  for (const id of counts.keys()) if (!byId.has(id)) byId.set(id, { platoon: id, status: null, monitor: { live: false } });
  const platoons = Array.from(byId.values()).sort((a, b) => a.platoon - b.platoon);
  $('#fleet-card').hidden = platoons.length < 2 && state.platoon === null;
  const live = platoons.filter(p => monitorWord(p) === 'live' || monitorWord(p) === 'warming').length;
  $('#fleet-count').textContent = `${platoons.length} platoon${platoons.length === 1 ? '' : 's'} · ${live} with a live monitor`;
  const rows = platoons.map(p => {
    const c = counts.get(p.platoon) ?? { unacknowledged: 0, attention: 0, worst: null };
    const st = p.status;
    const word = monitorWord(p);
    const tr = el('tr', { cls: 'fleet-row', attrs: {
      'data-platoon': p.platoon, 'data-monitor': word, 'data-severity': c.worst ?? 'none',
      'data-selected': String(p.platoon === state.shownPlatoon), role: 'button', tabindex: '0' } });
    const monitorText = {
      none: 'no status yet', ended: 'run ended', warming: 'warming up', live: 'live',
      silent: `silent ${fmt(p.monitor?.age_s, 0)} s`,
    }[word];
    const states = st?.states ?? {};
    const bad = ['ERROR', 'WARN', 'STALE'].filter(k => states[k] > 0).map(k => `${states[k]} ${k}`);
    tr.append(
      el('td', { cls: 'sev', attrs: { title: c.worst ?? 'no alarm needing attention' } }),
      el('td', { text: `p${p.platoon}${p.platoon === state.shownPlatoon ? ' · shown' : ''}` }),
      el('td', { cls: 'monitor-cell', text: st?.rsu ? `${monitorText} · ${st.rsu}` : monitorText,
        attrs: { title: st?.monitor_run ? `monitor run ${st.monitor_run}${st.rsu ? `, RSU ${st.rsu} responsible` : ''}` : null } }),
      el('td', { cls: 'num', text: fmt(st?.t_s, 1) }),
      el('td', { cls: 'vehicles', text: st ? `${st.vehicles}${bad.length ? ` · ${bad.join(' · ')}` : ' · all OK'}` : '—',
        attrs: { 'data-error': states.ERROR ?? 0 } }),
      el('td', { cls: 'num', text: isNum(st?.worst_ratio) ? `${st.worst_ratio.toFixed(2)} (v${st.worst_ratio_vehicle})` : '—' }),
      el('td', { cls: 'num', text: String(c.unacknowledged), attrs: { 'data-col': 'unacknowledged' } }),
      el('td', { cls: 'num', text: String(c.attention), attrs: { 'data-col': 'attention' } }),
      el('td', { cls: 'num', text: st ? `${st.frames}${st.incomplete_frames ? ` (${st.incomplete_frames})` : ''}` : '—' }),
    );
    return tr;
  });
  $('#fleet tbody').replaceChildren(...rows);
  renderRoad();
}

/** Drill-down: the rest of the page follows platoon `p` (the URL says which: ?platoon=p). */
export function selectPlatoon(p) {
  if (!isNum(p) || p === state.shownPlatoon) return;
  state.platoon = p;
  state.drillStartedAt = performance.now();
  const url = new URL(window.location.href);
  url.searchParams.set('platoon', String(p));
  window.history.replaceState(null, '', url);
  state.events?.close();
  // Nothing of the previous platoon stays on the page: its plots, tiles and filter go.
  state.status = null;
  state.vehicleFilter = null;
  $('#filter-vehicle').hidden = true;
  resetBuffers([], [], []);
  buildPlots();
  ['alarms', 'tiles', 'header', 'network', 'fleet'].forEach(schedule);
  connect();
}
