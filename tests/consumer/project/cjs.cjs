// CommonJS consumer: `require` resolves to the node build.
const { canopyPreset, glidePerformance, version } = require('parafoil-planner');

import('./check.mjs').then(({ check, checkErrors }) => {
  check('cjs', version, canopyPreset, glidePerformance);
  checkErrors('cjs', require('parafoil-planner'));
  console.log('cjs: errors ok');
});
