// The plots' data → pixel transform (www/js/scale.js): what the end-to-end tests click through
// (window.__parafoilTest.toPixel) and what every view is drawn with.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { makeFrame, toPixel, toData, niceStep, niceTicks, tickLabel, dataBounds, padBounds, scatterView, labelInside } from '../../www/js/scale.js';

const AREA = { left: 58, right: 586, top: 26, bottom: 318, width: 600, height: 360 };

test('a frame maps the window corners onto the plotting area, y up', () => {
  const f = makeFrame({ x0: -100, x1: 300, y0: 0, y1: 50 }, AREA, false);
  assert.deepEqual(toPixel(f, -100, 0), [58, 318]); // bottom-left
  assert.deepEqual(toPixel(f, 300, 50), [586, 26]); // top-right
  assert.deepEqual(toPixel(f, 100, 25), [(58 + 586) / 2, (26 + 318) / 2]);
  assert.equal(f.sx, 528 / 400);
  assert.equal(f.sy, 292 / 50);
});

test('toData inverts toPixel', () => {
  const f = makeFrame({ x0: -1234.5, x1: 987.25, y0: -3.5, y1: 17 }, AREA, false);
  for (const [x, y] of [[0, 0], [-1234.5, 17], [500.125, -2], [987.25, -3.5]]) {
    const [px, py] = toPixel(f, x, y);
    const [bx, by] = toData(f, px, py);
    assert.ok(Math.abs(bx - x) < 1e-9 && Math.abs(by - y) < 1e-9, `${x},${y} -> ${px},${py} -> ${bx},${by}`);
  }
});

test('equal aspect: one data unit is as many pixels on both axes, the window centred and widened', () => {
  const win = { x0: -500, x1: 500, y0: -100, y1: 100 };
  const f = makeFrame(win, AREA, true);
  assert.equal(f.sx, f.sy);
  // The tighter axis (x: 528 px for 1000 m) sets the scale; y is widened around its centre.
  assert.equal(f.sx, 528 / 1000);
  assert.equal(f.win.x0, -500);
  assert.equal(f.win.x1, 500);
  assert.ok(f.win.y1 - f.win.y0 > 200);
  assert.equal((f.win.y0 + f.win.y1) / 2, 0);
  const [px0, py0] = toPixel(f, 0, 0);
  const [px1, py1] = toPixel(f, 100, 100);
  assert.ok(Math.abs(px1 - px0 - (py0 - py1)) < 1e-9, 'a 100 × 100 square is square on screen');
});

test('nice ticks: steps of 1, 2 or 5 × 10^k covering the range', () => {
  assert.equal(niceStep(1000, 5), 200);
  assert.equal(niceStep(7, 6), 1);
  assert.equal(niceStep(0.03, 6), 0.005);
  assert.equal(niceStep(0), 1);
  const { ticks, step } = niceTicks(-130, 470, 6);
  assert.equal(step, 100);
  assert.deepEqual(ticks, [-100, 0, 100, 200, 300, 400]);
  assert.equal(tickLabel(0.25, 0.05), '0.25');
  assert.equal(tickLabel(1200, 200), '1200');
});

test('data bounds: lines and points, circles by their radius, non-finite values skipped, noBounds ignored', () => {
  const b = dataBounds([
    { type: 'line', x: [0, 10, NaN], y: [5, -5, 1e9] },
    { type: 'circle', cx: 0, cy: 0, r: 20 },
    { type: 'points', x: [100], y: [3], noBounds: true },
    { type: 'hline', y: 1e6 },
  ]);
  assert.deepEqual(b, { x0: -20, x1: 20, y0: -20, y1: 20 });
  assert.equal(dataBounds([]), null);
  assert.deepEqual(dataBounds([], [[1, 2]]), { x0: 1, x1: 1, y0: 2, y1: 2 });
});

test('padding grows the bounds and gives a point an extent', () => {
  assert.deepEqual(padBounds({ x0: 0, x1: 100, y0: 0, y1: 10 }, 0.1, false), { x0: -10, x1: 110, y0: -1, y1: 11 });
  const p = padBounds({ x0: 5, x1: 5, y0: 5, y1: 5 }, 0, false);
  assert.ok(p.x1 > p.x0 && p.y1 > p.y0);
});

test('the Monte Carlo scatter is sized for the CEP circles, not for a few far landings', () => {
  // 100 landings within 10 m of the target, three 5 km away; CEP90 9 m, 2 R_min 33 m.
  const xs = [];
  const ys = [];
  for (let i = 0; i < 100; i++) {
    xs.push(10 * Math.cos(i));
    ys.push(10 * Math.sin(i));
  }
  xs.push(5000, -4000, 0);
  ys.push(0, 3000, -5000);
  const v = scatterView(xs, ys, 9, 33);
  assert.ok(v.half >= 33 && v.half < 100, `half-width ${v.half}: 2 R_min with room, not 5 km`);
  assert.equal(v.outside, 3, 'the three far landings are counted outside');
  // A wide cloud (every landing within 1 km, CEP90 900 m): the circles and nearly all landings fit.
  const wx = xs.slice(0, 100).map((x) => x * 100);
  const wy = ys.slice(0, 100).map((y) => y * 100);
  const w = scatterView(wx, wy, 900, 33);
  assert.ok(w.half >= 900 * 1.2, `CEP90 circle inside with room: ${w.half}`);
  assert.equal(w.outside, 0);
  // Wider than CEP90 with room: counted outside, not fitted.
  assert.equal(scatterView([0, 2000, -1200], [0, 0, 0], 900, 33).outside, 2);
  assert.deepEqual(scatterView([], [], NaN, NaN), { half: 1, outside: 0 });
  // A tight cloud (CEP90 2.9 m, 2 R_min 43 m): drawn about the landings, 2 R_min counting up to
  // ten CEP90s, so the CEP90 circle is a tenth of the view, not a dot under the points.
  const t = scatterView([1, -2, 3], [0, 1, -1], 2.9, 43);
  assert.ok(Math.abs(t.half - 29) < 1e-9, `half-width ${t.half}`);
  // No CEP (nothing landed, or every landing on the target): the rings size it.
  assert.ok(Math.abs(scatterView([], [], NaN, 43).half - 1.2 * 43) < 1e-9);
  assert.ok(Math.abs(scatterView([0], [0], 0, 43).half - 1.2 * 43) < 1e-9);
});

test('a label that would cross the plot edge is flipped to the other side of its point', () => {
  const area = { left: 58, right: 586, top: 26, bottom: 318 };
  // Room: where asked (5 px right, 6 px up).
  assert.deepEqual(labelInside(300, 200, 30, 12, 5, -6, area), { x: 305, y: 194 });
  // At the right edge: left of the point instead, the whole text inside.
  const r = labelInside(580, 200, 30, 12, 5, -6, area);
  assert.equal(r.x, 580 - 5 - 30);
  assert.ok(r.x + 30 <= area.right);
  // At the top: below the point.
  assert.equal(labelInside(300, 28, 30, 12, 5, -6, area).y, 34);
  // In the top-right corner: both.
  const c = labelInside(585, 27, 30, 12, 5, -6, area);
  assert.ok(c.x >= area.left && c.x + 30 <= area.right && c.y - 6 >= area.top && c.y + 6 <= area.bottom, JSON.stringify(c));
});
