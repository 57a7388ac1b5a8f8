// platoon-fdi web console: the login page (POST /api/login, services/host_console/web/API.md).
// On success the session cookie is set by the server (HttpOnly: this script never sees it) and
// the page goes to the console.

const $ = sel => document.querySelector(sel);

function showError(message) {
  const e = $('#login-error');
  e.textContent = message;
  e.hidden = false;
}

async function login(ev) {
  ev.preventDefault();
  $('#login-error').hidden = true;
  const button = $('#login-submit');
  button.disabled = true;
  try {
    const res = await fetch('/api/login', {
      method: 'POST',
      headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ user: $('#login-user').value, password: $('#login-password').value }),
    });
    const body = await res.json().catch(() => null);
    if (res.ok) {
      window.location.replace('/');
      return;
    }
    showError(body?.error ?? `HTTP ${res.status}`);
    $('#login-password').value = '';
    $('#login-password').focus();
  } catch (e) {
    showError(`cannot reach the console: ${e.message}`);
  } finally {
    button.disabled = false;
  }
}

async function main() {
  $('#login-form').addEventListener('submit', login);
  // Logged in already (a second tab): straight to the console. No login on this console: too.
  const res = await fetch('/api/session').catch(() => null);
  if (res?.ok) window.location.replace('/');
}

main();
