// @ts-check
// The pure part of the plots: nice ticks, data bounds of layers, and the frame that maps data
// (display units, x right, y up) to CSS pixels of a canvas (y down) and back. No DOM: unit-tested
// in Node (tests/js/scale.test.mjs); plot.js draws with it and the test hook exposes it.

/**
 * A data rectangle.
 * @typedef {{ x0: number, x1: number, y0: number, y1: number }} Box
 */
/**
 * The plotting area of a drawn plot: its CSS-pixel edges, the data window shown and the scale
 * (pixels per data unit) on each axis.
 * @typedef {{ left: number, right: number, top: number, bottom: number, win: Box, sx: number, sy: number,
 *   width: number, height: number }} Frame
 */
/**
 * One thing drawn on a plot. `type` says which fields it reads: line/colorline/points (x, y
 * arrays), circle (cx, cy, r), ellipse (cx, cy, rx, ry, angle), segments ([ax, ay, bx, by, …]),
 * colorline (x, y, codes, colorOf(code), dashOf(code)?: runs of equal code in that code's colour and dash),
 * arrow (x, y, dx, dy, lengthPx?), text, hline/vline, heatmap (x0..y1, nx, ny, values, colormap),
 * windArrows (a screen inset) and legend (items only). Common: label (legend entry), color,
 * dash (canvas line dash: what tells phases apart without colour), width, alpha, noBounds.
 * @typedef {{ type: string, label?: string | null, color?: string, dash?: number[], [field: string]: any }} Layer
 */

/** A "nice" step (1, 2 or 5 × 10^k) giving about `count` intervals over `range`. @param {number} range */
export function niceStep(range, count = 6) {
  if (!(range > 0) || !Number.isFinite(range)) return 1;
  const raw = range / count;
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const r = raw / mag;
  const m = r < 1.5 ? 1 : r < 3.5 ? 2 : r < 7.5 ? 5 : 10;
  return m * mag;
}

/**
 * Tick positions covering [min, max] at a nice step.
 * @param {number} min @param {number} max
 * @returns {{ ticks: number[], step: number }}
 */
export function niceTicks(min, max, count = 6) {
  const step = niceStep(max - min, count);
  const ticks = [];
  const first = Math.ceil(min / step - 1e-9) * step;
  for (let v = first; v <= max + step * 1e-9 && ticks.length < 200; v += step) {
    ticks.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  }
  return { ticks, step };
}

/** A tick's label with as many decimals as the step needs. @param {number} v @param {number} step */
export function tickLabel(v, step) {
  const decimals = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  return v.toFixed(Math.min(decimals, 6));
}

/**
 * The frame of a plotting area `area` (CSS px) showing data window `win`; with `equalAspect` the
 * window is widened on one axis so that one data unit is as long on both.
 * @param {Box} win
 * @param {{ left: number, right: number, top: number, bottom: number, width: number, height: number }} area
 * @param {boolean} equalAspect
 * @returns {Frame}
 */
export function makeFrame(win, area, equalAspect) {
  const { left, right, top, bottom } = area;
  let w = { ...win };
  let sx = (right - left) / (w.x1 - w.x0);
  let sy = (bottom - top) / (w.y1 - w.y0);
  if (equalAspect) {
    const s = Math.min(sx, sy);
    const cx = (w.x0 + w.x1) / 2;
    const cy = (w.y0 + w.y1) / 2;
    const hw = (right - left) / s / 2;
    const hh = (bottom - top) / s / 2;
    w = { x0: cx - hw, x1: cx + hw, y0: cy - hh, y1: cy + hh };
    sx = sy = s;
  }
  return { left, right, top, bottom, win: w, sx, sy, width: area.width, height: area.height };
}

/**
 * Data → CSS pixel (y down).
 * @param {Frame} f @param {number} x @param {number} y
 * @returns {[number, number]}
 */
export function toPixel(f, x, y) {
  return [f.left + (x - f.win.x0) * f.sx, f.bottom - (y - f.win.y0) * f.sy];
}

/**
 * CSS pixel → data.
 * @param {Frame} f @param {number} px @param {number} py
 * @returns {[number, number]}
 */
export function toData(f, px, py) {
  return [f.win.x0 + (px - f.left) / f.sx, f.win.y0 + (f.bottom - py) / f.sy];
}

/** @param {Box} b @param {number} x @param {number} y */
function extend(b, x, y) {
  if (!Number.isFinite(x) || !Number.isFinite(y)) return;
  b.x0 = Math.min(b.x0, x);
  b.x1 = Math.max(b.x1, x);
  b.y0 = Math.min(b.y0, y);
  b.y1 = Math.max(b.y1, y);
}

/**
 * Bounds of all layers that carry data (arrows with pixel length and lines across don't), and of
 * the points in `include`; null when there is none.
 * @param {Layer[]} layers
 * @param {[number, number][]} [include]
 * @returns {Box | null}
 */
export function dataBounds(layers, include) {
  const b = { x0: Infinity, x1: -Infinity, y0: Infinity, y1: -Infinity };
  for (const l of layers) {
    if (l.noBounds) continue;
    if (l.type === 'line' || l.type === 'colorline' || l.type === 'points') {
      for (let i = 0; i < l.x.length; i++) extend(b, l.x[i], l.y[i]);
    } else if (l.type === 'circle') {
      extend(b, l.cx - l.r, l.cy - l.r);
      extend(b, l.cx + l.r, l.cy + l.r);
    } else if (l.type === 'ellipse') {
      const r = Math.max(Math.abs(l.rx), Math.abs(l.ry));
      extend(b, l.cx - r, l.cy - r);
      extend(b, l.cx + r, l.cy + r);
    } else if (l.type === 'heatmap') {
      extend(b, l.x0, l.y0);
      extend(b, l.x1, l.y1);
    } else if (l.type === 'arrow' && !l.lengthPx) {
      extend(b, l.x, l.y);
      extend(b, l.x + l.dx, l.y + l.dy);
    } else if (l.type === 'text' || (l.type === 'arrow' && l.lengthPx)) {
      extend(b, l.x, l.y);
    }
  }
  if (include) for (const [x, y] of include) extend(b, x, y);
  if (!Number.isFinite(b.x0) || !Number.isFinite(b.y0)) return null;
  return b;
}

/**
 * `b` grown by the fraction `pad` of its size on every side; an empty extent (one point, a
 * horizontal line) first gets a width (with `equal`, the other axis's half-extent).
 * @param {Box} b @param {number} pad @param {boolean} equal
 * @returns {Box}
 */
export function padBounds(b, pad, equal) {
  let { x0, x1, y0, y1 } = b;
  if (x1 - x0 < 1e-9) {
    const d = Math.max(Math.abs(x0) * 0.1, equal ? (y1 - y0) / 2 : 0, 1);
    x0 -= d;
    x1 += d;
  }
  if (y1 - y0 < 1e-9) {
    const d = Math.max(Math.abs(y0) * 0.1, equal ? (x1 - x0) / 2 : 0, 1);
    y0 -= d;
    y1 += d;
  }
  const px = (x1 - x0) * pad;
  const py = (y1 - y0) * pad;
  return { x0: x0 - px, x1: x1 + px, y0: y0 - py, y1: y1 + py };
}

/** How many CEP90s the 2 R_min ring may size the Monte Carlo scatter's view to ([`scatterView`]). */
export const SCATTER_RMIN_CAP = 10;

/**
 * The Monte Carlo scatter's view: a square about the target sized for the circles that answer
 * "how close" (CEP90 with 30 % room, 2 R_min with 20 %), not for the farthest landings, which
 * shrank the circles to dots under the points. 2 R_min counts only up to ten CEP90s
 * ([`SCATTER_RMIN_CAP`]): a tight campaign (a big canopy's CEP90 a small share of its turn
 * radius) is drawn about its landings, the rings left partly outside. Returns the half-width and
 * how many landings lie outside it (the page says so under the plot).
 * @param {number[]} xs @param {number[]} ys display units @param {number} cep90 @param {number} twoRmin
 */
export function scatterView(xs, ys, cep90, twoRmin) {
  const cep = Number.isFinite(cep90) && cep90 > 0 ? cep90 : NaN;
  const rings = Number.isFinite(twoRmin) ? 1.2 * twoRmin : 0;
  const half = Math.max(Number.isFinite(cep) ? 1.3 * cep : 0, Number.isFinite(cep) ? Math.min(rings, SCATTER_RMIN_CAP * cep) : rings, 1);
  const outside = xs.filter((x, i) => Math.max(Math.abs(x), Math.abs(ys[i])) > half).length;
  return { half, outside };
}

/**
 * Where to draw a label of w × h CSS px offset (dx, dy) from the pixel (px, py) so it stays inside
 * the plotting area: flipped to the other side of the point along an axis where it would cross an
 * edge (a hodograph's labels at the far levels were cut off). Returns the text's left and middle.
 * @param {number} px @param {number} py @param {number} w @param {number} h @param {number} dx @param {number} dy
 * @param {{ left: number, right: number, top: number, bottom: number }} area
 * @returns {{ x: number, y: number }}
 */
export function labelInside(px, py, w, h, dx, dy, area) {
  let x = px + dx;
  if (x + w > area.right - 2) x = px - Math.abs(dx) - w;
  if (x < area.left + 2) x = Math.min(area.right - 2 - w, Math.max(area.left + 2, x));
  let y = py + dy;
  if (y - h / 2 < area.top + 2) y = py + Math.abs(dy);
  if (y + h / 2 > area.bottom - 2) y = py - Math.abs(dy);
  y = Math.min(area.bottom - 2 - h / 2, Math.max(area.top + 2 + h / 2, y));
  return { x, y };
}
