// What every part of the page shares: its state (`app`), the core's record layout and name
// tables, the message banner and the state the end-to-end tests wait for.
//
// For tests: document.body.dataset.state is 'idle', 'running', 'done' or 'error' once the page
// is ready.

import * as W from './pkg-st/gggv_web.js';

export const $ = (id) => document.getElementById(id);

/** The record layout and the names of the codes in it, from the wasm API (`recordLayout()`,
 *  `phaseNames()`: the Rust enums), and the registry's models by name (`models()`: title,
 *  default dt, parameter kind), once the module is loaded ([`loadCore`]). */
export const core = {
  stride: 0, // values per run record
  F: {}, // each field's offset in a record by name: F.gz_mps2, F.status, F.mu, …
  phaseNames: [], // by phase code
  models: new Map(),
};

export function loadCore() {
  const layout = JSON.parse(W.recordLayout());
  core.stride = layout.stride;
  core.F = layout.offsets;
  core.phaseNames = W.phaseNames();
  core.models = new Map(JSON.parse(W.models()).map((m) => [m.name, m]));
}

export const app = {
  setup: null, // the current, valid setup
  defaults: null,
  valid: false,
  view: { gz_index: 0, v_index: 0, overlay_speeds: false, mu_index: 0, overlay_mu: false },
  records: new Float64Array(0),
  grid: null, // {gz, mu, v, ax} of the sweep (ax: the coarse start of an adaptive one)
  cube: 0, // runs of the grid without adaptive probes
  total: undefined, // runs started so far
  rounds: 0, // adaptive rounds started
  recordsSetup: null, // the setup the records belong to
  circle: null, // the g-g slice's analytic circle of that setup, [a_max, drag], or null
  sweepId: 0,
  running: false,
  started: 0,
  done: 0,
  mappings: {},
  highlight: null,
  yaw: 0.6,
  pitch: 0.35,
  single: null, // the single run shown in the inspector
  car: null, // a car from a file: {name, set}, the whole parameter set as loaded
  carSet: null, // that car with the edits applied
  lastCar: null, // the last car from a file, to come back to
  pinned: null, // the pinned result A: {setup, records, grid, summary}
  pendingB: null, // a comparison link's setup B, run once its A is pinned
};

export const NO_RECORDS = new Float64Array(0);

/** Run `i`'s record (`core.stride` numbers). */
export const record = (i) => app.records.subarray(i * core.stride, (i + 1) * core.stride);

export function setState(state) {
  document.body.dataset.state = state;
}

/** Shows (or with '' clears) the message banner. `source` says what it is about, so that a
 *  fixed setup clears only its own errors and a bad share link stays visible. */
export function message(text, kind = 'error', source = 'run') {
  const m = $('message');
  m.textContent = text;
  m.className = kind;
  m.dataset.source = source;
  m.hidden = !text;
}

export function clearMessage(...sources) {
  if (sources.includes($('message').dataset.source)) message('');
}
