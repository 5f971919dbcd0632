// Vitest (Node environment): the package as a test suite imports it, `await init()` included.
import { writeFileSync } from 'node:fs';
import { expect, test } from 'vitest';
import init, { plan, ParafoilError } from 'parafoil-planner';
import { SCENARIO, summarise } from '../app/scenario.js';

test('plans the drop', async () => {
  await init();
  const summary = summarise(plan(SCENARIO));
  expect(summary.kind).toBe('minimum-control-energy');
  expect(() => plan({ ...SCENARIO, wind: { kind: 'breeze' } })).toThrow(ParafoilError);
  if (process.env.RESULT_FILE) writeFileSync(process.env.RESULT_FILE, JSON.stringify(summary));
});
