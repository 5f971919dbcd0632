// @ts-check
// Safe DOM helpers: every piece of text goes in through textContent or a text node, never as HTML.

/**
 * Creates an element. `props` may hold `class`, `text`, `attrs` (set with setAttribute), `dataset`,
 * `on` (event listeners) and any plain DOM property (id, type, value, checked…).
 * Children may be nodes, strings (become text nodes), numbers, null/false (skipped) or arrays.
 */
export function h(tag, props = {}, ...children) {
  const el = document.createElement(tag);
  for (const [key, value] of Object.entries(props || {})) {
    if (value === undefined || value === null) continue;
    if (key === 'class') el.className = value;
    else if (key === 'text') el.textContent = String(value);
    else if (key === 'attrs') for (const [a, v] of Object.entries(value)) el.setAttribute(a, String(v));
    else if (key === 'dataset') Object.assign(el.dataset, value);
    else if (key === 'on') for (const [ev, fn] of Object.entries(value)) el.addEventListener(ev, fn);
    else el[key] = value;
  }
  append(el, children);
  return el;
}

function append(el, children) {
  for (const c of children) {
    if (c === null || c === undefined || c === false) continue;
    if (Array.isArray(c)) append(el, c);
    else if (c instanceof Node) el.appendChild(c);
    else el.appendChild(document.createTextNode(String(c)));
  }
}

/** Replaces all children of `el`. */
export function replaceChildren(el, ...children) {
  el.replaceChildren();
  append(el, children);
}

/**
 * `document.getElementById` that fails loudly when the page and the code disagree.
 * @param {string} id
 * @returns {HTMLElement}
 */
export function $(id) {
  const el = document.getElementById(id);
  if (!el) throw new Error(`page element #${id} is missing`);
  return el;
}

/**
 * `$` for an element of a given kind (HTMLInputElement, HTMLCanvasElement, …): fails loudly on
 * one of another kind too, so that the types tsc checks are the page's.
 * @template {HTMLElement} T
 * @param {string} id
 * @param {{ new (): T, prototype: T }} type
 * @returns {T}
 */
export function byId(id, type) {
  const el = $(id);
  if (!(el instanceof type)) throw new Error(`page element #${id} is not a ${type.name}`);
  return el;
}

/** An `<input>` by id (see `$`). @param {string} id */
export const $input = (id) => byId(id, HTMLInputElement);
/** A `<select>` by id. @param {string} id */
export const $select = (id) => byId(id, HTMLSelectElement);
/** A `<button>` by id. @param {string} id */
export const $button = (id) => byId(id, HTMLButtonElement);
/** A `<canvas>` by id. @param {string} id */
export const $canvas = (id) => byId(id, HTMLCanvasElement);
/** A `<textarea>` by id. @param {string} id */
export const $textarea = (id) => byId(id, HTMLTextAreaElement);
/** A `<progress>` by id. @param {string} id */
export const $progress = (id) => byId(id, HTMLProgressElement);
/** A `<table>` by id. @param {string} id */
export const $table = (id) => byId(id, HTMLTableElement);

/** Escapes text for XML (KML export). */
export function xmlEscape(s) {
  return String(s).replace(/[<>&'"]/g, (c) => ({ '<': '&lt;', '>': '&gt;', '&': '&amp;', "'": '&apos;', '"': '&quot;' })[c]);
}

/** Formats a number with a fixed number of decimals, or an en dash for missing values. */
export function fmt(value, decimals = 1) {
  if (value === null || value === undefined || !Number.isFinite(value)) return '–';
  return value.toFixed(decimals);
}

/**
 * Marks a panel's results out of date (an input they depend on changed) or current again: the
 * panel gets `data-stale="true"` and a visible "Out of date — re-run" banner until they are
 * recomputed.
 */
export function markStale(panelId, stale) {
  const panel = document.getElementById(panelId);
  if (!panel) return;
  let banner = panel.querySelector(':scope > .stale-banner');
  if (stale) {
    panel.dataset.stale = 'true';
    if (!banner) {
      const fresh = h('p', { class: 'stale-banner', role: 'status', text: 'Out of date — re-run: an input these results depend on has changed.' });
      panel.prepend(fresh);
    }
  } else {
    delete panel.dataset.stale;
    banner?.remove();
  }
}
