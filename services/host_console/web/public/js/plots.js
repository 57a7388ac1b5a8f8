// Plots (uPlot): spacings, residuals with their thresholds and each vehicle's component
// ratios, from rolling columnar buffers of the StatusPoints.

import { $, el, isNum, numOrNull } from './helpers.js';
import { schedule } from './scheduler.js';
import { state } from './state.js';
import { componentResiduals } from './status_point.js';

const RETAIN_S = 330;  // kept history: the widest window (300 s) plus a margin
const GAP_MS = 1000;   // the least wall-clock silence drawn as a gap in the plots
// Colours of the component ratio curves, by position; their names come with every status
// (StatusPoint.component_residuals, from libfdi's component table).
const RATIO_COLORS = ['#1f77b4', '#ff7f0e', '#2ca02c', '#9467bd', '#8c564b', '#e377c2', '#17becf', '#bcbd22'];
const ratioColor = k => RATIO_COLORS[k % RATIO_COLORS.length];

// Above this many vehicles the plots are compact in view mode 'auto': one plot of
// every |r|/TA, and the heat map instead of one ratio plot per vehicle.
const COMPACT_ABOVE = 20;

// Rolling columnar buffers behind the plots; one entry per StatusPoint.
export const buf = {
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
  // A motorway's: the RSU responsible at the newest point, and each handover seen, {t, from, to}
  // (a status from another RSU than the one before), drawn on every plot.
  rsu: '', handovers: [],
};

export const plots = {};  // name -> uPlot

export const hasUPlot = () => typeof window.uPlot === 'function';
// The y axis as wide as its longest tick label (a fixed width clips "-0.025").
const yAxisWidth = (u, values) =>
  Math.max(40, 14 + 7 * Math.max(0, ...(values ?? []).map(v => String(v ?? '').length)));
const palette = (i, n) => `hsl(${Math.round((360 * i) / Math.max(n, 1))} 65% 42%)`;

export function resetBuffers(names, vehicleIds, ratioNames) {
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
export function appendPoint(s) {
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
  if (s.rsu && buf.rsu && s.rsu !== buf.rsu) {
    buf.handovers.push({ t: s.t_s, from: buf.rsu, to: s.rsu });
    $('#plot-spacings').dataset.handovers = buf.handovers.map(h => `${h.from}>${h.to}@${h.t.toFixed(2)}`).join(' ');
  }
  if (s.rsu) buf.rsu = s.rsu;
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
  buf.handovers = buf.handovers.filter(h => h.t >= cut);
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

// A handover: a dashed vertical line at its time (and, on the spacings plot, the next RSU's name).
function drawHandovers(u, labelled) {
  const { ctx, bbox } = u;
  for (const h of buf.handovers) {
    const x = u.valToPos(h.t, 'x', true);
    if (!(x >= bbox.left && x <= bbox.left + bbox.width)) continue;
    ctx.save();
    ctx.strokeStyle = '#7c3aed';
    ctx.setLineDash([4, 3]);
    ctx.beginPath();
    ctx.moveTo(x, bbox.top);
    ctx.lineTo(x, bbox.top + bbox.height);
    ctx.stroke();
    if (labelled) {
      ctx.fillStyle = '#7c3aed';
      ctx.font = `${Math.round(11 * devicePixelRatio)}px sans-serif`;
      ctx.fillText(`→ ${h.to}`, x + 3, bbox.top + 12 * devicePixelRatio);
    }
    ctx.restore();
  }
}

function makePlot(name, container, title, series, height, yRange) {
  const opts = {
    title, width: plotWidth(container), height,
    hooks: { draw: [u => drawHandovers(u, name === 'spacings')] },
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
export const isCompact = () => state.viewMode === 'compact' || (state.viewMode === 'auto' && buf.vehicleIds.length > COMPACT_ABOVE);

export function buildPlots() {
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
    // One plot of every residual (the residuals grouped), and no plot per vehicle: the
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
export function renderPlots() {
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

export function resizePlots() {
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
