// Heat map: |R_k|/threshold of every vehicle (rows) and component residual (columns), now; the
// compact view of a large platoon, where one plot per vehicle would not fit.

import { $, el, isNum } from './helpers.js';
import { state } from './state.js';
import { componentResiduals } from './status_point.js';
import { toggleVehicleFilter } from './vehicle_filter.js';

/** Cell colour of a ratio: green far below the threshold, through amber, red at and above 1. */
function heatColor(r) {
  if (!isNum(r)) return '';
  const x = Math.max(0, Math.min(1, r));
  return r >= 1 ? 'hsl(0 75% 45%)' : `hsl(${Math.round(120 * (1 - x))} 65% ${Math.round(88 - 30 * x)}%)`;
}

let heatShape = null;
export function renderHeatmap() {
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
