// Network panel: each vehicle's sample stream as the monitor receives it (FleetStatus,
// NetworkStats); loss and latency over the monitor's window, counts over the run.

import { $, el, fmt, isNum } from './helpers.js';
import { state } from './state.js';

const count = v => (isNum(v) ? String(v) : '—');
const signed = v => (isNum(v) ? (v > 0 ? '+' : '') + fmt(v, 2) : '—');

export function renderNetwork() {
  const s = state.status;
  const n = s?.network ?? null;
  $('#network-window').textContent = n && isNum(n.window_s) ? `loss and latency over the last ${fmt(n.window_s, 0)} s of the monitor` : '';
  $('#network-method').textContent = n?.latency_method ? `latency: ${n.latency_method}` : '';
  $('#network-clock').textContent = n && isNum(n.monitor_clock_offset_ms)
    ? `the monitor's host clock: ${signed(n.monitor_clock_offset_ms)} ms off the platoon clock (± ${fmt(n.monitor_clock_uncertainty_ms, 2)} ms)`
    : 'the platoon clock: not known to the monitor yet';
  $('#network-console-clock').textContent = n && isNum(n.console_clock_offset_ms)
    ? `this console's host clock: ${signed(n.console_clock_offset_ms)} ms off the platoon clock (± ${fmt(n.console_clock_uncertainty_ms, 2)} ms; the history's times are this host's)`
    : '';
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
    const clock = v?.clock ?? {};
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
      cell('host-clock', signed(clock.host_offset_ms)),
      cell('clock-uncertainty', fmt(clock.uncertainty_ms, 2)),
      cell('round-trip', fmt(clock.round_trip_ms, 2)),
    );
    return tr;
  });
  $('#network tbody').replaceChildren(...rows);
}
