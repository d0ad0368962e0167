// One sweep from the page's side: Run and Cancel, the records streaming in from the worker,
// the progress line, and at the end the summary and the CSV and JSON files.
//
// For tests: #run starts a sweep, #cancel stops it; #download-csv / #download-json hold the
// files once it is done; document.body.dataset.sweeps counts the sweeps started.

import * as W from './pkg-st/gggv_web.js';
import { $, app, clearMessage, core, message, setState } from './state.js';
import { post } from './worker-client.js';
import { applySetup } from './setup-panel.js';
import { compareState, pin } from './comparison.js';
import { drawAll, fillSelects, scheduleDraw } from './views.js';

export function run() {
  if (!app.valid || app.running) return;
  app.sweepId += 1;
  document.body.dataset.sweeps = String(app.sweepId);
  app.running = true;
  app.done = 0;
  app.started = performance.now();
  app.recordsSetup = structuredClone(app.setup);
  app.circle = JSON.parse(W.analyticCircle(JSON.stringify(app.setup)));
  app.highlight = null;
  for (const id of ['download-csv', 'download-json']) {
    const a = $(id);
    if (a.href.startsWith('blob:')) URL.revokeObjectURL(a.href);
    a.removeAttribute('href');
    a.classList.add('disabled');
  }
  setState('running');
  clearMessage('run', 'setup');
  buttons();
  compareState();
  progress();
  post({ type: 'sweep', id: app.sweepId, setup: JSON.stringify(app.setup) });
}

export function cancel() {
  if (!app.running) return;
  post({ type: 'cancel', id: app.sweepId });
}

function buttons() {
  $('run').disabled = app.running || !app.valid;
  $('cancel').disabled = !app.running;
}

function progress() {
  const total = app.total ?? 0;
  const bar = $('progress-bar');
  bar.max = Math.max(total, 1);
  bar.value = app.done;
  const elapsed = (performance.now() - app.started) / 1000;
  const left = app.done > 0 && app.running ? (elapsed * (total - app.done)) / app.done : 0;
  // An adaptive sweep's total grows with every round, so it gets no time estimate.
  const refining = app.rounds > 0 ? ` (${app.cube} on the grid, ${total - app.cube} adaptive probes in ${app.rounds} rounds)` : '';
  const estimate = app.recordsSetup?.grid.ax_adaptive_tol_mps2 > 0 ? '' : ` · ~${left.toFixed(1)} s left`;
  $('progress-text').textContent = app.running
    ? `${app.done} / ${total} runs${refining} · ${elapsed.toFixed(1)} s elapsed${estimate}`
    : total
      ? `${app.done} / ${total} runs${refining}`
      : '';
}

/** The worker's messages about the current sweep, by type. */
export const sweepHandlers = {
  started(m) {
    app.grid = m.grid;
    app.records = new Float64Array(m.runs * core.stride).fill(NaN);
    app.total = m.runs;
    app.cube = m.runs;
    app.rounds = 0;
    fillSelects();
  },

  /** The run index, then its record, for each run finished. */
  records(m) {
    const stride = core.stride;
    app.total = m.total;
    app.rounds = m.rounds;
    if (m.total * stride > app.records.length) {
      // An adaptive round started: room for its probes (runs are numbered as started).
      const grown = new Float64Array(Math.max(m.total * stride, 2 * app.records.length)).fill(NaN);
      grown.set(app.records);
      app.records = grown;
    }
    for (let k = 0; k < m.records.length; k += stride + 1) {
      app.records.set(m.records.subarray(k + 1, k + 1 + stride), m.records[k] * stride);
    }
    app.done += m.records.length / (stride + 1);
    progress();
    scheduleDraw();
  },

  done: finish,

  cancelled(m) {
    app.running = false;
    buttons();
    compareState();
    message(`Sweep cancelled after ${m.done} of ${app.total} runs.`, 'info');
    setState('idle');
  },

  error(m) {
    app.running = false;
    buttons();
    message(m.message);
    setState('error');
  },
};

function finish(m) {
  app.running = false;
  const link = (id, text, type) => {
    const a = $(id);
    a.href = URL.createObjectURL(new Blob([text], { type }));
    a.classList.remove('disabled');
  };
  link('download-csv', m.csv, 'text/csv');
  link('download-json', m.json, 'application/json');
  const s = JSON.parse(m.json).summary;
  const probes = s.runs > app.cube ? ` (${s.runs - app.cube} of them adaptive a_x probes)` : '';
  $('summary').textContent = `${s.runs} runs${probes}: ${s.understeer + s.oversteer} feasible (${s.understeer} understeer, ${s.oversteer} oversteer), ${s.infeasible} infeasible, ${s.failed} failed · computed in ${(m.computeMs / 1000).toFixed(2)} s in the worker`;
  $('summary').dataset.computeMs = m.computeMs;
  buttons();
  progress();
  if (app.pendingB) {
    // A comparison link: A has run; pin it, then run B.
    pin();
    const b = app.pendingB;
    app.pendingB = null;
    applySetup(b.setup, b.carName);
    if (app.valid) {
      run();
      return;
    }
  }
  compareState();
  drawAll();
  setState('done');
}
