// Display units (www/js/units.js): the state is SI, people read and type m or ft, m/s or kt.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import * as units from '../../www/js/units.js';

test('feet and knots: exact factors, both directions', () => {
  units.setUnits({ length: 'ft', speed: 'kt' });
  const near = (a, b) => assert.ok(Math.abs(a - b) <= 1e-12 * Math.max(1, Math.abs(b)), `${a} ≠ ${b}`);
  near(units.toDisplay('length', 0.3048), 1); // 1 ft = 0.3048 m exactly
  near(units.toDisplay('speed', 1852 / 3600), 1); // 1 kt = 1852 m/h exactly
  near(units.fromDisplay('length', 1000), 304.8);
  for (const si of [0, 1, 123.456, -5000.25]) {
    assert.ok(Math.abs(units.fromDisplay('length', units.toDisplay('length', si)) - si) < 1e-9);
    assert.ok(Math.abs(units.fromDisplay('speed', units.toDisplay('speed', si)) - si) < 1e-9);
  }
  assert.equal(units.unitLabel('length'), 'ft');
  assert.equal(units.unitLabel('speed'), 'kt');
  assert.equal(units.showLength(304.8), '1000 ft');
  assert.equal(units.showSpeed(10, 2), '19.44 kt');
});

test('metres and m/s leave values alone; other kinds are never converted', () => {
  units.setUnits({ length: 'm', speed: 'ms' });
  assert.equal(units.toDisplay('length', 123.4), 123.4);
  assert.equal(units.fromDisplay('speed', 7), 7);
  assert.equal(units.unitLabel('speed'), 'm/s');
  units.setUnits({ length: 'ft', speed: 'kt' });
  assert.equal(units.toDisplay('angle', 90), 90);
  assert.equal(units.factor('length'), 1 / 0.3048);
});

test('unknown unit names fall back to SI; missing values stay missing', () => {
  units.setUnits({ length: 'furlong', speed: 'mph' });
  assert.equal(units.unitLabel('length'), 'm');
  assert.equal(units.unitLabel('speed'), 'm/s');
  assert.equal(units.toDisplay('length', null), null);
  assert.ok(Number.isNaN(units.toDisplay('length', NaN)));
  assert.equal(units.showLength(NaN), '–');
  assert.equal(units.showSpeed(Infinity), '–');
});
