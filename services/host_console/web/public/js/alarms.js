// Alarm list: the board's alarms (ISA-18.2 states), filtered and sorted, and their
// acknowledgement.

import { $, $$, componentText, el, fmt, isNum, numOrNull, toast } from './helpers.js';
import { schedule } from './scheduler.js';
import { toLogin } from './session.js';
import { state } from './state.js';
import { concernsVehicle } from './vehicle_filter.js';

const ISA_LABELS = {
  unacknowledged: 'Unacknowledged',
  acknowledged: 'Acknowledged',
  cleared_unacknowledged: 'Cleared (unacknowledged)',
  cleared: 'Cleared',
};

export const notAcked = a => a.isa_state === 'unacknowledged' || a.isa_state === 'cleared_unacknowledged';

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
    el('td', { text: componentText(a) }),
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

export function renderAlarms() {
  const all = Array.from(state.alarms.values());
  const shown = all.filter(alarmFilter()).sort(compareAlarms);
  const frag = document.createDocumentFragment();
  for (const a of shown) frag.append(alarmRow(a));
  $('#alarms tbody').replaceChildren(frag);
  $('#alarms-empty').hidden = shown.length > 0;
  const open = all.filter(notAcked).length;
  $('#alarm-count').textContent = `${shown.length} shown of ${all.length} · ${open} unacknowledged`;
}

export function putAlarm(a) {
  if (!a || typeof a.alarm_id !== 'string') return;
  state.alarms.set(a.alarm_id, a);
  schedule('alarms');
  schedule('fleet');
}

export async function acknowledge(id) {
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
