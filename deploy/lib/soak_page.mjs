#!/usr/bin/env node
// The web console's page kept open in headless Chromium for deploy/soak.sh: opens URL, waits
// until the page is live, then every PERIOD seconds prints one JSON line with the statuses the
// page has received so far (window.fdiConsole.statusCount), what the page holds after a full
// garbage collection (forced over the DevTools protocol, so that garbage awaiting collection is
// not counted) — Runtime.getHeapUsage's live JS heap, Blink's heap of DOM objects (embedder
// heap) and ArrayBuffer backing stores, their sum (page_heap_bytes), and Performance.getMetrics'
// DOM nodes, event listeners and documents — and the row count of a /api/history request made
// from the page (so the page streams and polls for the whole run):
//
//   node deploy/lib/soak_page.mjs --url http://127.0.0.1:8080/ [--period 10]
//   {"t_s":10.0,"status_count":48,"page_heap_bytes":6911240,"js_heap_bytes":5321200,
//    "dom_heap_bytes":1490040,"backing_store_bytes":100000,"dom_nodes":3112,
//    "event_listeners":427,"documents":1,"history_rows":12,"page_errors":0}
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
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Performance.enable');
  const t0 = Date.now();
  for (;;) {
    await new Promise(r => setTimeout(r, period * 1000));
    // What the page holds: measured after a full collection, before the history request below
    // allocates anything.
    await cdp.send('HeapProfiler.collectGarbage');
    const heap = await cdp.send('Runtime.getHeapUsage');
    const js = heap.usedSize;
    const dom = heap.embedderHeapUsedSize ?? 0;
    const stores = heap.backingStorageSize ?? 0;
    const { metrics } = await cdp.send('Performance.getMetrics');
    const metric = name => metrics.find(x => x.name === name)?.value ?? null;
    const m = await page.evaluate(async () => {
      let rows = null;
      try {
        const res = await fetch('/api/history?limit=100');
        if (res.ok) rows = (await res.json()).rows.length;
      } catch { rows = null; }
      return { status_count: window.fdiConsole.statusCount, history_rows: rows };
    });
    console.log(JSON.stringify({
      t_s: Math.round((Date.now() - t0) / 100) / 10,
      status_count: m.status_count,
      page_heap_bytes: js + dom + stores,
      js_heap_bytes: js,
      dom_heap_bytes: dom,
      backing_store_bytes: stores,
      dom_nodes: metric('Nodes'),
      event_listeners: metric('JSEventListeners'),
      documents: metric('Documents'),
      history_rows: m.history_rows,
      page_errors: pageErrors,
    }));
  }
}

main().catch(e => die(e.message ?? String(e)));
