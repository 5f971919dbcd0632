// @ts-check
// The printable one-page drop brief (issue 15): what a planner briefs on the day, built from the
// store into #brief when "Print brief" is pressed or the browser prints (beforeprint), shown only
// in print (style.css @media print hides everything else). The ground track and the release map
// are copied into it as pictures (canvas copies: the page's CSP allows no data: images). Text
// through textContent only.

import { h, $, replaceChildren, fmt } from './dom.js';
import { showLength, showSpeed } from './units.js';
import { formatLatLon } from './geo.js';
import { failedCount } from './mc.js';
import { store, geoReference, groundElevation } from './store.js';
import { releaseGeoText, latLonSuffix } from './release-entry.js';

/** The wind the plan uses, with its source and time. */
function windSource() {
  const w = store.state.wind;
  if (w.kind === 'constant') return `constant wind from ${fmt(w.from_deg, 0)}° true at ${showSpeed(w.speed_ms)} (typed)`;
  if (w.kind === 'table') return `wind table typed on the page (${w.levels.length} levels)`;
  const r = /** @type {any} */ (store.report);
  if (!r) return 'sounding (not parsed: see the warnings)';
  const st = r.station || {};
  const station = typeof st === 'string' ? st : [st.identifier, st.name, st.number].filter(Boolean).join(' · ');
  return `${r.format_label || r.format}${station ? `, station ${station}` : ''}${r.time ? `, time ${r.time}` : ', time not given'}`;
}

/** [term, text] rows of the brief's facts. */
function facts() {
  const s = store.state;
  const spec = s.canopy.spec;
  const g = geoReference();
  const ground = groundElevation();
  const c = store.drop?.carp;
  const p = store.flight?.initial_plan || store.plan;
  const f = store.flight;
  const st = store.mc?.stats;
  /** @type {([string, string] | null)[]} */
  const rows = [
    ['Brief made', `${new Date().toISOString().slice(0, 16).replace('T', ' ')} UTC`],
    ['Wind source', windSource()],
    ['Canopy', `${spec.name || s.canopy.preset}, suspended mass ${fmt(spec.mass_kg, 1)} kg`],
    ['Target', g ? `${formatLatLon(g.latitude_deg, g.longitude_deg)}, elevation ${ground !== null ? `${showLength(ground)} MSL` : 'not set (0 MSL taken)'}` : 'local frame (no latitude/longitude set)'],
    ['Release', releaseGeoText().replace(/^Release (at )?/, '').replace(/\.$/, '')],
    p ? ['Plan', `${p.kind.replace(/-/g, ' ')}, η ${fmt(p.altitude_margin, 2)}, final heading ${fmt(p.final_heading_deg, 0)}° true, surface wind from ${fmt(p.surface_wind_from_deg, 0)}° at ${showSpeed(p.surface_wind_ms)}`] : ['Plan', 'none (see the warnings)'],
  ];
  if (c) {
    rows.push(['Run-in', `${fmt(c.heading_deg, 0)}° true at ${showSpeed(c.ground_speed_ms)}, ${showLength(c.altitude_agl_m)} AGL, ${showLength(c.length_m)} from ${showLength(c.entry_north_m)} north, ${showLength(c.entry_east_m)} east${latLonSuffix(c.entry_north_m, c.entry_east_m)}`]);
    const where = (/** @type {any} */ q) => `${showLength(q.north_m)} north, ${showLength(q.east_m)} east${latLonSuffix(q.north_m, q.east_m)}`;
    rows.push(['CARP', c.carp ? `${where(c.carp)}, ${fmt(c.carp.time_s, 1)} s after the entry point, η at opening ${fmt(c.carp.altitude_margin, 2)}` : `none: no point of the run-in reaches the target with η ≥ ${fmt(c.reserve, 1)}`]);
    c.windows.forEach((/** @type {any} */ w, /** @type {number} */ i) => {
      rows.push([c.windows.length > 1 ? `Window ${i + 1}` : 'Release window', `green light ${fmt(w.green.time_s, 1)} s at ${where(w.green)}; red light ${fmt(w.red.time_s, 1)} s at ${where(w.red)}; ${fmt(w.duration_s, 1)} s open (times after the entry point)`]);
    });
  } else rows.push(['Run-in', 'no drop plan (turn on the aircraft run-in)']);
  rows.push(f
    ? ['Touchdown', `${showSpeed(f.touchdown_horizontal_ms)} horizontal, ${showSpeed(f.touchdown_vertical_ms)} vertical, heading ${fmt(f.final_heading_deg, 0)}° true (required ${fmt(f.required_heading_deg, 0)}°), miss ${showLength(f.miss_m, 1)}${store.replay ? ` (Monte Carlo run ${store.replay.run + 1})` : ''}`]
    : ['Touchdown', 'not simulated']);
  rows.push(st
    ? ['Monte Carlo', `CEP50 ${showLength(st.cep50_m, 1)}, CEP90 ${showLength(st.cep90_m, 1)} over ${st.runs - failedCount(st)} landed of ${st.runs} runs (${failedCount(st)} failed, ${st.unreachable_runs} out of reach at release); heading error mean ${fmt(st.heading_error_mean_deg, 1)}°; touchdown mean ${showSpeed(st.touchdown_horizontal_mean_ms)} horizontal, ${showSpeed(st.touchdown_vertical_mean_ms)} vertical`]
    : ['Monte Carlo', 'not run']);
  return rows.filter((r) => r !== null);
}

/** What a briefer must not miss: out-of-date results, wind warnings, unreachable plans. */
function warnings() {
  const out = [];
  for (const id of ['panel-track', 'panel-release', 'panel-drop', 'panel-mc', 'results']) {
    if (document.getElementById(id)?.dataset.stale) out.push(`${id.replace('panel-', '')}: shown for earlier inputs (out of date)`);
  }
  const p = store.flight?.initial_plan || store.plan;
  if (p?.reachable === false) out.push('the target is out of reach from the release point (η < 0)');
  if (p?.wind_adjustment) out.push(p.wind_adjustment.notice);
  if (store.windError) out.push(`wind: ${store.windError}`);
  const windWarnings = store.state.wind.kind === 'sounding' ? store.report?.warnings || [] : [];
  for (const w of windWarnings.slice(0, 8)) out.push(`wind ${w.line ? `line ${w.line}` : 'file'}: ${w.message}`);
  if (windWarnings.length > 8) out.push(`… and ${windWarnings.length - 8} more wind warnings (parse report)`);
  if (store.state.wind.kind !== 'constant' && store.usedWind?.release_warning) out.push(`wind: ${store.usedWind.release_warning}`);
  if (store.drop?.carp && !store.drop.carp.carp) out.push('no CARP on this run-in');
  if (store.mc?.stats && failedCount(store.mc.stats)) out.push(`${failedCount(store.mc.stats)} Monte Carlo runs failed (left out of the CEPs)`);
  if (geoReference() && groundElevation() === null) out.push('ground elevation not set: MSL heights take the ground as 0 MSL');
  return out;
}

/** A copy of a drawn canvas, as wide as the brief. @param {string} id @param {string} caption */
function picture(id, caption) {
  const src = /** @type {HTMLCanvasElement | null} */ (document.getElementById(id));
  if (!src || !src.width || !src.height) return h('p', { class: 'note', text: `${caption}: not drawn.` });
  const copy = h('canvas', { width: src.width, height: src.height, class: 'brief-picture', attrs: { role: 'img', 'aria-label': src.getAttribute('aria-label') || caption } });
  copy.getContext('2d')?.drawImage(src, 0, 0);
  return h('figure', {}, copy, h('figcaption', { text: caption }));
}

/** Builds the brief from what the page shows now. */
export function buildBrief() {
  const box = $('brief');
  const list = warnings();
  replaceChildren(box, [
    h('h2', { text: 'Drop brief' }),
    h('dl', { id: 'brief-facts' }, facts().map(([k, v]) => [h('dt', { text: k }), h('dd', { text: v, dataset: { field: k.toLowerCase().replace(/[^a-z0-9]+/g, '-') } })])),
    h('div', { class: 'brief-pictures' }, picture('view-track', 'Ground track'), store.releaseMap ? picture('view-release', 'Release map (η over release points)') : null),
    h('h3', { text: 'Warnings' }),
    list.length ? h('ul', { id: 'brief-warnings' }, list.map((w) => h('li', { text: w }))) : h('p', { id: 'brief-warnings', text: 'None.' }),
  ]);
  box.dataset.built = String(store.inputGen);
}

/** Wires "Print brief" and the browser's own printing (the brief is rebuilt before either). */
export function installBrief() {
  $('btn-brief').addEventListener('click', () => {
    buildBrief();
    window.print();
  });
  window.addEventListener('beforeprint', buildBrief);
}
