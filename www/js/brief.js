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
import { store, geoReference, groundElevation, keepStatus, describe } from './store.js';
import { releaseGeoText, latLonSuffix } from './release-entry.js';
import { canvasPng, download } from './export.js';

/** The wind the plan uses, with its source and time. */
function windSource() {
  const w = store.state.wind;
  if (w.kind === 'constant') return `constant wind from ${fmt(w.from_deg, 0)}° true at ${showSpeed(w.speed_mps)} (typed)`;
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
    p ? ['Plan', `${p.kind.replace(/-/g, ' ')}, η ${fmt(p.altitude_margin, 2)}${p.flare_height_m > 0 ? ` to the ${showLength(p.flare_height_m)} flare height` : ''}, final heading ${fmt(p.final_heading_deg, 0)}° true, surface wind from ${fmt(p.surface_wind_from_deg, 0)}° at ${showSpeed(p.surface_wind_mps)}`] : ['Plan', 'none (see the warnings)'],
  ];
  if (c) {
    rows.push(['Run-in', `${fmt(c.heading_deg, 0)}° true at ${showSpeed(c.ground_speed_mps)}, ${showLength(c.altitude_agl_m)} AGL, ${showLength(c.length_m)} from ${showLength(c.entry_north_m)} north, ${showLength(c.entry_east_m)} east${latLonSuffix(c.entry_north_m, c.entry_east_m)}`]);
    const where = (/** @type {any} */ q) => `${showLength(q.north_m)} north, ${showLength(q.east_m)} east${latLonSuffix(q.north_m, q.east_m)}`;
    rows.push(['CARP', c.carp ? `${where(c.carp)}, ${fmt(c.carp.time_s, 1)} s after the entry point, η at opening ${fmt(c.carp.altitude_margin, 2)}${c.flare_height_m > 0 ? ` above the ${showLength(c.flare_height_m)} flare height` : ''}` : `none: no point of the run-in reaches the target with η ≥ ${fmt(c.reserve, 1)}`]);
    c.windows.forEach((/** @type {any} */ w, /** @type {number} */ i) => {
      rows.push([c.windows.length > 1 ? `Window ${i + 1}` : 'Release window', `green light ${fmt(w.green.time_s, 1)} s at ${where(w.green)}; red light ${fmt(w.red.time_s, 1)} s at ${where(w.red)}; ${fmt(w.duration_s, 1)} s open (times after the entry point)`]);
    });
  } else rows.push(['Run-in', 'no drop plan (turn on the aircraft run-in)']);
  rows.push(f
    ? ['Touchdown', `${showSpeed(f.touchdown_horizontal_mps)} horizontal, ${showSpeed(f.touchdown_vertical_mps)} vertical, heading ${fmt(f.final_heading_deg, 0)}° true (required ${fmt(f.required_heading_deg, 0)}°), miss ${showLength(f.miss_m, 1)}${store.replay ? ` (Monte Carlo run ${store.replay.run + 1})` : ''}`]
    : ['Touchdown', 'not simulated']);
  rows.push(st
    ? ['Monte Carlo', `CEP50 ${showLength(st.cep50_m, 1)}, CEP90 ${showLength(st.cep90_m, 1)} over ${st.runs - failedCount(st)} landed of ${st.runs} runs (${failedCount(st)} failed, ${st.unreachable_runs} out of reach at release); heading error mean ${fmt(st.heading_error_mean_deg, 1)}°; touchdown mean ${showSpeed(st.touchdown_horizontal_mean_mps)} horizontal, ${showSpeed(st.touchdown_vertical_mean_mps)} vertical`]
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

/**
 * Lines of `text` no wider than `width` px in the context's font (words kept whole; a word
 * wider than the line stands alone).
 * @param {CanvasRenderingContext2D} ctx @param {string} text @param {number} width
 */
function wrap(ctx, text, width) {
  const lines = [];
  let line = '';
  for (const word of text.split(/\s+/).filter(Boolean)) {
    const next = line ? `${line} ${word}` : word;
    if (line && ctx.measureText(next).width > width) {
      lines.push(line);
      line = word;
    } else line = next;
  }
  if (line) lines.push(line);
  return lines.length ? lines : [''];
}

const PNG_WIDTH = 1600;
const PNG_MARGIN = 36;
const PNG_FONT = '18px system-ui, sans-serif';
const PNG_BOLD = '600 18px system-ui, sans-serif';
const PNG_LINE = 25;

/**
 * The brief on one canvas: its facts, the ground track and release map as drawn, its warnings.
 * Laid out twice: once to measure its height, once to draw at that height.
 * @returns {HTMLCanvasElement}
 */
export function briefCanvas() {
  const rows = facts();
  const list = warnings();
  const pics = [['view-track', 'Ground track'], ...(store.releaseMap ? [['view-release', 'Release map (η over release points)']] : [])]
    .map(([id, caption]) => ({ canvas: /** @type {HTMLCanvasElement | null} */ (document.getElementById(id)), caption }))
    .filter((p) => p.canvas && p.canvas.width > 0 && p.canvas.height > 0);
  const out = document.createElement('canvas');
  out.width = PNG_WIDTH;
  out.height = 10;
  const ctx = out.getContext('2d');
  if (!ctx) throw new Error('this browser gives no 2-D canvas');
  const layout = (/** @type {boolean} */ draw) => {
    const inner = PNG_WIDTH - 2 * PNG_MARGIN;
    ctx.textBaseline = 'top';
    ctx.textAlign = 'left';
    if (draw) {
      ctx.fillStyle = '#fff';
      ctx.fillRect(0, 0, out.width, out.height);
      ctx.fillStyle = '#000';
    }
    let y = PNG_MARGIN;
    ctx.font = '600 30px system-ui, sans-serif';
    if (draw) ctx.fillText('Drop brief', PNG_MARGIN, y);
    y += 46;
    ctx.font = PNG_BOLD;
    const keyWidth = Math.max(...rows.map(([k]) => ctx.measureText(k).width)) + 18;
    for (const [k, v] of rows) {
      ctx.font = PNG_FONT;
      const lines = wrap(ctx, v, inner - keyWidth);
      if (draw) {
        lines.forEach((l, i) => ctx.fillText(l, PNG_MARGIN + keyWidth, y + i * PNG_LINE));
        ctx.font = PNG_BOLD;
        ctx.fillText(k, PNG_MARGIN, y);
      }
      y += lines.length * PNG_LINE + 4;
    }
    y += 12;
    const picWidth = (inner - PNG_MARGIN) / 2;
    let tallest = 0;
    pics.forEach((p, i) => {
      const c = /** @type {HTMLCanvasElement} */ (p.canvas);
      const hh = (picWidth * c.height) / c.width;
      tallest = Math.max(tallest, hh);
      const x = PNG_MARGIN + i * (picWidth + PNG_MARGIN);
      if (draw) {
        ctx.drawImage(c, x, y, picWidth, hh);
        ctx.strokeStyle = '#999';
        ctx.lineWidth = 1;
        ctx.strokeRect(x + 0.5, y + 0.5, picWidth - 1, hh - 1);
        ctx.font = '15px system-ui, sans-serif';
        ctx.fillText(p.caption, x, y + hh + 6);
      }
    });
    if (pics.length) y += tallest + 34;
    ctx.font = '600 22px system-ui, sans-serif';
    if (draw) ctx.fillText('Warnings', PNG_MARGIN, y);
    y += 34;
    ctx.font = PNG_FONT;
    for (const w of list.length ? list : ['None.']) {
      const lines = wrap(ctx, w, inner - 24);
      if (draw) lines.forEach((l, i) => ctx.fillText(`${i === 0 && list.length ? '• ' : ''}${l}`, PNG_MARGIN + (i === 0 || !list.length ? 0 : 18), y + i * PNG_LINE));
      y += lines.length * PNG_LINE + 2;
    }
    return Math.ceil(y + PNG_MARGIN);
  };
  out.height = layout(false);
  layout(true);
  return out;
}

/** Wires "Print brief", "Brief PNG" and the browser's own printing (the brief is rebuilt before either). */
export function installBrief() {
  $('btn-brief').addEventListener('click', () => {
    buildBrief();
    window.print();
  });
  $('btn-brief-png').addEventListener('click', async () => {
    try {
      download(await canvasPng(briefCanvas()), 'parafoil-brief.png');
      keepStatus('Exported parafoil-brief.png (the drop brief as one picture).');
    } catch (e) {
      keepStatus(`The brief could not be exported: ${describe(e)}`, true);
    }
  });
  window.addEventListener('beforeprint', buildBrief);
}
