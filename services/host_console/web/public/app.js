// platoon-fdi web console: live alarms, vehicle tiles, uPlot trends and the stored history.
// Talks to host_console's API (services/host_console/web/API.md). No bundler, no dependencies
// besides uPlot (window.uPlot, loaded by a classic <script> in index.html).

const $ = (sel, root = document) => root.querySelector(sel);
const $$ = (sel, root = document) => Array.from(root.querySelectorAll(sel));

// ---------------------------------------------------------------------------------------------
// State

const RETAIN_S = 330;  // kept history: the widest window (300 s) plus a margin
const GAP_MS = 1000;   // the least wall-clock silence drawn as a gap in the plots
// Colours of the component ratio curves, by position; their names come with every status
// (StatusPoint.component_residuals, from libfdi's component table).
const RATIO_COLORS = ['#1f77b4', '#ff7f0e', '#2ca02c', '#9467bd', '#8c564b', '#e377c2', '#17becf', '#bcbd22'];
const ratioColor = k => RATIO_COLORS[k % RATIO_COLORS.length];
const ISA_LABELS = {
  unacknowledged: 'Unacknowledged',
  acknowledged: 'Acknowledged',
  cleared_unacknowledged: 'Cleared (unacknowledged)',
  cleared: 'Cleared',
};

const state = {
  alarms: new Map(),      // alarm_id -> AlarmEntry
  pendingAcks: new Set(), // alarm ids with a POST in flight
  status: null,           // the latest StatusPoint
  monitorLive: true,
  statusCount: 0,         // status events received (not counting snapshot trends)
  lastSnapshotAt: null,   // performance.now() of the latest snapshot
  vehicleFilter: null,    // vehicle id from a tile click, or null
  session: null,          // GET /api/session: {login, user}; with a login, acks are the user's
  windowS: 120,
  platoon: null,          // the platoon asked for (?platoon=P, a fleet row's click), or null: the default
  shownPlatoon: null,     // the platoon the server feeds this page (the snapshot's platoon)
  fleet: null,            // the latest Fleet (every platoon heard: /api/fleet, `fleet` events)
  events: null,           // the EventSource
  viewMode: 'auto',       // plots: one per residual and vehicle; compact: grouped and heat map
  drillStartedAt: null,   // performance.now() of the latest platoon switch (for tests)
};

// Above this many vehicles the plots are compact in view mode 'auto' (issue #14): one plot of
// every |r|/TA, and the heat map instead of one ratio plot per vehicle.
const COMPACT_ABOVE = 20;

// Rolling columnar buffers behind the plots; one entry per StatusPoint.
const buf = {
  shape: null,   // "vehicles|r1,r2,..|R1 front IR,..": rebuild plots when it changes
  x: [], dStar: [], dHi: [], dLo: [], ones: [],
  spacing: [],   // [j][i]
  res: [],       // [c][i]
  thr: [],       // [c][i]
  negThr: [],    // [c][i]
  ratio: [],     // [v][k][i]
  vehicleIds: [],
  residualNames: [],
  ratioNames: [], // [k], "R1 front IR", ... (from the status)
};

const plots = {};  // name -> uPlot
const dirty = { plots: false, alarms: false, tiles: false, header: false, network: false, fleet: false };
let frameRequested = false;

// ---------------------------------------------------------------------------------------------
// Small helpers

const isNum = v => typeof v === 'number' && Number.isFinite(v);
const fmt = (v, digits = 3) => (isNum(v) ? v.toFixed(digits) : '—');
const numOrNull = v => (isNum(v) ? v : null);

/** Creates an element with text content (never HTML) and optional class/attributes. */
function el(tag, { text, cls, attrs } = {}) {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text !== undefined && text !== null) e.textContent = String(text);
  if (attrs) for (const [k, v] of Object.entries(attrs)) if (v !== undefined && v !== null) e.setAttribute(k, String(v));
  return e;
}

let toastTimer = null;
/** Shows a short message in the #toast status line. */
function toast(message, kind = 'error') {
  const t = $('#toast');
  t.textContent = message;
  t.dataset.kind = kind;
  t.hidden = false;
  clearTimeout(toastTimer);
  toastTimer = setTimeout(() => { t.hidden = true; }, 6000);
}

/** Coalesces every redraw into one animation frame. */
function schedule(part) {
  dirty[part] = true;
  if (frameRequested) return;
  frameRequested = true;
  requestAnimationFrame(render);
}

function render() {
  frameRequested = false;
  if (dirty.header) { dirty.header = false; renderHeader(); }
  if (dirty.tiles) { dirty.tiles = false; renderTiles(); }
  if (dirty.network) { dirty.network = false; renderNetwork(); }
  if (dirty.alarms) { dirty.alarms = false; renderAlarms(); }
  if (dirty.fleet) { dirty.fleet = false; renderFleet(); }
  if (dirty.plots && !$('#live').hidden) { dirty.plots = false; renderPlots(); }
}

// ---------------------------------------------------------------------------------------------
// Header, connection and monitor badges

function setConnection(s) {
  const b = $('#connection');
  if (b.dataset.state === s) return;
  b.dataset.state = s;
  b.textContent = { connecting: 'connecting…', live: 'live', reconnecting: 'reconnecting…' }[s];
}

function setMonitor(live) {
  state.monitorLive = live !== false;
  const b = $('#monitor');
  b.dataset.state = state.monitorLive ? 'live' : 'silent';
  b.textContent = state.monitorLive ? 'monitor live' : 'monitor silent';
  $('#banner-monitor').hidden = state.monitorLive;
  $('#tiles').classList.toggle('monitor-silent', !state.monitorLive);
}

// The monitor run behind the status (issue #13): its id and start in the badge's title, and
// "warming up" while it decides nothing yet (after a start or a restart).
function renderMonitorRun(run) {
  const b = $('#monitor');
  if (!run || !run.id) return;
  const since = isNum(run.started_unix_ms) ? new Date(run.started_unix_ms).toLocaleTimeString() : '?';
  b.title = `FleetStatus from the RSU monitor: run ${run.id}, started ${since}` +
    (isNum(run.first_frame_t_s) && run.first_frame_t_s > 0 ? `, joined the platoon at t = ${run.first_frame_t_s.toFixed(1)} s` : '');
  if (state.monitorLive) b.textContent = run.warmed_up ? 'monitor live' : 'monitor warming up';
}

function renderHeader() {
  const s = state.status;
  renderMonitorRun(s?.monitor_run);
  $('#platoon-id').textContent = isNum(state.shownPlatoon) ? String(state.shownPlatoon) : '—';
  $('#sim-time').textContent = s && isNum(s.t_s) ? `${s.t_s.toFixed(1)} s` : '—';
  $('#frames').textContent = s && isNum(s.frames)
    ? (s.incomplete_frames ? `${s.frames} (${s.incomplete_frames} incomplete)` : String(s.frames)) : '—';
  $('#rejected').textContent = s && isNum(s.rejected_samples) ? String(s.rejected_samples) : '—';
}

// ---------------------------------------------------------------------------------------------
// Vehicle tiles

/** Largest valid ratio of a vehicle and which residual it is, or null. */
function worstRatio(vehicle) {
  let best = null;
  (vehicle.ratio ?? []).forEach((r, k) => {
    if (isNum(r) && (best === null || r > best.value)) best = { value: r, k };
  });
  return best;
}

/** The component residuals a status names ({name, label}), in the order of its ratios. */
function componentResiduals(s) {
  return (s?.component_residuals ?? []).map(r => ({ name: String(r?.name ?? '?'), label: String(r?.label ?? '') }));
}

function renderTiles() {
  const box = $('#tiles');
  const vehicles = state.status?.vehicles ?? [];
  // Reuse tiles by vehicle id, so a click target survives a refresh.
  const existing = new Map($$('.vehicle-tile', box).map(t => [t.dataset.vehicle, t]));
  const keep = new Set();
  vehicles.forEach((v, i) => {
    const id = String(v?.id ?? i);
    keep.add(id);
    let tile = existing.get(id);
    if (!tile) {
      tile = el('div', { cls: 'vehicle-tile', attrs: { role: 'button', tabindex: '0', 'data-vehicle': id } });
      tile.append(el('span', { cls: 'name' }), el('span', { cls: 'worst' }), el('span', { cls: 'net' }),
        el('span', { cls: 'state' }));
      tile.addEventListener('click', () => toggleVehicleFilter(Number(id)));
      tile.addEventListener('keydown', ev => {
        if (ev.key === 'Enter' || ev.key === ' ') { ev.preventDefault(); toggleVehicleFilter(Number(id)); }
      });
      box.append(tile);
    }
    const st = ['OK', 'WARN', 'ERROR', 'STALE'].includes(v?.state) ? v.state : 'STALE';
    tile.dataset.state = st;
    tile.classList.toggle('selected', state.vehicleFilter === Number(id));
    tile.children[0].textContent = `v${id}${Number(id) === 0 ? ' · leader' : ''}`;
    const w = worstRatio(v ?? {});
    const r = componentResiduals(state.status)[w?.k];
    tile.children[1].textContent = w ? `${w.value.toFixed(2)} (${r?.name ?? '?'})` : '—';
    const net = v?.net ?? {};
    tile.children[2].textContent = `loss ${fmt(net.loss_pct, 1)} % · ${fmt(net.p50_ms, 2)} ms`;
    tile.children[3].textContent = st;
    tile.title = `${w ? `worst component ratio ${r ? `${r.name} ${r.label}` : '?'}: ${w.value.toFixed(3)}` : 'no valid ratio'}\n`
      + `samples lost ${fmt(net.loss_pct, 2)} %, one-way latency p50 ${fmt(net.p50_ms, 2)} ms, p99 ${fmt(net.p99_ms, 2)} ms`
      + ` over the last ${fmt(state.status?.network?.window_s, 0)} s`;
  });
  for (const [id, tile] of existing) if (!keep.has(id)) tile.remove();
  // Keep DOM order = status order.
  vehicles.forEach((v, i) => { const t = box.querySelector(`[data-vehicle="${CSS.escape(String(v?.id ?? i))}"]`); if (t) box.append(t); });
  renderHeatmap();
}

// ---------------------------------------------------------------------------------------------
// Heat map: |R_k|/threshold of every vehicle (rows) and component residual (columns), now; the
// compact view of a large platoon, where one plot per vehicle would not fit (issue #14).

/** Cell colour of a ratio: green far below the threshold, through amber, red at and above 1. */
function heatColor(r) {
  if (!isNum(r)) return '';
  const x = Math.max(0, Math.min(1, r));
  return r >= 1 ? 'hsl(0 75% 45%)' : `hsl(${Math.round(120 * (1 - x))} 65% ${Math.round(88 - 30 * x)}%)`;
}

let heatShape = null;
function renderHeatmap() {
  const table = $('#heatmap');
  const s = state.status;
  const names = componentResiduals(s);
  const vehicles = s?.vehicles ?? [];
  const shape = `${vehicles.map((v, i) => v?.id ?? i).join(',')}|${names.map(n => n.name).join(',')}`;
  if (shape !== heatShape) {
    heatShape = shape;
    const head = el('tr');
    head.append(el('th', { text: 'vehicle' }), ...names.map(n => el('th', { cls: 'num', text: n.name, attrs: { title: n.label } })));
    table.tHead.replaceChildren(head);
    table.tBodies[0].replaceChildren(...vehicles.map((v, i) => {
      const id = String(v?.id ?? i);
      const tr = el('tr', { cls: 'heat-row', attrs: { 'data-vehicle': id } });
      tr.append(el('th', { text: `v${id}` }), ...names.map((n, k) => el('td', { cls: 'heat', attrs: { 'data-k': k } })));
      tr.addEventListener('click', () => toggleVehicleFilter(Number(id)));
      return tr;
    }));
  }
  const rows = table.tBodies[0].rows;
  vehicles.forEach((v, i) => {
    const tr = rows[i];
    if (!tr) return;
    tr.dataset.state = ['OK', 'WARN', 'ERROR', 'STALE'].includes(v?.state) ? v.state : 'STALE';
    tr.classList.toggle('selected', state.vehicleFilter === Number(tr.dataset.vehicle));
    names.forEach((n, k) => {
      const td = tr.cells[k + 1];
      const r = v?.ratio?.[k];
      const text = isNum(r) ? r.toFixed(2) : '—';
      if (td.textContent === text) return;
      td.textContent = text;
      td.dataset.ratio = isNum(r) ? String(r) : '';
      td.dataset.over = String(isNum(r) && r >= 1);
      td.style.background = heatColor(r);
      td.title = `v${tr.dataset.vehicle} ${n.name} ${n.label}: |R|/threshold ${isNum(r) ? r.toFixed(3) : 'not valid'}`;
    });
  });
}

// ---------------------------------------------------------------------------------------------
// Fleet: every platoon the console hears (each from its monitor's FleetStatus, Fleet in
// API.md), with its alarms counted here from the board; a row's click drills down to it.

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

function renderFleet() {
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
      el('td', { cls: 'monitor-cell', text: monitorText, attrs: { title: st?.monitor_run ? `monitor run ${st.monitor_run}` : null } }),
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
}

/** Drill-down: the rest of the page follows platoon `p` (the URL says which: ?platoon=p). */
function selectPlatoon(p) {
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

// ---------------------------------------------------------------------------------------------
// Network panel: each vehicle's sample stream as the monitor receives it (FleetStatus,
// NetworkStats); loss and latency over the monitor's window, counts over the run.

const count = v => (isNum(v) ? String(v) : '—');

function renderNetwork() {
  const s = state.status;
  const n = s?.network ?? null;
  $('#network-window').textContent = n && isNum(n.window_s) ? `loss and latency over the last ${fmt(n.window_s, 0)} s of the monitor` : '';
  $('#network-method').textContent = n?.latency_method ? `latency: ${n.latency_method}` : '';
  const frames = $('#network-frames');
  if (n && isNum(n.window_frames)) {
    const pct = n.window_frames > 0 ? (100 * n.window_incomplete_frames) / n.window_frames : null;
    frames.textContent = `incomplete frames: ${n.window_incomplete_frames} of ${n.window_frames} in the window (${fmt(pct, 2)} %)`
      + ` · ${count(s.incomplete_frames)} of ${count(s.frames)} in the run · ${count(n.bridged_samples)} samples bridged`;
    frames.dataset.windowIncomplete = String(n.window_incomplete_frames);
    frames.dataset.incomplete = String(s.incomplete_frames ?? '');
  } else {
    frames.textContent = '—';
  }
  const rows = (s?.vehicles ?? []).map((v, i) => {
    const id = String(v?.id ?? i);
    const net = v?.net ?? {};
    const tr = el('tr', { cls: 'network-row', attrs: { 'data-vehicle': id, 'data-lossy': String(isNum(net.loss_pct) && net.loss_pct > 0) } });
    const cell = (col, text) => el('td', { cls: col === 'vehicle' ? '' : 'num', text, attrs: { 'data-col': col } });
    tr.append(
      cell('vehicle', `v${id}`),
      cell('loss', fmt(net.loss_pct, 2)),
      cell('p50', fmt(net.p50_ms, 2)),
      cell('p99', fmt(net.p99_ms, 2)),
      cell('late', count(net.late)),
      cell('duplicate', count(net.duplicate)),
      cell('lost', count(net.lost)),
      cell('received', count(net.received)),
      cell('restarts', count(net.restarts)),
    );
    return tr;
  });
  $('#network tbody').replaceChildren(...rows);
}

function toggleVehicleFilter(id) {
  state.vehicleFilter = state.vehicleFilter === id ? null : id;
  const chip = $('#filter-vehicle');
  chip.hidden = state.vehicleFilter === null;
  chip.textContent = state.vehicleFilter === null ? '' : `vehicle v${state.vehicleFilter} ✕`;
  schedule('tiles');
  schedule('alarms');
}

// ---------------------------------------------------------------------------------------------
// Alarm list

const notAcked = a => a.isa_state === 'unacknowledged' || a.isa_state === 'cleared_unacknowledged';

/** Whether an alarm concerns a vehicle: its own alarms, or a spacing it borders (d_j: j, j+1). */
function concernsVehicle(a, v) {
  if (a.vehicle === v) return true;
  return !(a.vehicle >= 0) && isNum(a.spacing) && a.spacing >= 0 && (a.spacing === v || a.spacing + 1 === v);
}

function alarmFilter() {
  const mode = $('#filter-state').value;
  const levels = new Set($$('input.filter-level:checked').map(c => c.value));
  const text = $('#filter-text').value.trim().toLowerCase();
  const platoon = $('#filter-platoon').value === 'shown' ? state.shownPlatoon : null;
  return a => {
    if (isNum(platoon) && a.platoon !== platoon) return false;
    if (mode === 'attention' && a.isa_state === 'cleared') return false;
    if (mode === 'active' && !(a.active ?? (a.isa_state === 'unacknowledged' || a.isa_state === 'acknowledged'))) return false;
    if (!levels.has(a.level)) return false;
    if (state.vehicleFilter !== null && !concernsVehicle(a, state.vehicleFilter)) return false;
    if (text) {
      const hay = `${a.alarm_id ?? ''} ${a.component ?? ''} ${a.message ?? ''}`.toLowerCase();
      if (!hay.includes(text)) return false;
    }
    return true;
  };
}

/** Unacknowledged first, then newest (t_s, then wall clock) first. */
function compareAlarms(a, b) {
  const u = Number(notAcked(b)) - Number(notAcked(a));
  if (u) return u;
  const t = (numOrNull(b.t_s) ?? -Infinity) - (numOrNull(a.t_s) ?? -Infinity);
  if (t) return t;
  return (numOrNull(b.changed_unix_ms) ?? 0) - (numOrNull(a.changed_unix_ms) ?? 0);
}

function alarmRow(a) {
  const tr = el('tr', { cls: 'alarm-row', attrs: {
    'data-alarm-id': a.alarm_id, 'data-isa-state': a.isa_state, 'data-severity': a.severity, 'data-level': a.level } });
  tr.append(
    el('td', { cls: 'sev', attrs: { title: a.severity ?? '' } }),
    el('td', { cls: 'isa', text: ISA_LABELS[a.isa_state] ?? a.isa_state ?? '—' }),
    el('td', { cls: 'num', text: fmt(a.t_s, 2) }),
    el('td', { text: a.level ?? '—' }),
    el('td', { cls: 'mono', text: a.alarm_id }),
    el('td', { text: isNum(a.spacing) && a.spacing >= 0 ? `d${a.spacing}` : '—' }),
    el('td', { text: isNum(a.vehicle) && a.vehicle >= 0 ? `v${a.vehicle}` : '—' }),
    el('td', { text: a.component || '—' }),
    el('td', { cls: 'msg', text: a.message || '', attrs: { title: a.ack_operator ? `acknowledged by ${a.ack_operator}` : null } }),
  );
  const td = el('td');
  if (!a.acknowledged && notAcked(a)) {
    const btn = el('button', { cls: 'ack', text: 'Acknowledge', attrs: { type: 'button', 'data-alarm-id': a.alarm_id } });
    btn.disabled = state.pendingAcks.has(a.alarm_id);
    td.append(btn);
  } else if (a.ack_operator) {
    td.append(el('span', { cls: 'hint', text: `✓ ${a.ack_operator}` }));
  }
  tr.append(td);
  return tr;
}

function renderAlarms() {
  const all = Array.from(state.alarms.values());
  const shown = all.filter(alarmFilter()).sort(compareAlarms);
  const frag = document.createDocumentFragment();
  for (const a of shown) frag.append(alarmRow(a));
  $('#alarms tbody').replaceChildren(frag);
  $('#alarms-empty').hidden = shown.length > 0;
  const open = all.filter(notAcked).length;
  $('#alarm-count').textContent = `${shown.length} shown of ${all.length} · ${open} unacknowledged`;
}

function putAlarm(a) {
  if (!a || typeof a.alarm_id !== 'string') return;
  state.alarms.set(a.alarm_id, a);
  schedule('alarms');
  schedule('fleet');
}

async function acknowledge(id) {
  if (state.pendingAcks.has(id)) return;
  state.pendingAcks.add(id);
  schedule('alarms');
  // Logged in, the server takes the session's operator: the body names none.
  const body = state.session?.login ? {} : { operator: $('#operator').value.trim() || 'operator' };
  try {
    const res = await fetch(`/api/alarms/${encodeURIComponent(id)}/ack`, {
      method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body),
    });
    if (res.status === 401) { toLogin(); return; }
    const answer = await res.json().catch(() => null);
    if (!res.ok) throw new Error(answer?.error ?? `HTTP ${res.status}`);
    putAlarm(answer);
    toast(`acknowledged ${id}`, 'info');
  } catch (e) {
    toast(`acknowledge ${id}: ${e.message}`);
  } finally {
    state.pendingAcks.delete(id);
    schedule('alarms');
  }
}

// ---------------------------------------------------------------------------------------------
// Plots (uPlot)

const hasUPlot = () => typeof window.uPlot === 'function';
// The y axis as wide as its longest tick label (a fixed width clips "-0.025").
const yAxisWidth = (u, values) =>
  Math.max(40, 14 + 7 * Math.max(0, ...(values ?? []).map(v => String(v ?? '').length)));
const palette = (i, n) => `hsl(${Math.round((360 * i) / Math.max(n, 1))} 65% 42%)`;

function resetBuffers(names, vehicleIds, ratioNames) {
  const n = vehicleIds.length;
  const m = Math.max(n - 1, 0);
  Object.assign(buf, {
    shape: `${vehicleIds.join(',')}|${names.join(',')}|${ratioNames.join(',')}`,
    x: [], dStar: [], dHi: [], dLo: [], ones: [],
    spacing: Array.from({ length: m }, () => []),
    res: names.map(() => []), thr: names.map(() => []), negThr: names.map(() => []),
    ratio: vehicleIds.map(() => ratioNames.map(() => [])),
    vehicleIds, residualNames: names, ratioNames, lastReceived: null, dtUsual: null,
  });
}

const ratioNamesOf = s => componentResiduals(s).map(r => `${r.name} ${r.label}`.trim());
const shapeOf = s => `${(s.vehicles ?? []).map((v, i) => v?.id ?? i).join(',')}|${(s.residual_names ?? []).join(',')}|${ratioNamesOf(s).join(',')}`;

/** Appends one StatusPoint to the buffers; rebuilds the plots when n or the residuals changed. */
function appendPoint(s) {
  if (!s || !isNum(s.t_s)) return;
  if (buf.shape !== shapeOf(s)) {
    resetBuffers((s.residual_names ?? []).map(String), (s.vehicles ?? []).map((v, i) => v?.id ?? i), ratioNamesOf(s));
    buildPlots();
  }
  const last = buf.x.length ? buf.x[buf.x.length - 1] : -Infinity;
  if (s.t_s < last) { resetBuffers(buf.residualNames, buf.vehicleIds, buf.ratioNames); }  // clock went back: new run
  else if (s.t_s === last) return;                                      // same point twice
  // A wall-clock silence of over 1 s and 4 usual intervals (a console restart, a silent
  // monitor): a row of nulls between the two points, so that the plots show the gap instead of
  // a line across it.
  if (isNum(s.received_unix_ms) && isNum(buf.lastReceived) && buf.x.length) {
    const dt = s.received_unix_ms - buf.lastReceived;
    if (dt > Math.max(GAP_MS, 4 * (buf.dtUsual ?? dt))) {
      pushRow((buf.x[buf.x.length - 1] + s.t_s) / 2, null);
    } else {
      buf.dtUsual = buf.dtUsual === null ? dt : 0.9 * buf.dtUsual + 0.1 * dt;
    }
  }
  buf.lastReceived = s.received_unix_ms;
  pushRow(s.t_s, s);
  trimBuffers();
  schedule('plots');
}

/** Appends one row to every buffer: the values of StatusPoint `s`, or nulls (a gap). */
function pushRow(t, s) {
  buf.x.push(t);
  const d = s ? numOrNull(s.desired_spacing_m) : null;
  const band = s ? numOrNull(s.spacing_band_m) : null;
  buf.dStar.push(d);
  buf.dHi.push(d !== null && band !== null ? d + band : null);
  buf.dLo.push(d !== null && band !== null ? d - band : null);
  buf.ones.push(1);
  buf.spacing.forEach((a, j) => a.push(s ? numOrNull(s.spacing_m?.[j]) : null));
  buf.res.forEach((a, c) => {
    const th = s ? numOrNull(s.threshold?.[c]) : null;
    a.push(s ? numOrNull(s.residual?.[c]) : null);
    buf.thr[c].push(th);
    buf.negThr[c].push(th === null ? null : -th);
  });
  buf.ratio.forEach((rows, v) => rows.forEach((a, k) => a.push(s ? numOrNull(s.vehicles?.[v]?.ratio?.[k]) : null)));
}

/** Drops points older than RETAIN_S, in chunks so that the cost is amortised. */
function trimBuffers() {
  const cut = buf.x[buf.x.length - 1] - RETAIN_S;
  let k = 0;
  while (k < buf.x.length && buf.x[k] < cut) k++;
  if (k < 64 && k < buf.x.length / 4) return;
  const drop = a => a.splice(0, k);
  [buf.x, buf.dStar, buf.dHi, buf.dLo, buf.ones].forEach(drop);
  [buf.spacing, buf.res, buf.thr, buf.negThr].forEach(g => g.forEach(drop));
  buf.ratio.forEach(rows => rows.forEach(drop));
}

/** First index with x >= t (binary search). */
function firstIndexFrom(t) {
  let lo = 0; let hi = buf.x.length;
  while (lo < hi) { const mid = (lo + hi) >> 1; if (buf.x[mid] < t) lo = mid + 1; else hi = mid; }
  return lo;
}

function plotWidth(container) {
  return Math.max(200, Math.floor(container.clientWidth || container.parentElement?.clientWidth || 300));
}

function makePlot(name, container, title, series, height, yRange) {
  const opts = {
    title, width: plotWidth(container), height,
    legend: { show: name === 'spacings' },
    cursor: { drag: { x: false, y: false } },
    scales: {
      // Fixed window that ends at the newest point.
      x: { time: false, range: (u, min, max) => [Math.max(min, max - state.windowS), max] },
      y: yRange ? { range: yRange } : {},
    },
    axes: [{ label: name === 'spacings' ? 't [s]' : undefined, size: 30 }, { size: yAxisWidth }],
    series: [{ label: 't [s]' }, ...series],
  };
  const empty = [[], ...series.map(() => [])];
  const u = new window.uPlot(opts, empty, container);
  plots[name] = u;
  return u;
}

/** Ratio y range: at least [0, 1.2] so the threshold line is always in view. */
const ratioRange = (u, min, max) => [0, Math.max(1.2, isNum(max) ? Math.ceil(max * 1.1 * 2) / 2 : 1.2)];

/** Whether the plots are compact: grouped residuals, the heat map instead of per-vehicle ratios. */
const isCompact = () => state.viewMode === 'compact' || (state.viewMode === 'auto' && buf.vehicleIds.length > COMPACT_ABOVE);

function buildPlots() {
  for (const [name, u] of Object.entries(plots)) { u.destroy(); delete plots[name]; }
  const compact = isCompact();
  $('#residuals-title').firstChild.textContent = compact ? 'Residuals, grouped |r|/TA ' : 'Residuals ';
  $('#residuals-title .hint').textContent = compact ? 'every system residual over its adaptive threshold; 1 is the threshold' : 'r and ±TA';
  $('#ratios-title').hidden = compact;
  renderRatioKey();
  const wide = $('#plot-spacings');
  const resBox = $('#plots-residuals');
  const ratioBox = $('#plots-ratios');
  wide.replaceChildren(); resBox.replaceChildren(); ratioBox.replaceChildren();
  $('#plots-empty').hidden = buf.vehicleIds.length > 0;
  if (!hasUPlot()) return;
  const m = buf.spacing.length;
  const band = { stroke: '#6b7280', width: 1, dash: [6, 4], points: { show: false } };
  makePlot('spacings', wide, null, [
    ...buf.spacing.map((_, j) => ({ label: `d${j}`, stroke: palette(j, m), width: 1.5, points: { show: false } })),
    { label: 'd*', stroke: '#374151', width: 1, points: { show: false } },
    { label: 'd*+band', ...band }, { label: 'd*−band', ...band },
  ], 260);
  if (compact) {
    // One plot of every residual (issue #14: residuals grouped), and no plot per vehicle: the
    // heat map above shows their ratios.
    const box = el('div', { cls: 'plot-cell plot-cell-wide' });
    resBox.append(box);
    const n = buf.residualNames.length;
    makePlot('residuals:grouped', box, `${n} residuals |r|/TA`, [
      ...buf.residualNames.map((name, c) => ({ label: name, stroke: palette(c, n), width: 1, points: { show: false } })),
      { label: 'threshold', stroke: '#dc2626', width: 1, dash: [5, 3], points: { show: false } },
    ], 220, ratioRange);
    schedule('plots');
    return;
  }
  buf.residualNames.forEach(name => {
    const box = el('div', { cls: 'plot-cell' });
    resBox.append(box);
    makePlot(`residual:${name}`, box, name, [
      { label: name, stroke: '#1d4ed8', width: 1.5, points: { show: false } },
      { label: '+TA', stroke: '#dc2626', width: 1, dash: [5, 3], points: { show: false } },
      { label: '−TA', stroke: '#dc2626', width: 1, dash: [5, 3], points: { show: false } },
    ], 150);
  });
  buf.vehicleIds.forEach(id => {
    const box = el('div', { cls: 'plot-cell' });
    ratioBox.append(box);
    makePlot(`ratios:v${id}`, box, `v${id}${id === 0 ? ' (leader)' : ''}`, [
      ...buf.ratioNames.map((label, k) => ({ label, stroke: ratioColor(k), width: 1.25, points: { show: false } })),
      { label: 'threshold', stroke: '#dc2626', width: 1, dash: [5, 3], points: { show: false } },
    ], 150, ratioRange);
  });
  schedule('plots');
}

/** Pushes the window's slice of the buffers into every plot (once per frame at most). */
function renderPlots() {
  if (!hasUPlot() || !buf.x.length) return;
  const i0 = firstIndexFrom(buf.x[buf.x.length - 1] - state.windowS);
  const sl = a => a.slice(i0);
  const x = sl(buf.x);
  plots.spacings?.setData([x, ...buf.spacing.map(sl), sl(buf.dStar), sl(buf.dHi), sl(buf.dLo)]);
  if (plots['residuals:grouped']) {
    const over = (r, t) => (r === null || t === null || !(t > 0) ? null : Math.abs(r) / t);
    plots['residuals:grouped'].setData([x, ...buf.res.map((a, c) => sl(a).map((r, i) => over(r, buf.thr[c][i0 + i]))), sl(buf.ones)]);
    return;
  }
  buf.residualNames.forEach((name, c) =>
    plots[`residual:${name}`]?.setData([x, sl(buf.res[c]), sl(buf.thr[c]), sl(buf.negThr[c])]));
  buf.vehicleIds.forEach((id, v) => plots[`ratios:v${id}`]?.setData([x, ...buf.ratio[v].map(sl), sl(buf.ones)]));
}

function resizePlots() {
  for (const u of Object.values(plots)) {
    const w = plotWidth(u.root.parentElement);
    if (Math.abs(w - u.width) > 1) u.setSize({ width: w, height: u.height });
  }
}

function renderRatioKey() {
  const key = $('#ratio-key');
  key.replaceChildren(...(buf.ratioNames ?? []).map((n, k) => {
    const s = el('span', { cls: 'key', text: n });
    s.style.setProperty('--c', ratioColor(k));
    return s;
  }));
}

// ---------------------------------------------------------------------------------------------
// Live data (SSE)

function onFleet(fleet) {
  if (!fleet || !Array.isArray(fleet.platoons)) return;
  state.fleet = fleet;
  schedule('fleet');
}

function onSnapshot(snap) {
  state.lastSnapshotAt = performance.now();
  state.shownPlatoon = isNum(snap?.platoon) ? snap.platoon : null;
  onFleet(snap?.fleet);
  state.alarms = new Map();
  for (const a of snap?.alarms ?? []) if (a && typeof a.alarm_id === 'string') state.alarms.set(a.alarm_id, a);
  // The plots: a snapshot that continues what the page has (a reconnection, or a restarted
  // console whose trend is short or empty) only appends; one whose clock ends before the
  // page's (a new run), or a fresh page, starts the plots again from the snapshot's trend.
  const points = [...(snap?.trend ?? []), snap?.status].filter(s => s && isNum(s.t_s));
  const haveData = buf.x.length > 0;
  const lastX = haveData ? buf.x[buf.x.length - 1] : -Infinity;
  const continues = haveData && (points.length === 0 || points[points.length - 1].t_s >= lastX);
  if (!continues) buf.shape = null;
  for (const s of points) if (!continues || s.t_s > lastX) appendPoint(s);
  if (points.length) state.status = points[points.length - 1];
  else if (!continues) state.status = null;
  if (!state.status && !haveData) { resetBuffers([], [], []); buildPlots(); }
  setMonitor(snap?.monitor?.live ?? true);
  setConnection('live');
  ['alarms', 'tiles', 'header', 'plots', 'network', 'fleet'].forEach(schedule);
}

function onStatus(s) {
  if (!s) return;
  state.statusCount++;
  state.status = s;
  appendPoint(s);
  schedule('tiles');
  schedule('header');
  schedule('network');
}

/** Parses an SSE message; a malformed one is reported once instead of throwing. */
function parse(ev) {
  try { return JSON.parse(ev.data); } catch (e) { console.warn('bad SSE data', ev.type, e); return null; }
}

function connect() {
  const es = new EventSource(state.platoon === null ? '/api/events' : `/api/events?platoon=${state.platoon}`);
  state.events = es;
  es.addEventListener('snapshot', ev => onSnapshot(parse(ev)));
  es.addEventListener('status', ev => onStatus(parse(ev)));
  es.addEventListener('alarm', ev => putAlarm(parse(ev)));
  es.addEventListener('monitor', ev => setMonitor(parse(ev)?.live));
  es.addEventListener('fleet', ev => onFleet(parse(ev)));
  es.addEventListener('error', () => {
    setConnection('reconnecting');
    // EventSource retries by itself unless the answer was not an event stream (e.g. 503, or
    // 401 once the session has ended: then to the login page).
    if (es.readyState === EventSource.CLOSED && state.events === es) {
      setTimeout(async () => { if (state.events === es && await checkSession()) connect(); }, 2000);
    }
  });
}

// ---------------------------------------------------------------------------------------------
// Session (a console started with --users needs a login; API.md)

function toLogin() { window.location.replace('/login.html'); }

/** Reads GET /api/session into state.session; false (and off to the login page) on 401. */
async function checkSession() {
  let res;
  try { res = await fetch('/api/session'); } catch { return true; }  // server down: retry later
  if (res.status === 401) { toLogin(); return false; }
  const body = await res.json().catch(() => null);
  if (!res.ok || !body) return true;
  state.session = body;
  const loggedIn = body.login === true && typeof body.user === 'string';
  $('#session').hidden = !loggedIn;
  $('.operator').hidden = loggedIn;
  if (loggedIn) $('#session-user').textContent = body.user;
  return true;
}

async function logout() {
  await fetch('/api/logout', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: '{}' }).catch(() => {});
  toLogin();
}

// ---------------------------------------------------------------------------------------------
// History view

/** datetime-local value (local time) -> Unix seconds, or null when empty. */
function localToUnix(value) {
  if (!value) return null;
  const ms = new Date(value).getTime();
  return Number.isFinite(ms) ? Math.floor(ms / 1000) : NaN;
}

async function loadHistory() {
  const err = $('#history-error');
  err.hidden = true;
  const q = new URLSearchParams();
  const since = localToUnix($('#history-since').value);
  const until = localToUnix($('#history-until').value);
  if (Number.isNaN(since) || Number.isNaN(until)) { err.textContent = 'invalid date'; err.hidden = false; return; }
  if (since !== null) q.set('since', String(since));
  if (until !== null) q.set('until', String(until));
  const level = $('#history-level').value;
  if (level !== 'all') q.set('level', level);
  const limit = $('#history-limit').value.trim();
  if (limit) q.set('limit', limit);
  const btn = $('#history-apply');
  btn.disabled = true;
  $('#history-count').textContent = 'loading…';
  try {
    const res = await fetch(`/api/history?${q}`);
    if (res.status === 401) { toLogin(); return; }
    const body = await res.json().catch(() => null);
    if (!res.ok) throw new Error(body?.error ?? `HTTP ${res.status}`);
    renderHistory(body?.rows ?? [], body?.truncated === true);
  } catch (e) {
    err.textContent = `history: ${e.message}`;
    err.hidden = false;
    $('#history-count').textContent = '';
  } finally {
    btn.disabled = false;
  }
}

function renderHistory(rows, truncated) {
  const frag = document.createDocumentFragment();
  for (const r of rows) {
    const tr = el('tr', { cls: 'history-row', attrs: { 'data-level': r?.level, 'data-alarm-id': r?.alarm_id } });
    const when = isNum(r?.received_unix_ms) ? new Date(r.received_unix_ms).toLocaleString() : '—';
    tr.append(
      el('td', { text: when }),
      el('td', { cls: 'num', text: fmt(r?.t_s, 2) }),
      el('td', { text: r?.event ?? '—' }),
      el('td', { text: r?.level ?? '—' }),
      el('td', { cls: 'mono', text: r?.alarm_id ?? '—' }),
      el('td', { text: isNum(r?.vehicle) && r.vehicle >= 0 ? `v${r.vehicle}` : '—' }),
      el('td', { text: r?.component || '—' }),
      el('td', { cls: 'msg', text: r?.message ?? '' }),
      el('td', { text: r?.acknowledged ? 'yes' : 'no' }),
    );
    frag.append(tr);
  }
  $('#history-table tbody').replaceChildren(frag);
  $('#history-count').textContent = `${rows.length} row${rows.length === 1 ? '' : 's'}${truncated ? ' (truncated)' : ''}`;
}

// ---------------------------------------------------------------------------------------------
// Wiring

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
}

main();
