// A motorway's road (GET /api/motorway, API.md): its RSUs with their coverage, and every
// platoon's vehicles where the motorway file puts them at the time of the platoon's latest
// status, coloured by the RSU responsible for it (named beside the platoon).

import { $, isNum } from './helpers.js';
import { state } from './state.js';

const SVG = 'http://www.w3.org/2000/svg';
const RSU_COLORS = ['#2563eb', '#d97706', '#059669', '#7c3aed', '#db2777', '#0891b2'];
let road = null;

/** Fetches the road once; a console without one (null) shows no strip. */
export async function loadRoad() {
  try {
    const r = await fetch('/api/motorway', { credentials: 'same-origin' });
    if (!r.ok) return;
    road = await r.json();
    if (!road) return;
    $('#road-card').hidden = false;
    renderRoad();
  } catch { /* no road: nothing to draw */ }
}

/** Where vehicle i of platoon p is at t [m] (MotorwayPlatoon::PositionAt). */
export function positionAt(p, i, t) {
  let s = p.start_m;
  let from = 0;
  for (const seg of p.speed) {
    const until = seg.until_s === null ? t : Math.min(seg.until_s, t);
    if (until > from) s += seg.speed_m_s * (until - from);
    if (seg.until_s === null || seg.until_s >= t) break;
    from = seg.until_s;
  }
  return s - p.gap_m * i;
}

function node(tag, attrs, text) {
  const e = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
  if (text !== undefined) e.textContent = text;
  return e;
}

export function renderRoad() {
  if (!road) return;
  const W = 1000, left = 110, rowH = 18, top = 30;
  const H = top + rowH * road.platoons.length + 6;
  const x = m => left + (Math.min(Math.max(m, 0), road.road_length_m) / road.road_length_m) * (W - left - 10);
  const color = name => RSU_COLORS[Math.max(0, road.rsus.findIndex(r => r.name === name)) % RSU_COLORS.length];
  const svg = node('svg', { viewBox: `0 0 ${W} ${H}`, width: '100%', role: 'img',
    'aria-label': `motorway ${road.name}: ${road.rsus.length} RSUs, ${road.platoons.length} platoons` });
  svg.append(node('line', { x1: x(0), x2: x(road.road_length_m), y1: top - 6, y2: top - 6, class: 'road-line' }));
  for (const r of road.rsus) {
    const x0 = x(r.position_m - r.range_m);
    svg.append(node('rect', { x: x0, y: 14, width: x(r.position_m + r.range_m) - x0, height: H - 14,
      class: 'coverage', fill: color(r.name), 'data-rsu': r.name }));
    svg.append(node('line', { x1: x(r.position_m), x2: x(r.position_m), y1: 12, y2: H, class: 'rsu-mark' }));
    svg.append(node('text', { x: x(r.position_m), y: 10, class: 'rsu-name', 'text-anchor': 'middle' }, r.name));
  }
  const statusOf = new Map((state.fleet?.platoons ?? []).map(p => [p.platoon, p.status]));
  road.platoons.forEach((p, k) => {
    const st = statusOf.get(p.platoon);
    const y = top + rowH * k + rowH / 2;
    const g = node('g', { class: 'road-platoon', 'data-platoon': p.platoon, 'data-rsu': st?.rsu ?? '' });
    g.append(node('text', { x: 4, y: y + 4, class: 'road-platoon-name' }, `p${p.platoon}${st?.rsu ? ` · ${st.rsu}` : ''}`));
    if (isNum(st?.t_s)) {
      g.setAttribute('data-leader-m', positionAt(p, 0, st.t_s).toFixed(1));
      for (let i = 0; i < p.vehicles; i++) {
        g.append(node('circle', { cx: x(positionAt(p, i, st.t_s)), cy: y, r: i === 0 ? 4.5 : 3,
          fill: st.rsu ? color(st.rsu) : '#6b7280', class: i === 0 ? 'leader' : 'follower' }));
      }
    }
    svg.append(g);
  });
  $('#road').replaceChildren(svg);
}
