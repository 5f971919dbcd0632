// @ts-check
// The wind input: parsing the sounding or the table into the store, the error shown beside it,
// and the winds the planner uses (after the wind speed cap) that every view draws.

import { $, $textarea } from './dom.js';
import { toScenario } from './state.js';
import { renderWindReport } from './report.js';
import { store, describe } from './store.js';
import { drawWind } from './draw.js';
import { renderReleaseGeo } from './results.js';

export function showWindPanels() {
  $('wind-sounding').hidden = store.state.wind.kind !== 'sounding';
  $('wind-constant').hidden = store.state.wind.kind !== 'constant';
  $('wind-table').hidden = store.state.wind.kind !== 'table';
}

export function setWindError(message) {
  store.windError = message;
  $('wind-error').textContent = message || '';
  const ta = $('wind-text');
  if (message) ta.setAttribute('aria-invalid', 'true');
  else ta.removeAttribute('aria-invalid');
}

export function parseWindNow() {
  store.report = null;
  setWindError(null);
  if (store.state.wind.kind === 'table') {
    parseTable($textarea('wind-table-text').value);
    if (!store.state.wind.levels.length && !store.windError) setWindError('Table: enter at least one level (height m AGL, from °, speed m/s).');
  }
  if (store.state.wind.kind === 'sounding') {
    if (!store.state.wind.text.trim()) {
      setWindError('Paste a sounding or open a file (or choose a constant wind).');
    } else {
      try {
        const elev = store.state.target.elevation_m;
        store.report = store.pp.parseWind(store.state.wind.text, store.state.wind.pick, Number.isFinite(elev) ? elev : undefined);
      } catch (e) {
        setWindError(`Sounding: ${describe(e)}`);
      }
    }
  }
  renderReport();
  refreshUsedWind();
  drawWind();
  renderReleaseGeo();
  // What was parsed, for tests and assistive tools: the text length and the outcome.
  $('wind-fieldset').dataset.parsed = `${store.state.wind.kind}:${store.state.wind.text.length}:${store.report ? 'ok' : 'error'}`;
}

/**
 * The winds the planner uses (the core's windUsed: the input after the scenario's wind speed cap)
 * for the wind views, and the notice saying what the cap changed. Without a valid scenario the
 * views fall back to the winds as given and the notice is hidden.
 */
export function refreshUsedWind() {
  store.usedWind = null;
  try {
    if (!(store.state.wind.kind !== 'constant' && store.windError)) store.usedWind = store.pp.windUsed(toScenario(store.state, store.presets));
  } catch {
    store.usedWind = null; // the plan reports the error next to its input
  }
  const notice = $('wind-notice');
  const a = store.usedWind?.adjustment;
  notice.hidden = !a;
  notice.textContent = a ? `${a.notice} Every view, plan, simulation, release map and Monte Carlo uses these winds.` : '';
  const fs = $('wind-fieldset');
  if (a) {
    fs.dataset.windAdjusted = a.rule;
    fs.dataset.windAdjustedLevels = String(a.levels.length);
  } else {
    delete fs.dataset.windAdjusted;
    delete fs.dataset.windAdjustedLevels;
  }
}

export function parseTable(text) {
  const levels = [];
  const lines = text.split('\n');
  for (let i = 0; i < lines.length; i++) {
    const line = lines[i].trim();
    if (!line || line.startsWith('#')) continue;
    const parts = line.split(/[\s,;]+/).map(Number);
    if (parts.length !== 3 || parts.some((v) => !Number.isFinite(v))) {
      setWindError(`Table line ${i + 1}: expected height (m AGL), from (°), speed (m/s)`);
      $('wind-table-text').setAttribute('aria-invalid', 'true');
      return null;
    }
    levels.push({ height_agl_m: parts[0], from_deg: parts[1], speed_ms: parts[2] });
  }
  if (levels.length > 5000) {
    setWindError('Table: at most 5000 levels');
    return null;
  }
  setWindError(null);
  $('wind-table-text').removeAttribute('aria-invalid');
  return levels;
}

export function renderReport() {
  renderWindReport(store.report, store.state.wind.pick);
}
