// Vehicle tiles: one per vehicle, its state, worst component ratio and network figures.

import { $, $$, el, fmt, isNum } from './helpers.js';
import { renderHeatmap } from './heatmap.js';
import { state } from './state.js';
import { componentResiduals } from './status_point.js';
import { toggleVehicleFilter } from './vehicle_filter.js';

/** Largest valid ratio of a vehicle and which residual it is, or null. */
function worstRatio(vehicle) {
  let best = null;
  (vehicle.ratio ?? []).forEach((r, k) => {
    if (isNum(r) && (best === null || r > best.value)) best = { value: r, k };
  });
  return best;
}

export function renderTiles() {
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
