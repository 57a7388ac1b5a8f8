#!/usr/bin/env node
// End-to-end check of host_console's web console in headless Chromium (playwright-core).
//
//   node tests/web/console_e2e.mjs --url http://127.0.0.1:8080/ --db out/alarms.sqlite \
//        --host-console build/bin/host_console --artifacts out/web [--restart CMD] [--timeout S]
//
// Expects a running platoon (scenario C: v1 front IR fault) and a fresh alarm database.
// Prints one line per step, then a JSON summary; exits 0 on success, 1 naming the failed check.

import { spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

import { fail, historyLines, launchChromium, makeSteps, parseArgs } from './e2e_lib.mjs';

const { opts, usage } = parseArgs(process.argv.slice(2), {
  name: 'console_e2e',
  required: ['url', 'db', 'hostConsole', 'artifacts'],
  defaults: { timeout: 90 },
  usageLine: 'node console_e2e.mjs --url URL --db DB --host-console BIN --artifacts DIR [--restart CMD] [--timeout S]',
});
opts.timeout = Number(opts.timeout);
if (!(opts.timeout > 0)) usage('--timeout: expected seconds > 0');

const timeoutMs = opts.timeout * 1000;
const summary = { ok: false, url: opts.url, alarm_acked: null, steps_ms: {}, plot_points: {}, ignored_console_errors: 0 };
const pageErrors = [];
let restarting = false;  // network errors are expected while the server restarts
let browser = null;
let page = null;

const { step, abort, started } = makeSteps({
  summary, pageErrors, artifacts: opts.artifacts, shot: 'web_console_failure.png', state: () => ({ browser, page }),
});

/** Console messages that are expected while the server is down. */
const isNetworkNoise = text => /Failed to load resource|net::ERR_|EventSource|ERR_CONNECTION|ERR_INCOMPLETE/i.test(text);

function watchPage(p) {
  p.on('pageerror', e => pageErrors.push(`pageerror: ${e.message}`));
  p.on('console', m => {
    if (m.type() !== 'error') return;
    if (restarting && isNetworkNoise(m.text())) { summary.ignored_console_errors++; return; }
    pageErrors.push(`console.error: ${m.text()}`);
  });
}

const rowSel = id => `tr.alarm-row[data-alarm-id="${id}"]`;  // ids are [A-Za-z0-9_/] only

const historyOf = alarmId => historyLines(opts.hostConsole, opts.db, alarmId);

async function checkApiError(method, route, expect) {
  const res = await fetch(new URL(route, opts.url), { method, headers: method === 'POST' ? { 'Content-Type': 'application/json' } : {}, body: method === 'POST' ? '{}' : undefined });
  const okStatus = typeof expect === 'function' ? expect(res.status) : res.status === expect;
  if (!okStatus) fail(`${method} ${route}: status ${res.status}, expected ${typeof expect === 'function' ? '4xx' : expect}`);
  const text = await res.text();
  let body;
  try { body = JSON.parse(text); } catch { fail(`${method} ${route}: answer is not JSON: ${text.slice(0, 200)}`); }
  if (typeof body?.error !== 'string' || !body.error) fail(`${method} ${route}: JSON without an "error" string: ${text.slice(0, 200)}`);
  return `${method} ${route} -> ${res.status} "${body.error}"`;
}

async function main() {
  fs.mkdirSync(opts.artifacts, { recursive: true });
  browser = await launchChromium();
  page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
  watchPage(page);
  let alarmId = null;

  await step('1 page opens and goes live', async () => {
    // The page's own scripts: app.js and the modules it imports from js/, each as JavaScript.
    const scripts = [];
    page.on('response', r => {
      const p = new URL(r.url()).pathname;
      if (p === '/app.js' || p.startsWith('/js/')) scripts.push({ path: p, status: r.status(), type: r.headers()['content-type'] });
    });
    await page.goto(opts.url, { waitUntil: 'domcontentloaded', timeout: 30000 });
    await page.waitForSelector('#connection[data-state=live]', { timeout: 30000 })
      .catch(() => fail('#connection never reached data-state=live within 30 s'));
    const bad = scripts.filter(s => s.status !== 200 || s.type !== 'text/javascript');
    if (bad.length) fail(`scripts not served as JavaScript: ${JSON.stringify(bad)}`);
    if (!scripts.some(s => s.path.startsWith('/js/'))) fail(`the page loaded no module from js/ (${JSON.stringify(scripts)})`);
    summary.page_scripts = scripts.length;
  });

  await step('2 first alarm row appears, not acknowledged', async () => {
    await page.waitForSelector('tr.alarm-row', { timeout: timeoutMs })
      .catch(() => fail(`no tr.alarm-row within ${opts.timeout} s`));
    const first = page.locator('tr.alarm-row').first();
    alarmId = await first.getAttribute('data-alarm-id');
    const isa = await first.getAttribute('data-isa-state');
    if (!alarmId) fail('the first alarm row has no data-alarm-id');
    if (!['unacknowledged', 'cleared_unacknowledged'].includes(isa)) fail(`first alarm ${alarmId} is ${isa}, expected unacknowledged or cleared_unacknowledged (is the database fresh?)`);
    summary.alarm_acked = alarmId;
    console.log(`     alarm ${alarmId} (${isa})`);
  });

  await step('3 acknowledge from the page', async () => {
    await page.locator(`${rowSel(alarmId)} button.ack`).click({ timeout: 10000 });
    // The row may leave the default view once cleared: then the page's own state must say so.
    await page.waitForFunction(([id, sel]) => {
      const row = document.querySelector(sel);
      const isa = row ? row.dataset.isaState : window.fdiConsole.alarms.get(id)?.isa_state;
      return isa === 'acknowledged' || isa === 'cleared';
    }, [alarmId, rowSel(alarmId)], { timeout: 15000 })
      .catch(async () => fail(`alarm ${alarmId} not acknowledged 15 s after the click (toast: "${await page.locator('#toast').textContent()}")`));
  });

  await step('4 acknowledgement stored in SQLite', async () => {
    const deadline = Date.now() + 10000;
    let last = null;
    for (;;) {
      const lines = historyOf(alarmId);
      last = lines[lines.length - 1] ?? null;
      if (last?.acknowledged === true) break;
      if (Date.now() > deadline) fail(`host_console history --json: latest line of ${alarmId} is ${JSON.stringify(last)}, expected "acknowledged": true`);
      await new Promise(r => setTimeout(r, 500));
    }
  });

  await step('5 scenario C diagnosis p0/diagnosis/v1/ir_front shown', async () => {
    await page.waitForSelector('tr.alarm-row[data-alarm-id^="p0/diagnosis/v1/ir_front"]', { timeout: timeoutMs })
      .catch(() => fail(`no alarm row p0/diagnosis/v1/ir_front* within ${opts.timeout} s`));
  });

  await step('6 plots have data', async () => {
    // Give the plots up to 20 s to hold 10 points each.
    await page.waitForFunction(() => {
      const p = Object.values(window.fdiConsole.plots);
      return p.length > 0 && p.every(u => u.data[0].length >= 10);
    }, null, { timeout: 20000 }).catch(() => {});
    const r = await page.evaluate(() => {
      const st = window.fdiConsole.status;
      const plots = {};
      for (const [name, u] of Object.entries(window.fdiConsole.plots)) {
        plots[name] = {
          points: u.data[0].length,
          nonNull: u.data.slice(1).map(s => s.filter(v => v !== null && v !== undefined).length),
          labels: u.series.slice(1).map(s => s.label),
        };
      }
      return {
        components: (st?.component_residuals ?? []).map(c => `${c.name} ${c.label}`),
        key: Array.from(document.querySelectorAll('#ratio-key .key')).map(k => k.textContent),
        vehicles: (st?.vehicles ?? []).map((v, i) => v?.id ?? i),
        lastRatios: (st?.vehicles ?? []).map(v => v?.ratio ?? []),
        residuals: st?.residual_names ?? [],
        tiles: document.querySelectorAll('.vehicle-tile').length,
        plots,
      };
    });
    for (const [name, p] of Object.entries(r.plots)) summary.plot_points[name] = p.points;
    if (!r.vehicles.length) fail('window.fdiConsole.status has no vehicles');
    const want = ['spacings', ...r.residuals.map(n => `residual:${n}`), ...r.vehicles.map(v => `ratios:v${v}`)];
    const missing = want.filter(n => !r.plots[n]);
    if (missing.length) fail(`missing plots: ${missing.join(', ')} (have ${Object.keys(r.plots).join(', ')})`);
    for (const [name, p] of Object.entries(r.plots)) {
      if (p.points < 10) fail(`plot ${name} has ${p.points} points, expected >= 10`);
      p.nonNull.forEach((count, s) => {
        if (count > 0) return;
        // A ratio the server never computes (leader R1, last vehicle R6) is null throughout.
        const m = name.match(/^ratios:v(.+)$/);
        const v = m ? r.vehicles.findIndex(id => String(id) === m[1]) : -1;
        if (m && s < 6 && (r.lastRatios[v]?.[s] ?? null) === null) return;
        fail(`plot ${name}: series ${s + 1} has no non-null value`);
      });
    }
    if (r.tiles !== r.vehicles.length) fail(`${r.tiles} vehicle tiles, the last status has ${r.vehicles.length} vehicles`);
    // The component residuals are named by the stream (libfdi's table), not by the page.
    if (r.components.length !== 6 || r.components[0] !== 'R1 front IR') fail(`status names the component residuals ${JSON.stringify(r.components)}`);
    for (const v of r.vehicles) {
      const labels = r.plots[`ratios:v${v}`].labels.slice(0, r.components.length);
      if (JSON.stringify(labels) !== JSON.stringify(r.components)) fail(`ratios:v${v} legends ${JSON.stringify(labels)}, the stream names ${JSON.stringify(r.components)}`);
    }
    if (JSON.stringify(r.key) !== JSON.stringify(r.components)) fail(`the ratio key shows ${JSON.stringify(r.key)}`);
    summary.vehicles = r.vehicles.length;
    summary.residuals = r.residuals.length;
  });

  await step('6a the network panel and the tiles show what the stream carries', async () => {
    // The panel is redrawn on the next animation frame after a status: read the stream's values
    // and the page's text in one go, a few tries in case a status lands between the two.
    const read = () => page.evaluate(() => new Promise(resolve => requestAnimationFrame(() => {
      const st = window.fdiConsole.status;
      resolve({
        status: st,
        rows: Array.from(document.querySelectorAll('#network tbody tr.network-row')).map(tr => ({
          vehicle: tr.dataset.vehicle,
          cells: Object.fromEntries(Array.from(tr.querySelectorAll('td')).map(td => [td.dataset.col, td.textContent])),
        })),
        tiles: Array.from(document.querySelectorAll('.vehicle-tile')).map(t => [t.dataset.vehicle, t.querySelector('.net')?.textContent ?? null]),
        frames: document.querySelector('#network-frames')?.textContent ?? '',
        method: document.querySelector('#network-method')?.textContent ?? '',
      });
    })));
    // The page's promise, written out independently of app.js: 2 decimals, '—' for null.
    const f = (v, d) => (typeof v === 'number' && Number.isFinite(v) ? v.toFixed(d) : '—');
    const c = v => (typeof v === 'number' ? String(v) : '—');
    const mismatches = r => {
      const out = [];
      const vehicles = r.status?.vehicles ?? [];
      if (r.rows.length !== vehicles.length) out.push(`${r.rows.length} network rows, ${vehicles.length} vehicles in the status`);
      vehicles.forEach((v, i) => {
        const row = r.rows[i];
        const n = v.net ?? {};
        const want = { vehicle: `v${v.id}`, loss: f(n.loss_pct, 2), p50: f(n.p50_ms, 2), p99: f(n.p99_ms, 2), late: c(n.late),
          duplicate: c(n.duplicate), lost: c(n.lost), received: c(n.received), restarts: c(n.restarts) };
        for (const [col, text] of Object.entries(want)) {
          if (row?.cells?.[col] !== text) out.push(`v${v.id} ${col}: panel "${row?.cells?.[col]}", stream ${text}`);
        }
        const tile = r.tiles.find(([id]) => id === String(v.id));
        const tileWant = `loss ${f(n.loss_pct, 1)} % · ${f(n.p50_ms, 2)} ms`;
        if (tile?.[1] !== tileWant) out.push(`tile v${v.id}: "${tile?.[1]}", stream "${tileWant}"`);
      });
      const net = r.status?.network;
      if (!net) out.push('the status has no network object');
      else {
        const frames = `incomplete frames: ${net.window_incomplete_frames} of ${net.window_frames} in the window`;
        if (!r.frames.startsWith(frames)) out.push(`frames line "${r.frames}", expected it to start "${frames}"`);
        if (!r.frames.includes(`${r.status.incomplete_frames} of ${r.status.frames} in the run`)) out.push(`frames line "${r.frames}" lacks the run's ${r.status.incomplete_frames} of ${r.status.frames}`);
        if (r.method !== `latency: ${net.latency_method}`) out.push(`method "${r.method}", stream "${net.latency_method}"`);
      }
      return out;
    };
    let r = null, bad = ['not read'];
    for (let i = 0; i < 5 && bad.length; i++) {
      r = await read();
      bad = mismatches(r);
      if (bad.length) await page.waitForTimeout(300);
    }
    if (bad.length) fail(`the network panel differs from the stream: ${bad.join('; ')}`);
    // What the stream carries is measured, not placeholders: one host, scenario C running.
    for (const v of r.status.vehicles) {
      const n = v.net;
      if (!(n.received > 0)) fail(`v${v.id}: ${n.received} samples received`);
      if (!(n.loss_pct >= 0 && n.loss_pct <= 100)) fail(`v${v.id}: loss ${n.loss_pct} %`);
      if (!(n.p50_ms > 0 && n.p50_ms <= n.p99_ms && n.p99_ms < 1000)) fail(`v${v.id}: latency p50 ${n.p50_ms} ms, p99 ${n.p99_ms} ms`);
    }
    if (!/clock/.test(r.status.network.latency_method)) fail(`latency method "${r.status.network.latency_method}" says nothing of clocks`);
    summary.network = r.rows.map(x => x.cells);
    console.log(`     ${r.rows.map(x => `${x.cells.vehicle} loss ${x.cells.loss} % p50 ${x.cells.p50} ms p99 ${x.cells.p99} ms`).join(' · ')}`);
  });

  await step('6b a page opened mid-run shows the same alarms and its plots at once', async () => {
    const board = pg => pg.evaluate(() => JSON.stringify(
      [...window.fdiConsole.alarms.values()].map(a => [a.alarm_id, a.isa_state]).sort()));
    const late = await browser.newPage({ viewport: { width: 1440, height: 900 } });
    watchPage(late);
    await late.goto(opts.url, { waitUntil: 'domcontentloaded', timeout: 30000 });
    await late.waitForSelector('#connection[data-state=live]', { timeout: 15000 })
      .catch(() => fail('the second page did not go live within 15 s'));
    const r = await late.evaluate(() => ({
      points: window.fdiConsole.plots.spacings?.data[0].length ?? 0,
      statuses: window.fdiConsole.statusCount,
    }));
    const early = await page.evaluate(() => window.fdiConsole.plots.spacings.data[0].length);
    // Its history came with the snapshot: far more points than the live statuses it has had.
    if (r.points < 0.8 * early || r.points <= r.statuses + 5) {
      fail(`the late page has ${r.points} spacing points (${r.statuses} live statuses), the first ${early}`);
    }
    // The same board (an alarm may change between the two reads: a few tries).
    let same = false;
    for (let i = 0; i < 5 && !same; i++) {
      same = (await board(page)) === (await board(late));
      if (!same) await late.waitForTimeout(300);
    }
    if (!same) fail(`the late page's alarms differ: ${await board(late)} vs ${await board(page)}`);
    console.log(`     late page: ${r.points} points at once (first page ${early}), same ${JSON.parse(await board(late)).length} alarms`);
    await late.close();
  });

  await step('7 screenshot', async () => {
    await page.screenshot({ path: path.join(opts.artifacts, 'web_console.png'), fullPage: true });
  });

  await step('8 API errors answer 4xx with a JSON error', async () => {
    const lines = [
      await checkApiError('GET', '/api/no-such-route', 404),
      await checkApiError('POST', '/api/alarms/bad%20id!/ack', 400),
      await checkApiError('POST', '/api/alarms/p0%2Fsystem%2Fr99/ack', 404),
      await checkApiError('GET', '/api/history?limit=abc', 400),
      await checkApiError('GET', '/api/alarms', s => s >= 400 && s < 500),
    ];
    for (const l of lines) console.log(`     ${l}`);
  });

  await step('9 history view, level system', async () => {
    await page.click('#tab-history');
    await page.selectOption('#history-level', 'system');
    await page.click('#history-apply');
    await page.waitForFunction(() => document.querySelector('tr.history-row') || !document.querySelector('#history-error').hidden, null, { timeout: 15000 })
      .catch(() => fail('history: neither rows nor an error within 15 s'));
    const err = await page.locator('#history-error').evaluate(e => (e.hidden ? null : e.textContent));
    if (err) fail(`history view shows an error: ${err}`);
    const levels = await page.locator('tr.history-row').evaluateAll(rows => rows.map(r => r.dataset.level));
    if (!levels.length) fail('history: no tr.history-row for level system');
    const other = levels.filter(l => l !== 'system');
    if (other.length) fail(`history: ${other.length} of ${levels.length} rows are not level system (${[...new Set(other)].join(', ')})`);
    console.log(`     ${levels.length} rows, ${await page.locator('#history-count').textContent()}`);
    await page.click('#tab-live');
  });

  if (opts.restart) {
    await step('10 server restart: reconnects, acknowledgement kept', async () => {
      const before = await page.evaluate(() => window.fdiConsole.lastSnapshotAt);
      const pointsBefore = await page.evaluate(() => window.fdiConsole.plots.spacings.data[0].length);
      // Record every state #connection goes through, so a quick reconnect is not missed.
      await page.evaluate(() => {
        const badge = document.querySelector('#connection');
        window.__connStates = [badge.dataset.state];
        new MutationObserver(() => window.__connStates.push(badge.dataset.state))
          .observe(badge, { attributes: true, attributeFilter: ['data-state'] });
      });
      restarting = true;
      const code = await runShell(opts.restart, 30000);
      if (code !== null && code !== 0) fail(`--restart command exited with ${code}`);
      await page.waitForFunction(() => {
        const s = window.__connStates;
        const i = s.indexOf('reconnecting');
        return i >= 0 && s.slice(i).includes('live') && document.querySelector('#connection').dataset.state === 'live';
      }, null, { timeout: 30000 })
        .catch(async () => fail(`#connection did not go reconnecting -> live within 30 s (states: ${JSON.stringify(await page.evaluate(() => window.__connStates))})`));
      const after = await page.evaluate(([id, sel]) => ({
        snapshotAt: window.fdiConsole.lastSnapshotAt,
        isa: window.fdiConsole.alarms.get(id)?.isa_state ?? null,
        row: document.querySelector(sel)?.dataset.isaState ?? null,
      }), [alarmId, rowSel(alarmId)]);
      if (!(after.snapshotAt > before)) fail('no new snapshot after the restart');
      if (!['acknowledged', 'cleared'].includes(after.isa)) fail(`after the restart alarm ${alarmId} is ${after.isa}, expected acknowledged or cleared`);
      if (after.row && !['acknowledged', 'cleared'].includes(after.row)) fail(`after the restart the row of ${alarmId} shows ${after.row}`);
      // The restarted console has no trend yet: the page keeps the plots it had.
      const pointsAfter = await page.evaluate(() => window.fdiConsole.plots.spacings.data[0].length);
      if (pointsAfter < pointsBefore) fail(`the plots lost points over the restart: ${pointsBefore} -> ${pointsAfter}`);
      // Let late network noise from the outage arrive while it is still excused.
      await page.waitForTimeout(1500);
      restarting = false;
    });

    await step('11 screenshot after restart', async () => {
      await page.screenshot({ path: path.join(opts.artifacts, 'web_console_after_restart.png'), fullPage: true });
    });
  }

  summary.ok = true;
  summary.total_ms = Date.now() - started;
  await browser.close();
  console.log(JSON.stringify(summary, null, 2));
}

/** Runs a shell command; resolves its exit code, or null if it still runs after limitMs (left running). */
function runShell(cmd, limitMs) {
  return new Promise(resolve => {
    const child = spawn(cmd, { shell: true, stdio: ['ignore', 'inherit', 'inherit'] });
    const timer = setTimeout(() => { console.log('     (restart command still running; going on)'); child.unref(); resolve(null); }, limitMs);
    child.on('exit', code => { clearTimeout(timer); resolve(code); });
    child.on('error', e => { clearTimeout(timer); console.error(`     restart command: ${e.message}`); resolve(127); });
  });
}

main().catch(e => abort(`unexpected: ${e.stack ?? e}`));
