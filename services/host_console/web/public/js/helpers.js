// Small helpers of the web console: DOM lookups, numbers as text, elements built without HTML
// and the #toast status line.

export const $ = (sel, root = document) => root.querySelector(sel);
export const $$ = (sel, root = document) => Array.from(root.querySelectorAll(sel));

export const isNum = v => typeof v === 'number' && Number.isFinite(v);
export const fmt = (v, digits = 3) => (isNum(v) ? v.toFixed(digits) : '—');
export const numOrNull = v => (isNum(v) ? v : null);
// A diagnosis's component, with the candidates an undetermined one leaves open.
export const componentText = a =>
  (a?.component || '—') + (a?.candidates?.length ? ` (${a.candidates.join(', ')})` : '');

/** Creates an element with text content (never HTML) and optional class/attributes. */
export function el(tag, { text, cls, attrs } = {}) {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text !== undefined && text !== null) e.textContent = String(text);
  if (attrs) for (const [k, v] of Object.entries(attrs)) if (v !== undefined && v !== null) e.setAttribute(k, String(v));
  return e;
}

let toastTimer = null;
/** Shows a short message in the #toast status line. */
export function toast(message, kind = 'error') {
  const t = $('#toast');
  t.textContent = message;
  t.dataset.kind = kind;
  t.hidden = false;
  clearTimeout(toastTimer);
  toastTimer = setTimeout(() => { t.hidden = true; }, 6000);
}
