// History view: the stored alarm events (GET /api/history), by time range and level.

import { $, componentText, el, fmt, isNum } from './helpers.js';
import { toLogin } from './session.js';

/** datetime-local value (local time) -> Unix seconds, or null when empty. */
function localToUnix(value) {
  if (!value) return null;
  const ms = new Date(value).getTime();
  return Number.isFinite(ms) ? Math.floor(ms / 1000) : NaN;
}

export async function loadHistory() {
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
      el('td', { text: componentText(r) }),
      el('td', { cls: 'msg', text: r?.message ?? '' }),
      el('td', { text: r?.acknowledged ? 'yes' : 'no' }),
    );
    frag.append(tr);
  }
  $('#history-table tbody').replaceChildren(frag);
  $('#history-count').textContent = `${rows.length} row${rows.length === 1 ? '' : 's'}${truncated ? ' (truncated)' : ''}`;
}
