// The worker pattern the package README recommends: start init() at once, but do not await it at
// the top level (a message may arrive before a top-level await resolves, and some bundlers build
// workers as classic scripts, where top-level await is a syntax error); await it per message.
import init, { plan } from 'parafoil-planner';
import { summarise } from './scenario.js';

const ready = init();
self.onmessage = async (e) => {
  try {
    await ready;
    self.postMessage(summarise(plan(e.data)));
  } catch (err) {
    self.postMessage({ error: String(err?.stack ?? err) });
  }
};
