#!/usr/bin/env node
// Load check of the web console against a running N-vehicle platoon, in headless Chromium.
//
//   node tests/web/console_load.mjs --url http://127.0.0.1:8080/ --vehicles 20 --seconds 30 \
//        --artifacts out/web --max-rate 5
//
// Over S seconds after the first status it measures the status rate, the page's event-loop lag,
// long tasks, animation frames per second and the latency of a filter change; prints every
// figure as JSON; exits 0 when all checks pass, 1 naming the failed ones.

import fs from 'node:fs';
import path from 'node:path';

import { instrumentPage, launchChromium, parseArgs, pct, round } from './e2e_lib.mjs';

const LIMITS = { lagP95Ms: 150, longTaskMaxMs: 500, interactionMs: 250, minRateHz: 1, rateSlack: 1.5 };

function options(argv) {
  const { opts, usage } = parseArgs(argv, {
    name: 'console_load',
    required: ['url', 'vehicles', 'seconds', 'artifacts', 'maxRate'],
    usageLine: 'node console_load.mjs --url URL --vehicles N --seconds S --artifacts DIR --max-rate HZ',
  });
  for (const k of ['vehicles', 'seconds', 'maxRate']) {
    opts[k] = Number(opts[k]);
    if (!(opts[k] > 0)) usage(`--${k}: expected a number > 0`);
  }
  return opts;
}

/** In the page: change #filter-state and time until the alarm table has re-rendered and painted. */
async function filterLatency(value) {
  const sel = document.querySelector('#filter-state');
  const tbody = document.querySelector('#alarms tbody');
  const t0 = performance.now();
  let mutatedAt = null;
  const mo = new MutationObserver(() => { if (mutatedAt === null) mutatedAt = performance.now(); });
  mo.observe(tbody, { childList: true });
  sel.value = value;
  sel.dispatchEvent(new Event('input', { bubbles: true }));
  sel.dispatchEvent(new Event('change', { bubbles: true }));
  // The page renders in its next animation frame; two frames later that render has been painted.
  await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
  mo.disconnect();
  return { ms: performance.now() - t0, rendered_ms: mutatedAt === null ? null : mutatedAt - t0 };
}

async function main() {
  const opts = options(process.argv.slice(2));
  fs.mkdirSync(opts.artifacts, { recursive: true });
  const browser = await launchChromium();
  const result = { ok: false, url: opts.url, vehicles: opts.vehicles, seconds: opts.seconds, max_rate_hz: opts.maxRate, failures: [] };
  const pageErrors = [];
  try {
    const page = await browser.newPage({ viewport: { width: 1600, height: 1000 } });
    page.on('pageerror', e => pageErrors.push(`pageerror: ${e.message}`));
    page.on('console', m => { if (m.type() === 'error') pageErrors.push(`console.error: ${m.text()}`); });
    await page.addInitScript(instrumentPage);

    console.log(`open ${opts.url}`);
    await page.goto(opts.url, { waitUntil: 'domcontentloaded', timeout: 30000 });
    await page.waitForSelector('#connection[data-state=live]', { timeout: 30000 });
    await page.waitForFunction(() => window.fdiConsole.statusCount >= 1, null, { timeout: 30000 })
      .catch(() => { throw new Error('no status event within 30 s'); });
    console.log('first status received; measuring');

    const t0 = await page.evaluate(() => { window.__perf.reset(); return { count: window.fdiConsole.statusCount, at: performance.now() }; });
    for (let s = 0; s < opts.seconds; s += 5) {
      await page.waitForTimeout(Math.min(5, opts.seconds - s) * 1000);
      console.log(`  ${Math.min(s + 5, opts.seconds)} s: ${await page.evaluate(() => window.fdiConsole.statusCount)} statuses`);
    }
    const m = await page.evaluate(() => {
      const p = window.__perf;
      return { count: window.fdiConsole.statusCount, at: performance.now(), lags: p.lags, longTasks: p.longTasks,
        frames: p.frames, since: p.since, noLongTask: !!p.noLongTask };
    });
    const elapsed = (m.at - t0.at) / 1000;

    // Interaction: 'all' and back, three times; the worst counts.
    const interactions = [];
    for (let i = 0; i < 3; i++) {
      interactions.push(await page.evaluate(filterLatency, 'all'));
      interactions.push(await page.evaluate(filterLatency, 'attention'));
    }

    const dom = await page.evaluate(() => ({
      tiles: document.querySelectorAll('.vehicle-tile').length,
      ratioPlots: Object.keys(window.fdiConsole.plots).filter(n => n.startsWith('ratios:')).length,
      plots: Object.keys(window.fdiConsole.plots).length,
      alarmRows: document.querySelectorAll('tr.alarm-row').length,
    }));
    await page.screenshot({ path: path.join(opts.artifacts, 'web_console_load.png'), fullPage: true });

    Object.assign(result, {
      measured_s: round(elapsed),
      status_rate_hz: round((m.count - t0.count) / elapsed),
      event_loop_lag_ms: { p50: round(pct(m.lags, 50)), p95: round(pct(m.lags, 95)), max: round(Math.max(0, ...m.lags)), samples: m.lags.length },
      long_tasks: { count: m.longTasks.length, max_ms: round(Math.max(0, ...m.longTasks)), supported: !m.noLongTask },
      fps: round(m.frames / ((m.at - m.since) / 1000)),
      interaction_ms: { max: round(Math.max(...interactions.map(x => x.ms))), all: interactions.map(x => round(x.ms)),
        table_rendered_ms: interactions.map(x => round(x.rendered_ms)) },
      dom,
      page_errors: pageErrors,
    });

    const f = result.failures;
    if (dom.tiles !== opts.vehicles) f.push(`${dom.tiles} vehicle tiles, expected ${opts.vehicles}`);
    if (dom.ratioPlots !== opts.vehicles) f.push(`${dom.ratioPlots} ratio plots, expected ${opts.vehicles}`);
    if (result.status_rate_hz > opts.maxRate * LIMITS.rateSlack) f.push(`status rate ${result.status_rate_hz}/s > ${opts.maxRate} × ${LIMITS.rateSlack} (the page should get decimated data)`);
    if (result.status_rate_hz < LIMITS.minRateHz) f.push(`status rate ${result.status_rate_hz}/s < ${LIMITS.minRateHz}/s (not live)`);
    if (!(result.event_loop_lag_ms.p95 < LIMITS.lagP95Ms)) f.push(`event-loop lag p95 ${result.event_loop_lag_ms.p95} ms >= ${LIMITS.lagP95Ms} ms`);
    if (!(result.long_tasks.max_ms < LIMITS.longTaskMaxMs)) f.push(`longest task ${result.long_tasks.max_ms} ms >= ${LIMITS.longTaskMaxMs} ms`);
    if (!(result.interaction_ms.max < LIMITS.interactionMs)) f.push(`filter interaction ${result.interaction_ms.max} ms >= ${LIMITS.interactionMs} ms`);
    if (pageErrors.length) f.push(`the page logged ${pageErrors.length} error(s): ${pageErrors[0]}`);
    result.ok = f.length === 0;
  } catch (e) {
    result.failures.push(`unexpected: ${e.message ?? e}`);
  } finally {
    await browser.close().catch(() => {});
  }
  console.log(JSON.stringify(result, null, 2));
  if (!result.ok) {
    for (const msg of result.failures) console.error(`FAIL ${msg}`);
    process.exit(1);
  }
  console.log('ok   all load checks passed');
}

main();
