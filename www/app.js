// Demo page: pick a canopy preset, show its glide performance computed by the wasm core.
// All text goes in through textContent (never innerHTML).
import init, { canopyPreset, glidePerformance, version } from '/pkg/web/parafoil_planner.js';

const $ = (id) => {
  const el = document.getElementById(id);
  if (!el) throw new Error(`page is missing #${id}`);
  return el;
};

/** Rows of the performance table: [label, key of GlidePerformance, unit, decimals]. */
const ROWS = [
  ['Glide angle γ_G', 'glide_angle_deg', '°', 1],
  ['Sink rate', 'sink_rate_ms', 'm/s', 2],
  ['Minimum turn radius (full ψ̇max)', 'min_turn_radius_m', 'm', 1],
  ['Planning turn radius', 'planning_turn_radius_m', 'm', 1],
  ['Altitude per full turn', 'altitude_per_turn_m', 'm', 1],
];

function cell(tag, text, className) {
  const el = document.createElement(tag);
  el.textContent = text;
  if (className) el.className = className;
  return el;
}

function showStatus(message, isError = false) {
  const status = $('status');
  status.textContent = message;
  status.classList.toggle('error', isError);
}

function render(presetId) {
  const table = $('performance');
  const body = $('performance-body');
  table.dataset.ready = 'false';
  try {
    const spec = canopyPreset(presetId);
    const perf = glidePerformance(spec);
    $('canopy-name').textContent = spec.name;
    const rows = ROWS.map(([label, key, unit, decimals]) => {
      const tr = document.createElement('tr');
      tr.dataset.key = key;
      tr.append(cell('th', label), cell('td', perf[key].toFixed(decimals), 'num'), cell('td', unit));
      tr.firstChild.setAttribute('scope', 'row');
      return tr;
    });
    body.replaceChildren(...rows);
    table.dataset.preset = presetId;
    table.dataset.ready = 'true';
    showStatus('');
  } catch (e) {
    body.replaceChildren();
    showStatus(`Could not compute the performance: ${e instanceof Error ? e.message : String(e)}`, true);
  }
}

async function main() {
  await init();
  $('version').textContent = `parafoil-planner ${version()}`;
  const select = $('preset');
  // Show the presets' display names (from the core) while keeping ids as values.
  for (const option of select.options) {
    option.textContent = canopyPreset(option.value).name;
  }
  select.disabled = false;
  select.addEventListener('change', () => render(select.value));
  render(select.value);
}

main().catch((e) => {
  showStatus(`The planner failed to load: ${e instanceof Error ? e.message : String(e)}`, true);
  throw e;
});
