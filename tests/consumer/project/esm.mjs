// ESM consumer: `import` resolves through the `node` export condition to the CommonJS node build.
import { canopyPreset, glidePerformance, version } from 'parafoil-planner';
import { check } from './check.mjs';

check('esm', version, canopyPreset, glidePerformance);
