#!/usr/bin/env node
// The web console of a fleet in headless Chromium: P platoons × N vehicles from
// one monitor, one platoon of them faulty.
//
//   node tests/web/console_fleet.mjs --url http://127.0.0.1:8080/ --platoons 10 --vehicles 20 \
//        --faulty 4 --seconds 10 --artifacts out/web
//
// Checks the fleet list (one row a platoon, each monitor live, only the faulty platoon with
// alarms), measures the page with every platoon's statuses flowing (event-loop lag, long tasks,
// frames per second), drills down to the faulty platoon (its tiles, heat map, alarms and plots;
// the time it takes), switches to the compact view and back, and reopens the drilled-down URL.
// Prints every figure as JSON; exits 0 when all checks pass, 1 naming the failed one.

import fs from 'node:fs';
import path from 'node:path';

import { fail, instrumentPage, launchChromium, makeSteps, parseArgs, pct, round } from './e2e_lib.mjs';

const LIMITS = { lagP95Ms: 150, longTaskMaxMs: 500, drillDownMs: 2000 };

const { opts, usage } = parseArgs(process.argv.slice(2), {
  name: 'console_fleet',
  required: ['url', 'platoons', 'vehicles', 'faulty', 'seconds', 'artifacts'],
  usageLine: 'node console_fleet.mjs --url URL --platoons P --vehicles N --faulty F --seconds S --artifacts DIR',
});
for (const k of ['platoons', 'vehicles', 'faulty', 'seconds']) {
  opts[k] = Number(opts[k]);
  if (!Number.isInteger(opts[k]) && k !== 'seconds') usage(`--${k}: expected an integer`);
}
if (!(opts.platoons >= 2) || !(opts.vehicles >= 2) || !(opts.seconds > 0)) usage('expected --platoons >= 2, --vehicles >= 2, --seconds > 0');
if (!(opts.faulty >= 0 && opts.faulty < opts.platoons)) usage('--faulty: one of the platoons 0..P-1');
fs.mkdirSync(opts.artifacts, { recursive: true });

const summary = { ok: false, url: opts.url, platoons: opts.platoons, vehicles: opts.vehicles, faulty: opts.faulty, steps_ms: {} };
const pageErrors = [];
let browser = null;
let page = null;
const { step } = makeSteps({ summary, pageErrors, artifacts: opts.artifacts, shot: 'web_console_fleet_failure.png', state: () => ({ browser, page }) });

/** The fleet table as the page shows it. */
const fleetRows = () => page.evaluate(() => Array.from(document.querySelectorAll('#fleet tr.fleet-row')).map(r => ({
  platoon: Number(r.dataset.platoon), monitor: r.dataset.monitor, severity: r.dataset.severity,
  selected: r.dataset.selected === 'true',
  unacknowledged: Number(r.querySelector('td[data-col=unacknowledged]').textContent),
  vehicles: r.querySelector('td.vehicles').textContent,
})));

async function main() {
  browser = await launchChromium();
  page = await browser.newPage({ viewport: { width: 1600, height: 1000 } });
  page.on('pageerror', e => pageErrors.push(`pageerror: ${e.message}`));
  page.on('console', m => { if (m.type() === 'error') pageErrors.push(`console.error: ${m.text()}`); });
  await page.addInitScript(instrumentPage);
  console.log(`open ${opts.url}`);
  await page.goto(opts.url, { waitUntil: 'domcontentloaded', timeout: 30000 });

  await step('1 the fleet lists every platoon with a live monitor', async () => {
    await page.waitForFunction(n => {
      const rows = Array.from(document.querySelectorAll('#fleet tr.fleet-row'));
      return rows.length === n && rows.every(r => r.dataset.monitor === 'live' || r.dataset.monitor === 'warming');
    }, opts.platoons, { timeout: 40000 }).catch(async () => fail(`fleet rows: ${JSON.stringify(await fleetRows())}`));
    const rows = await fleetRows();
    const ids = rows.map(r => r.platoon).join(',');
    const want = Array.from({ length: opts.platoons }, (_, p) => p).join(',');
    if (ids !== want) fail(`platoons ${ids}, expected ${want}`);
    if (await page.isHidden('#fleet-card')) fail('the fleet card is hidden');
    summary.first_rows = rows.slice(0, 2);
  });

  await step('2 the page stays responsive with every platoon streaming', async () => {
    await page.evaluate(() => window.__perf.reset());
    const fleets0 = await page.evaluate(() => window.fdiConsole.fleet?.platoons?.length ?? 0);
    await page.waitForTimeout(opts.seconds * 1000);
    const m = await page.evaluate(() => {
      const p = window.__perf;
      return { lags: p.lags, longTasks: p.longTasks, frames: p.frames, since: p.since, now: performance.now(), noLongTask: !!p.noLongTask };
    });
    summary.measure = {
      seconds: opts.seconds, fleet_platoons: fleets0,
      event_loop_lag_ms: { p50: round(pct(m.lags, 50)), p95: round(pct(m.lags, 95)), max: round(Math.max(0, ...m.lags)) },
      long_tasks: { count: m.longTasks.length, max_ms: round(Math.max(0, ...m.longTasks)), supported: !m.noLongTask },
      fps: round(m.frames / ((m.now - m.since) / 1000)),
    };
    if (!(summary.measure.event_loop_lag_ms.p95 < LIMITS.lagP95Ms)) fail(`event-loop lag p95 ${summary.measure.event_loop_lag_ms.p95} ms >= ${LIMITS.lagP95Ms}`);
    if (!(summary.measure.long_tasks.max_ms < LIMITS.longTaskMaxMs)) fail(`longest task ${summary.measure.long_tasks.max_ms} ms >= ${LIMITS.longTaskMaxMs}`);
  });

  await step('3 only the faulty platoon has alarms in the fleet list', async () => {
    await page.waitForFunction(f => document.querySelector(`#fleet tr.fleet-row[data-platoon="${f}"]`)?.dataset.severity !== 'none',
      opts.faulty, { timeout: 60000 }).catch(async () => fail(`no alarm shown for platoon ${opts.faulty}: ${JSON.stringify(await fleetRows())}`));
    const rows = await fleetRows();
    const others = rows.filter(r => r.platoon !== opts.faulty && (r.severity !== 'none' || r.unacknowledged > 0));
    if (others.length) fail(`alarms in fault-free platoons: ${JSON.stringify(others)}`);
    summary.faulty_row = rows.find(r => r.platoon === opts.faulty);
  });

  await step('4 a click drills down to the faulty platoon', async () => {
    const from = await page.evaluate(() => window.fdiConsole.shownPlatoon);
    const other = (opts.faulty + 1) % opts.platoons;
    // From another platoon than the faulty one, so that the click changes what is shown.
    if (from === opts.faulty) {
      await page.click(`#fleet tr.fleet-row[data-platoon="${other}"]`);
      await page.waitForFunction(p => window.fdiConsole.status?.platoon === p, other, { timeout: 10000 });
    }
    const t0 = await page.evaluate(() => performance.now());
    await page.click(`#fleet tr.fleet-row[data-platoon="${opts.faulty}"]`);
    await page.waitForFunction(({ p, n }) => window.fdiConsole.shownPlatoon === p && window.fdiConsole.status?.platoon === p
      && document.querySelectorAll('.vehicle-tile').length === n && document.querySelectorAll('#heatmap tr.heat-row').length === n
      && document.querySelector('#platoon-id').textContent === String(p),
    { p: opts.faulty, n: opts.vehicles }, { timeout: 10000 });
    const t1 = await page.evaluate(() => performance.now());
    summary.drill_down_ms = round(t1 - t0);
    if (!(summary.drill_down_ms < LIMITS.drillDownMs)) fail(`drill-down took ${summary.drill_down_ms} ms >= ${LIMITS.drillDownMs}`);
    const url = new URL(page.url());
    if (url.searchParams.get('platoon') !== String(opts.faulty)) fail(`the URL does not name the platoon: ${page.url()}`);
    const selected = (await fleetRows()).filter(r => r.selected).map(r => r.platoon);
    if (selected.join() !== String(opts.faulty)) fail(`fleet rows marked shown: ${selected}`);
  });

  await step('5 its page: its alarms only, the fault on the heat map, its plots', async () => {
    // The diagnosis of paper-style fault: vehicle 7's front range finder.
    await page.waitForSelector('tr.alarm-row[data-level=system]', { timeout: 30000 });
    const ids = await page.$$eval('tr.alarm-row', rows => rows.map(r => r.dataset.alarmId));
    const foreign = ids.filter(id => !id.startsWith(`p${opts.faulty}/`));
    if (foreign.length) fail(`alarms of other platoons on the drilled-down page: ${foreign.join(', ')}`);
    await page.waitForSelector('#heatmap tr.heat-row[data-vehicle="7"] td.heat[data-k="0"][data-over=true]', { timeout: 20000 })
      .catch(() => fail('vehicle 7\'s R1 (front IR) is not over its threshold on the heat map'));
    const heat = await page.evaluate(() => ({
      rows: document.querySelectorAll('#heatmap tr.heat-row').length,
      cells: document.querySelectorAll('#heatmap td.heat').length,
      over: Array.from(document.querySelectorAll('#heatmap td.heat[data-over=true]')).map(td => `v${td.parentElement.dataset.vehicle}/${td.dataset.k}`),
      ratioPlots: Object.keys(window.fdiConsole.plots).filter(n => n.startsWith('ratios:')).length,
    }));
    summary.heatmap = heat;
    if (heat.cells !== opts.vehicles * 6) fail(`${heat.cells} heat-map cells, expected ${opts.vehicles} × 6`);
    if (heat.ratioPlots !== opts.vehicles) fail(`${heat.ratioPlots} ratio plots in view 'auto' with ${opts.vehicles} vehicles`);
    summary.alarm_ids = ids;
    await page.screenshot({ path: path.join(opts.artifacts, 'web_console_fleet.png'), fullPage: true });
  });

  await step('6 the compact view: residuals grouped, no plot per vehicle', async () => {
    await page.selectOption('#view-mode', 'compact');
    const c = await page.evaluate(() => ({ compact: window.fdiConsole.compact, names: Object.keys(window.fdiConsole.plots) }));
    if (!c.compact) fail('not compact');
    if (c.names.some(n => n.startsWith('ratios:') || n.startsWith('residual:'))) fail(`plots in the compact view: ${c.names}`);
    if (!c.names.includes('residuals:grouped')) fail(`no grouped residual plot: ${c.names}`);
    await page.waitForFunction(n => (window.fdiConsole.plots['residuals:grouped']?.data?.length ?? 0) === n + 1
      && window.fdiConsole.plots['residuals:grouped'].data[0].length > 0, opts.vehicles, { timeout: 5000 })
      .catch(() => fail('the grouped plot has no data'));
    await page.screenshot({ path: path.join(opts.artifacts, 'web_console_fleet_compact.png'), fullPage: true });
    await page.selectOption('#view-mode', 'plots');
    const back = await page.evaluate(() => Object.keys(window.fdiConsole.plots).filter(n => n.startsWith('ratios:')).length);
    if (back !== opts.vehicles) fail(`${back} ratio plots after switching back`);
  });

  await step('7 the drilled-down URL opens on that platoon', async () => {
    await page.reload({ waitUntil: 'domcontentloaded' });
    await page.waitForFunction(p => window.fdiConsole.status?.platoon === p, opts.faulty, { timeout: 15000 });
  });

  summary.ok = true;
  console.log(JSON.stringify(summary, null, 2));
  console.log('ok   all fleet checks passed');
  await browser.close();
}

main().catch(async e => {
  console.error(`FAIL unexpected: ${e.stack ?? e}`);
  console.log(JSON.stringify(summary, null, 2));
  await browser?.close().catch(() => {});
  process.exit(1);
});
