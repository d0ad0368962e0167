// The gggv page, wired: the setup panel (setup-panel.js) and its share link (share-link.js),
// the sweep in a worker (worker-client.js, sweep.js), the charts (views.js), the single-run
// inspector (inspector.js), the A/B comparison (comparison.js) and the planner exports
// (exports.js), over the shared state (state.js). Everything they say about runs and setups
// comes from the core through the wasm API.

import init, * as W from './pkg-st/gggv_web.js';
import { setFields } from './editor.js';
import { setWords } from './ocd-editor.js';
import { $, app, loadCore, message, setState } from './state.js';
import { setupFromLink, wireCopyLink } from './share-link.js';
import { applySetup, loadModel, wireSetupPanel } from './setup-panel.js';
import { bench, startWorker } from './worker-client.js';
import { cancel, run, sweepHandlers } from './sweep.js';
import { wireViews } from './views.js';
import { inspect, showSingle, wireInspector } from './inspector.js';
import { wireComparison } from './comparison.js';
import { showExport, wireExports } from './exports.js';

/** µs per step of a single QSS run (v = 40, g̃ = 9.81, a_x = 0) of each model, in the worker:
 *  what `www/bench.mjs` compares with the native `gggv bench`. */
window.gggvBench = bench;

/** The badge saying how the sweep runs. */
function showMode({ mode, threads, why }) {
  $('mode').textContent = mode === 'threads' ? `${threads} threads (web workers)` : `single-threaded: ${why}`;
  $('mode').title = mode === 'threads' ? 'The sweep runs on a rayon thread pool in web workers.' : why;
}

async function main() {
  await init();
  loadCore();
  setFields(W.editorFields());
  setWords((key) => JSON.parse(W.ocdWords(key)));
  wireSetupPanel(run);
  $('run').addEventListener('click', run);
  $('cancel').addEventListener('click', cancel);
  wireCopyLink();
  wireViews(inspect);
  wireInspector();
  wireComparison();
  wireExports();

  applySetup(setupFromLink(loadModel('validation')));
  showMode(await startWorker({ ...sweepHandlers, single: showSingle, export: showExport }, () => app.sweepId));
  setState('idle');
  if (app.valid) run(); // a first diagram on load, from the defaults or the shared setup
}

main().catch((e) => {
  message(`The page could not start: ${e.message ?? e}`);
  setState('error');
});
