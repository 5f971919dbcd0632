// A Node server bundled into one file (esbuild --platform=node): the recipe is the `inline`
// entry, whose wasm travels inside the bundle (the node build reads parafoil_planner_bg.wasm
// beside itself, which a bundle does not have: ENOENT, or `__dirname is not defined` as ESM).
import { createServer } from 'node:http';
import { initSync, plan } from 'parafoil-planner/inline';
import { SCENARIO, summarise } from '../app/scenario.js';

initSync();
const server = createServer((req, res) => {
  if (req.url !== '/plan') {
    res.writeHead(404).end();
    return;
  }
  res.writeHead(200, { 'content-type': 'application/json' });
  res.end(JSON.stringify(summarise(plan(SCENARIO))));
});
server.listen(0, '127.0.0.1', () => console.log(`LISTENING ${server.address().port}`));
process.on('SIGTERM', () => server.close(() => process.exit(0)));
