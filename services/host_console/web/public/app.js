// platoon-fdi web console: live alarms, vehicle tiles, uPlot trends and the stored history.
// Talks to host_console's API (services/host_console/web/API.md). No bundler, no dependencies
// besides uPlot (window.uPlot, loaded by a classic <script> in index.html). The entry point of
// the page: it wires the controls to the parts in js/ (one module each) and starts the stream.

import { acknowledge, renderAlarms } from './js/alarms.js';
import { renderFleet, selectPlatoon } from './js/fleet.js';
import { renderHeader, setConnection } from './js/header.js';
import { $, $$ } from './js/helpers.js';
import { loadHistory } from './js/history.js';
import { connect } from './js/live.js';
import { renderNetwork } from './js/network.js';
import { loadRoad } from './js/road.js';
import { buildPlots, hasUPlot, isCompact, plots, renderPlots, resizePlots } from './js/plots.js';
import { onRender, schedule } from './js/scheduler.js';
import { checkSession, logout } from './js/session.js';
import { state } from './js/state.js';
import { renderTiles } from './js/tiles.js';
import { toggleVehicleFilter } from './js/vehicle_filter.js';

// What each frame redraws, in this order; the plots wait while the live tab is hidden.
onRender('header', renderHeader);
onRender('tiles', renderTiles);
onRender('network', renderNetwork);
onRender('alarms', renderAlarms);
onRender('fleet', renderFleet);
onRender('plots', renderPlots, () => !$('#live').hidden);

function showTab(name) {
  for (const b of $$('.tab')) b.setAttribute('aria-selected', String(b.dataset.tab === name));
  $('#live').hidden = name !== 'live';
  $('#history').hidden = name !== 'history';
  if (name === 'live') { resizePlots(); schedule('plots'); }
}

function wire() {
  const op = $('#operator');
  op.value = localStorage.getItem('fdi.operator') || 'operator';
  op.addEventListener('change', () => localStorage.setItem('fdi.operator', op.value.trim() || 'operator'));

  $('#alarms').addEventListener('click', ev => {
    const btn = ev.target.closest('button.ack');
    if (btn) acknowledge(btn.dataset.alarmId);
  });
  ['#filter-state', '#filter-text', '#filter-platoon'].forEach(s => $(s).addEventListener('input', () => schedule('alarms')));
  const fleetRow = ev => ev.target.closest('tr.fleet-row');
  $('#fleet').addEventListener('click', ev => { const r = fleetRow(ev); if (r) selectPlatoon(Number(r.dataset.platoon)); });
  $('#fleet').addEventListener('keydown', ev => {
    const r = fleetRow(ev);
    if (r && (ev.key === 'Enter' || ev.key === ' ')) { ev.preventDefault(); selectPlatoon(Number(r.dataset.platoon)); }
  });
  $('#view-mode').addEventListener('change', ev => { state.viewMode = ev.target.value; buildPlots(); });
  $$('input.filter-level').forEach(c => c.addEventListener('change', () => schedule('alarms')));
  $('#filter-vehicle').addEventListener('click', () => toggleVehicleFilter(state.vehicleFilter));
  $('#window').addEventListener('change', ev => { state.windowS = Number(ev.target.value) || 120; schedule('plots'); });
  $$('.tab').forEach(b => b.addEventListener('click', () => showTab(b.dataset.tab)));
  $('#history-apply').addEventListener('click', loadHistory);
  $('#logout').addEventListener('click', logout);

  let resizeQueued = false;
  window.addEventListener('resize', () => {
    if (resizeQueued) return;
    resizeQueued = true;
    requestAnimationFrame(() => { resizeQueued = false; resizePlots(); });
  });
}

/** Read-only hook for tests and debugging. */
function exposeHook() {
  const hook = {};
  const getters = {
    plots: () => ({ ...plots }),
    statusCount: () => state.statusCount,
    alarms: () => new Map(state.alarms),
    lastSnapshotAt: () => state.lastSnapshotAt,
    status: () => state.status,
    monitorLive: () => state.monitorLive,
    session: () => state.session,
    fleet: () => state.fleet,
    shownPlatoon: () => state.shownPlatoon,
    compact: () => isCompact(),
    drillStartedAt: () => state.drillStartedAt,
  };
  for (const [k, get] of Object.entries(getters)) Object.defineProperty(hook, k, { get, enumerable: true });
  Object.defineProperty(window, 'fdiConsole', { value: Object.freeze(hook), writable: false });
}

async function main() {
  exposeHook();
  const asked = new URLSearchParams(window.location.search).get('platoon');
  if (asked !== null && /^\d{1,10}$/.test(asked)) state.platoon = Number(asked);
  wire();
  if (!hasUPlot()) $('#banner-uplot').hidden = false;
  setConnection('connecting');
  if (!(await checkSession())) return;
  connect();
  loadRoad();
}

main();
