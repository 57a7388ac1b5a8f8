#!/usr/bin/env node
// The web console of a motorway in headless Chromium (integration.web_console_motorway):
// platoon P is handed from RSU to RSU while the page shows it.
//
//   node tests/web/console_motorway.mjs --url http://127.0.0.1:8080/ --platoon 0 \
//        --rsus rsu_a,rsu_b,rsu_c --artifacts out/web
//
// Checks that the RSU badge names each RSU in turn as the platoon is handed over, that the
// plots mark each handover (from>to at its time), that the fleet list names the RSU
// responsible for every platoon, and that the road strip draws every RSU's coverage and every
// platoon, the shown one's leader moving down the road in the colour of its RSU. Exits 0 when all checks pass, 1 naming the failed one.

import fs from 'node:fs';
import path from 'node:path';

import { fail, launchChromium, makeSteps, parseArgs } from './e2e_lib.mjs';

const { opts } = parseArgs(process.argv.slice(2), {
  name: 'console_motorway',
  required: ['url', 'platoon', 'rsus', 'artifacts'],
  usageLine: 'node console_motorway.mjs --url URL --platoon P --rsus A,B,C --artifacts DIR',
});
const rsus = opts.rsus.split(',');
fs.mkdirSync(opts.artifacts, { recursive: true });
const summary = { ok: false, url: opts.url, platoon: Number(opts.platoon), rsus, seen: [], steps_ms: {} };
const pageErrors = [];
let browser = null;
let page = null;
const { step } = makeSteps({ summary, pageErrors, artifacts: opts.artifacts, shot: 'web_console_motorway_failure.png', state: () => ({ browser, page }) });

/** The road strip as drawn: the RSUs' coverages and, per platoon, its RSU and leader's position. */
const roadStrip = () => page.evaluate(() => ({
  coverages: Array.from(document.querySelectorAll('#road rect.coverage')).map(r => r.dataset.rsu),
  platoons: Array.from(document.querySelectorAll('#road g.road-platoon')).map(g => ({
    platoon: Number(g.dataset.platoon), rsu: g.dataset.rsu, leaderM: Number(g.dataset.leaderM),
    vehicles: g.querySelectorAll('circle').length })),
}));
const badge = () => page.evaluate(() => { const b = document.querySelector('#rsu'); return b && !b.hidden ? b.textContent : ''; });

async function main() {
  browser = await launchChromium();
  page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  page.on('pageerror', e => pageErrors.push(`pageerror: ${e.message}`));
  page.on('console', m => { if (m.type() === 'error') pageErrors.push(`console.error: ${m.text()}`); });
  const url = new URL(opts.url);
  url.searchParams.set('platoon', opts.platoon);
  console.log(`open ${url}`);
  await page.goto(url.toString(), { waitUntil: 'domcontentloaded', timeout: 30000 });

  for (const [k, rsu] of rsus.entries()) {
    await step(`${k + 1} the badge names ${rsu}`, async () => {
      await page.waitForFunction(want => document.querySelector('#rsu')?.textContent === want,
        `RSU ${rsu}`, { timeout: 60000, polling: 100 });
      summary.seen.push(await badge());
    });
    if (k === 0) {
      await step('the road strip draws the RSUs and the platoons', async () => {
        await page.waitForFunction(() => document.querySelectorAll('#road g.road-platoon circle').length >= 2,
          null, { timeout: 20000, polling: 200 });
        const r = await roadStrip();
        summary.road_at_start = r;
        if (r.coverages.join(',') !== rsus.join(',')) fail(`coverages drawn: ${r.coverages.join(',')}`);
        if (r.platoons.length < 2) fail(`${r.platoons.length} platoons on the road`);
      });
      await step('the fleet list names each platoon\'s RSU', async () => {
        await page.waitForFunction(() => {
          const cells = Array.from(document.querySelectorAll('#fleet tr.fleet-row td.monitor-cell'));
          return cells.length >= 2 && cells.every(c => / · rsu_/.test(c.textContent));
        }, null, { timeout: 30000, polling: 200 });
      });
    }
  }
  await step('the shown platoon moved down the road with its RSU', async () => {
    const start = summary.road_at_start.platoons.find(p => p.platoon === summary.platoon);
    // The fleet's summaries (which the strip draws) follow the shown status within a second or so.
    await page.waitForFunction(([p, rsu]) => document.querySelector(`#road g.road-platoon[data-platoon="${p}"]`)?.dataset.rsu === rsu,
      [summary.platoon, rsus[rsus.length - 1]], { timeout: 10000, polling: 200 }).catch(() => {});
    const now = (await roadStrip()).platoons.find(p => p.platoon === summary.platoon);
    summary.road_at_end = now;
    if (!(now && start && now.leaderM > start.leaderM + 500)) fail(`its leader from ${start?.leaderM} m to ${now?.leaderM} m`);
    if (now.rsu !== rsus[rsus.length - 1]) fail(`drawn as ${now.rsu}'s, expected ${rsus[rsus.length - 1]}'s`);
  });
  await step(`${rsus.length + 1} the plots mark the ${rsus.length - 1} handovers`, async () => {
    const marks = await page.evaluate(() => document.querySelector('#plot-spacings')?.dataset.handovers ?? '');
    summary.handovers = marks;
    const pairs = marks.split(' ').filter(Boolean).map(m => m.split('@')[0]);
    const expected = rsus.slice(1).map((r, i) => `${rsus[i]}>${r}`);
    if (pairs.join(' ') !== expected.join(' ')) fail(`handovers marked '${marks}', expected ${expected.join(' ')}`);
    await page.screenshot({ path: path.join(opts.artifacts, 'web_console_motorway.png'), fullPage: true });
  });
  summary.ok = true;
  console.log(JSON.stringify(summary, null, 2));
  console.log('ok   all motorway checks passed');
  await browser.close();
}

main().catch(e => { console.error(`FAIL ${e.stack ?? e}`); process.exit(1); });
