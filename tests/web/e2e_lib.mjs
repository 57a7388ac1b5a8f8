// What the browser tests of the web console share (console_e2e.mjs, console_tls_e2e.mjs,
// console_load.mjs): playwright-core from the console's npm packages, Debian's chromium, the
// command line, the numbered steps that fail fast, and the console's history read back.
import { createRequire } from 'node:module';
import { execFileSync } from 'node:child_process';
import path from 'node:path';

const require = createRequire(new URL('../../services/host_console/web/package.json', import.meta.url));

const CHROMIUM_ARGS = ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--disable-background-timer-throttling', '--disable-renderer-backgrounding'];

/** Headless Debian chromium through playwright-core. */
export async function launchChromium() {
  const { chromium } = require('playwright-core');
  return chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: CHROMIUM_ARGS });
}

/**
 * `--kebab-case value` pairs into { camelCase: value } over `defaults`; a missing `required`
 * option, a lone flag or a positional argument prints `usageLine` and exits 2.
 */
export function parseArgs(argv, { name, required, defaults = {}, usageLine }) {
  const usage = msg => {
    console.error(`${name}: ${msg}\nusage: ${usageLine}`);
    process.exit(2);
  };
  const opts = { ...defaults };
  for (let i = 0; i < argv.length; i++) {
    const key = argv[i];
    if (!key.startsWith('--')) usage(`unexpected argument ${key}`);
    const value = argv[++i];
    if (value === undefined) usage(`${key} needs a value`);
    opts[key.slice(2).replace(/-([a-z])/g, (_, c) => c.toUpperCase())] = value;
  }
  for (const k of required) {
    if (opts[k] === undefined || opts[k] === '') usage(`missing --${k.replace(/[A-Z]/g, c => `-${c.toLowerCase()}`)}`);
  }
  return { opts, usage };
}

/**
 * Installed before a page's scripts (page.addInitScript): event-loop lag (a 50 ms timer's
 * lateness), long tasks and animation frames, in window.__perf (reset() starts again).
 */
export function instrumentPage() {
  const perf = { lags: [], longTasks: [], frames: 0, since: performance.now() };
  perf.reset = () => { perf.lags = []; perf.longTasks = []; perf.frames = 0; perf.since = performance.now(); };
  let expected = performance.now() + 50;
  setInterval(() => {
    const now = performance.now();
    perf.lags.push(Math.max(0, now - expected));
    expected = now + 50;
  }, 50);
  try {
    new PerformanceObserver(list => { for (const e of list.getEntries()) perf.longTasks.push(e.duration); })
      .observe({ type: 'longtask', buffered: false });
  } catch { perf.noLongTask = true; }
  const frame = () => { perf.frames++; requestAnimationFrame(frame); };
  requestAnimationFrame(frame);
  window.__perf = perf;
}

/** Nearest-rank percentile p of xs (null when empty), and a figure to one decimal. */
export const pct = (xs, p) => {
  if (!xs.length) return null;
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.floor((p / 100) * s.length))];
};
export const round = v => (v === null || v === undefined ? null : Math.round(v * 10) / 10);

export class CheckFailed extends Error {}
export const fail = msg => { throw new CheckFailed(msg); };

/**
 * Numbered steps: `step(name, fn)` runs fn, prints `ok NAME`, and on its error or on an error
 * the page logged (`pageErrors`) takes a screenshot (`shot`, in `artifacts`), prints the
 * summary as JSON and exits 1. `state()` gives the browser and page of the moment.
 */
export function makeSteps({ summary, pageErrors, artifacts, shot, state }) {
  const started = Date.now();
  async function abort(msg) {
    console.error(`FAIL ${msg}`);
    const { browser, page } = state();
    if (page) await page.screenshot({ path: path.join(artifacts, shot), fullPage: true }).catch(() => {});
    summary.error = msg;
    console.log(JSON.stringify(summary, null, 2));
    if (browser) await browser.close().catch(() => {});
    process.exit(1);
  }
  async function step(name, fn) {
    const t0 = Date.now();
    try {
      await fn();
    } catch (e) {
      await abort(`step "${name}" failed: ${e instanceof CheckFailed ? e.message : e.stack ?? e}`);
    }
    if (pageErrors.length) await abort(`step "${name}": the page logged errors:\n  ${pageErrors.join('\n  ')}`);
    summary.steps_ms[name] = Date.now() - started;
    console.log(`ok   ${name} (${Date.now() - t0} ms)`);
  }
  return { step, abort, started };
}

/** The lines of `host_console history --json` for one alarm, oldest first. */
export function historyLines(hostConsole, db, alarmId) {
  const out = execFileSync(hostConsole, ['history', '--db', db, '--json'], { encoding: 'utf8', maxBuffer: 64 << 20 });
  const lines = [];
  for (const line of out.split('\n')) {
    if (!line.trim().startsWith('{')) continue;
    try { const j = JSON.parse(line); if (j.alarm_id === alarmId) lines.push(j); } catch { /* not a JSON line */ }
  }
  return lines.sort((a, b) => (a.id ?? 0) - (b.id ?? 0));
}
