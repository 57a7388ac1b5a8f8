// Session (a console started with --users needs a login; API.md).

import { $ } from './helpers.js';
import { state } from './state.js';

export function toLogin() { window.location.replace('/login.html'); }

/** Reads GET /api/session into state.session; false (and off to the login page) on 401. */
export async function checkSession() {
  let res;
  try { res = await fetch('/api/session'); } catch { return true; }  // server down: retry later
  if (res.status === 401) { toLogin(); return false; }
  const body = await res.json().catch(() => null);
  if (!res.ok || !body) return true;
  state.session = body;
  const loggedIn = body.login === true && typeof body.user === 'string';
  $('#session').hidden = !loggedIn;
  $('.operator').hidden = loggedIn;
  if (loggedIn) $('#session-user').textContent = body.user;
  return true;
}

export async function logout() {
  await fetch('/api/logout', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: '{}' }).catch(() => {});
  toLogin();
}
