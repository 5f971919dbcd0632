// CommonJS consumer: `require` resolves to the node build.
const { canopyPreset, glidePerformance, version } = require('parafoil-planner');

import('./check.mjs').then(({ check }) => check('cjs', version, canopyPreset, glidePerformance));
