#!/usr/bin/env node
// End-to-end check of host_console's web console over HTTPS with a login, in headless Chromium
// (playwright-core): nothing without a session, a wrong password refused, the login and its
// cookie flags, the first alarm acknowledged as the logged-in operator (on the page and in
// SQLite), an acknowledgement naming someone else refused, logout ending the session.
//
//   node tests/web/console_tls_e2e.mjs --url https://127.0.0.1:8443/ --db out/alarms.sqlite \
//        --host-console build/bin/host_console --user alice --password PW --artifacts out/web \
//        [--timeout S]
//
// Expects a running platoon (scenario C), a fresh alarm database and a console started with
// --tls-cert/--tls-key (a self-signed certificate is fine: HTTPS errors are ignored) and
// --users holding USER. Prints one line per step, then a JSON summary; exits 0 on success.

import fs from 'node:fs';
import path from 'node:path';

import { fail, historyLines, launchChromium, makeSteps, parseArgs } from './e2e_lib.mjs';

const { opts, usage } = parseArgs(process.argv.slice(2), {
  name: 'console_tls_e2e',
  required: ['url', 'db', 'hostConsole', 'user', 'password', 'artifacts'],
  defaults: { timeout: 60 },
  usageLine: 'node console_tls_e2e.mjs --url URL --db DB --host-console BIN --user NAME --password PW --artifacts DIR [--timeout S]',
});
opts.timeout = Number(opts.timeout);
if (!(opts.timeout > 0)) usage('--timeout: expected seconds > 0');
if (!opts.url.startsWith('https://')) usage('--url: expected an https:// URL');

const timeoutMs = opts.timeout * 1000;
const summary = { ok: false, url: opts.url, user: opts.user, alarm_acked: null, ack_operator: null, cookie: null, steps_ms: {} };
const pageErrors = [];
let browser = null;
let page = null;

const { step, abort, started } = makeSteps({
  summary, pageErrors, artifacts: opts.artifacts, shot: 'web_console_tls_failure.png', state: () => ({ browser, page }),
});

// The browser reports every 401 (the login page asking whether there is a session, a wrong
// password) as a failed resource: expected here, as is the 403 step 7 asks for; anything else
// on the console is an error.
let expect403 = false;
const isExpectedRefusal = text => {
  const m = text.match(/Failed to load resource: the server responded with a status of (\d+)/);
  return m !== null && (m[1] === '401' || (expect403 && m[1] === '403'));
};

function watchPage(p) {
  p.on('pageerror', e => pageErrors.push(`pageerror: ${e.message}`));
  p.on('console', m => {
    if (m.type() === 'error' && !isExpectedRefusal(m.text())) pageErrors.push(`console.error: ${m.text()}`);
  });
}

const rowSel = id => `tr.alarm-row[data-alarm-id="${id}"]`;  // ids are [A-Za-z0-9_/] only
const api = route => new URL(route, opts.url).toString();

const historyOf = alarmId => historyLines(opts.hostConsole, opts.db, alarmId);

/** Checks that a request answered `status` with the API's JSON error. */
async function expectError(res, status, what) {
  if (res.status() !== status) fail(`${what}: status ${res.status()}, expected ${status}`);
  let body;
  try { body = await res.json(); } catch { fail(`${what}: answer is not JSON`); }
  if (typeof body?.error !== 'string' || body.status !== status) fail(`${what}: not the API's JSON error: ${JSON.stringify(body)}`);
  return body.error;
}

async function main() {
  fs.mkdirSync(opts.artifacts, { recursive: true });
  browser = await launchChromium();
  const context = await browser.newContext({ ignoreHTTPSErrors: true, viewport: { width: 1440, height: 900 } });
  page = await context.newPage();
  watchPage(page);
  let alarmId = null;
  let token = null;

  await step('1 without a session: API 401, the page sent to the login', async () => {
    for (const route of ['/api/state', '/api/events', '/api/history', '/api/session', '/app.js', '/js/plots.js']) {
      const why = await expectError(await context.request.get(api(route)), 401, `GET ${route}`);
      if (!/log in/.test(why)) fail(`GET ${route}: "${why}" does not say to log in`);
    }
    await expectError(await context.request.post(api('/api/alarms/p0%2Fsystem%2Fr1/ack'), { data: {} }), 401, 'POST ack');
    const root = await context.request.get(api('/'), { maxRedirects: 0 });
    if (root.status() !== 303 || root.headers().location !== '/login.html') fail(`GET /: ${root.status()} to ${root.headers().location}, expected 303 to /login.html`);
    await page.goto(opts.url, { waitUntil: 'domcontentloaded', timeout: 30000 });
    if (new URL(page.url()).pathname !== '/login.html') fail(`the page opened ${page.url()}, expected the login page`);
    await page.waitForSelector('#login-form', { timeout: 10000 });
    await page.screenshot({ path: path.join(opts.artifacts, 'web_console_login.png') });
  });

  await step('2 a wrong password is refused', async () => {
    await page.fill('#login-user', opts.user);
    await page.fill('#login-password', `${opts.password}-wrong`);
    await page.click('#login-submit');
    await page.waitForSelector('#login-error:not([hidden])', { timeout: 15000 })
      .catch(() => fail('no error shown for a wrong password'));
    const text = await page.locator('#login-error').textContent();
    if (!/wrong user name or password/.test(text)) fail(`wrong password: the page says "${text}"`);
    if (new URL(page.url()).pathname !== '/login.html') fail(`after a wrong password the page is ${page.url()}`);
    if ((await context.cookies()).some(c => c.name === 'fdi_session')) fail('a wrong password set a session cookie');
  });

  await step('3 login: the console opens, live, as the user', async () => {
    await page.fill('#login-user', opts.user);
    await page.fill('#login-password', opts.password);
    await page.click('#login-submit');
    await page.waitForURL(u => new URL(u).pathname === '/', { timeout: 15000 })
      .catch(async () => fail(`login did not open the console (error: "${await page.locator('#login-error').textContent().catch(() => '')}")`));
    await page.waitForSelector('#connection[data-state=live]', { timeout: 30000 })
      .catch(() => fail('#connection never reached data-state=live within 30 s'));
    const shown = await page.evaluate(() => ({
      user: document.querySelector('#session-user')?.textContent,
      sessionHidden: document.querySelector('#session').hidden,
      operatorHidden: document.querySelector('.operator').hidden,
    }));
    if (shown.user !== opts.user || shown.sessionHidden) fail(`the header shows user ${JSON.stringify(shown.user)} (hidden: ${shown.sessionHidden})`);
    if (!shown.operatorHidden) fail('the free-text operator field is shown while logged in');
  });

  await step('4 the session cookie is HttpOnly, Secure, SameSite=Strict', async () => {
    const cookie = (await context.cookies()).find(c => c.name === 'fdi_session');
    if (!cookie) fail('no fdi_session cookie');
    summary.cookie = { httpOnly: cookie.httpOnly, secure: cookie.secure, sameSite: cookie.sameSite, path: cookie.path, session: cookie.expires === -1 };
    if (!cookie.httpOnly) fail('fdi_session is not HttpOnly');
    if (!cookie.secure) fail('fdi_session is not Secure');
    if (cookie.sameSite !== 'Strict') fail(`fdi_session SameSite=${cookie.sameSite}`);
    if (cookie.path !== '/') fail(`fdi_session Path=${cookie.path}`);
    if (!/^[0-9a-f]{64}$/.test(cookie.value)) fail('fdi_session is not 32 random bytes in hex');
    if ((await page.evaluate(() => document.cookie)).includes('fdi_session')) fail("the page's scripts can read fdi_session");
    token = cookie.value;
    const s = await (await context.request.get(api('/api/session'))).json();
    if (s.user !== opts.user || s.login !== true) fail(`GET /api/session: ${JSON.stringify(s)}`);
  });

  await step('5 the first alarm acknowledged from the page, as the user', async () => {
    await page.waitForSelector('tr.alarm-row', { timeout: timeoutMs })
      .catch(() => fail(`no tr.alarm-row within ${opts.timeout} s`));
    const first = page.locator('tr.alarm-row').first();
    alarmId = await first.getAttribute('data-alarm-id');
    const isa = await first.getAttribute('data-isa-state');
    if (!['unacknowledged', 'cleared_unacknowledged'].includes(isa)) fail(`first alarm ${alarmId} is ${isa} (is the database fresh?)`);
    summary.alarm_acked = alarmId;
    console.log(`     alarm ${alarmId} (${isa})`);
    await page.locator(`${rowSel(alarmId)} button.ack`).click({ timeout: 10000 });
    await page.waitForFunction(id => {
      const a = window.fdiConsole.alarms.get(id);
      return a && (a.isa_state === 'acknowledged' || a.isa_state === 'cleared');
    }, alarmId, { timeout: 15000 })
      .catch(async () => fail(`alarm ${alarmId} not acknowledged 15 s after the click (toast: "${await page.locator('#toast').textContent()}")`));
    const entry = await page.evaluate(id => window.fdiConsole.alarms.get(id), alarmId);
    summary.ack_operator = entry.ack_operator;
    if (entry.ack_operator !== opts.user) fail(`the page says ${alarmId} was acknowledged by ${JSON.stringify(entry.ack_operator)}`);
    // Where the row is still shown (it may leave the default view once cleared), it says who.
    const row = page.locator(rowSel(alarmId));
    if (await row.count()) {
      const text = await row.textContent();
      if (!text.includes(opts.user)) fail(`the row of ${alarmId} does not name ${opts.user}: "${text}"`);
    }
  });

  await step('6 the acknowledgement is stored in SQLite with the user', async () => {
    const deadline = Date.now() + 10000;
    let last = null;
    for (;;) {
      const lines = historyOf(alarmId);
      last = lines[lines.length - 1] ?? null;
      if (last?.acknowledged === true) break;
      if (Date.now() > deadline) fail(`host_console history --json: latest line of ${alarmId} is ${JSON.stringify(last)}`);
      await new Promise(r => setTimeout(r, 500));
    }
    if (last.ack_operator !== opts.user) fail(`SQLite says ${alarmId} was acknowledged by ${JSON.stringify(last.ack_operator)}`);
  });

  await step('7 an acknowledgement naming another operator is refused', async () => {
    expect403 = true;
    const r = await page.evaluate(async id => {
      const res = await fetch(`/api/alarms/${encodeURIComponent(id)}/ack`, {
        method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ operator: 'mallory' }),
      });
      return { status: res.status, body: await res.json().catch(() => null) };
    }, alarmId);
    await page.waitForTimeout(200);  // the browser's report of the 403 arrives after the answer
    expect403 = false;
    if (r.status !== 403 || !/logged in as/.test(r.body?.error ?? '')) fail(`ack as mallory: ${r.status} ${JSON.stringify(r.body)}`);
    await page.screenshot({ path: path.join(opts.artifacts, 'web_console_tls.png'), fullPage: true });
  });

  await step('8 logout ends the session', async () => {
    await page.click('#logout');
    await page.waitForURL(u => new URL(u).pathname === '/login.html', { timeout: 15000 })
      .catch(() => fail(`after logout the page is ${page.url()}`));
    if ((await context.cookies()).some(c => c.name === 'fdi_session')) fail('the session cookie is still in the browser');
    // The old token, sent on purpose: the server has ended it.
    const headers = { Cookie: `fdi_session=${token}` };
    await expectError(await context.request.get(api('/api/state'), { headers }), 401, 'GET /api/state with the old session');
    await expectError(await context.request.get(api('/api/events'), { headers }), 401, 'GET /api/events with the old session');
    // And the console page itself sends the browser to the login again.
    await page.goto(opts.url, { waitUntil: 'domcontentloaded', timeout: 30000 });
    if (new URL(page.url()).pathname !== '/login.html') fail(`after logout / opened ${page.url()}`);
  });

  summary.ok = true;
  summary.total_ms = Date.now() - started;
  await browser.close();
  console.log(JSON.stringify(summary, null, 2));
}

main().catch(e => abort(`unexpected: ${e.stack ?? e}`));
