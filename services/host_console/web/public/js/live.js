// Live data (SSE): the snapshot, then status, alarm, monitor and fleet events of the platoon
// shown.

import { putAlarm } from './alarms.js';
import { setConnection, setMonitor } from './header.js';
import { isNum } from './helpers.js';
import { appendPoint, buf, buildPlots, resetBuffers } from './plots.js';
import { schedule } from './scheduler.js';
import { checkSession } from './session.js';
import { state } from './state.js';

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

export function connect() {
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
