#!/usr/bin/env node
// The web console's page kept open in headless Chromium for deploy/soak.sh: opens URL, waits
// until the page is live, then every PERIOD seconds prints one JSON line with the statuses the
// page has received so far (window.fdiConsole.statusCount), its JS heap, and the row count of a
// /api/history request made from the page (so the page streams and polls for the whole run):
//
//   node deploy/lib/soak_page.mjs --url http://127.0.0.1:8080/ [--period 10]
//   {"t_s":10.0,"status_count":48,"js_heap_bytes":5321200,"history_rows":12,"page_errors":0}
//
// Runs until SIGINT/SIGTERM (closes the browser, exit 0). Exits 1 with a "FAIL ..." line when
// the page does not open, the renderer crashes or the browser goes away.
import { launchChromium, parseArgs } from '../../tests/web/e2e_lib.mjs';

const { opts, usage } = parseArgs(process.argv.slice(2), {
  name: 'soak_page',
  required: ['url'],
  defaults: { period: '10' },
  usageLine: 'node soak_page.mjs --url URL [--period S]',
});
const period = Number(opts.period);
if (!(period > 0)) usage('--period: expected a number > 0');

let browser = null;
let stopping = false;
const die = async msg => {
  if (stopping) return;  // a request cut short by the browser closing on SIGTERM
  console.log(`FAIL ${msg}`);
  if (browser) await browser.close().catch(() => {});
  process.exit(1);
};
const stop = async () => {
  stopping = true;
  if (browser) await browser.close().catch(() => {});
  console.log('closed');
  process.exit(0);
};
process.on('SIGINT', stop);
process.on('SIGTERM', stop);

async function main() {
  browser = await launchChromium();
  browser.on('disconnected', () => { if (!stopping) die('the browser went away'); });
  const page = await browser.newPage({ viewport: { width: 1600, height: 1000 } });
  let pageErrors = 0;
  page.on('pageerror', e => { pageErrors++; console.log(`pageerror ${e.message}`); });
  page.on('crash', () => die('the page (renderer) crashed'));
  console.log(`open ${opts.url}`);
  await page.goto(opts.url, { waitUntil: 'domcontentloaded', timeout: 60000 });
  await page.waitForSelector('#connection[data-state=live]', { timeout: 60000 });
  console.log('live');
  const t0 = Date.now();
  for (;;) {
    await new Promise(r => setTimeout(r, period * 1000));
    const m = await page.evaluate(async () => {
      let rows = null;
      try {
        const res = await fetch('/api/history?limit=100');
        if (res.ok) rows = (await res.json()).rows.length;
      } catch { rows = null; }
      return {
        status_count: window.fdiConsole.statusCount,
        js_heap_bytes: performance.memory ? performance.memory.usedJSHeapSize : null,
        history_rows: rows,
      };
    });
    console.log(JSON.stringify({ t_s: Math.round((Date.now() - t0) / 100) / 10, ...m, page_errors: pageErrors }));
  }
}

main().catch(e => die(e.message ?? String(e)));
