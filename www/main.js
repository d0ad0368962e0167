// The gggv page: editor, sweep in a worker, charts, single-run inspector, share links.
//
// For tests: document.body.dataset.state is 'idle', 'running', 'done' or 'error' once the page
// is ready; #run starts a sweep, #cancel stops it; #download-csv / #download-json hold the
// files once it is done; location.hash is always the share link of the current setup (and of
// the pinned setup A of a comparison). #model-file reads a car's OCD parameter file (errors in
// #model-file-error); #compare-pin pins the result as A, #compare-clear unpins it.
// document.body.dataset.firstDiagramMs is the time from navigation to the first chart drawn
// with a finished run.

import init, * as W from './pkg-st/gggv_web.js';
import { Editor, FIELDS, setFields } from './editor.js';
import { OcdEditor, setWords } from './ocd-editor.js';
import { HOLD_NOTE, PHASES, nearest, toData, wireDownloads } from './charts.js';

const $ = (id) => document.getElementById(id);
// The record layout and the names of the codes in it, from the wasm API (`recordLayout()`,
// `statusNames()`, `phaseNames()`: the Rust enums), once the module is loaded.
let STRIDE = 0; // values per run record
let F = {}; // each field's offset in a record by name: F.gz_mps2, F.status, F.mu, …
let STATUS_NAMES = []; // by status code
let PHASE_NAMES = []; // by phase code
/** The registry's models by name (`models()` of the wasm API): title, default dt, parameter kind. */
let MODELS = new Map();

const app = {
  setup: null, // the current, valid setup
  defaults: null,
  view: { gz_index: 0, v_index: 0, overlay_speeds: false, mu_index: 0, overlay_mu: false },
  records: new Float64Array(0),
  grid: null, // {gz, mu, v, ax} of the sweep (ax: the coarse start of an adaptive one)
  recordsSetup: null, // the setup the records belong to
  sweepId: 0,
  running: false,
  started: 0,
  done: 0,
  mappings: {},
  highlight: null,
  yaw: 0.6,
  pitch: 0.35,
  worker: null,
  mode: null,
  car: null, // a car from a file: {name, set}, the whole parameter set as loaded
  pinned: null, // the pinned result A: {setup, records, grid, summary}
  pendingB: null, // a comparison link's setup B, run once its A is pinned
};

const NO_RECORDS = new Float64Array(0);
/** The most characters a share link may have before the page offers a file instead. */
const MAX_LINK = 32 * 1024;

// Chart mappings, for the end-to-end tests to click a data point.
window.__gggvMappings = app.mappings;

/** µs per step of a single QSS run (v = 40, g̃ = 9.81, a_x = 0) of each model, in the worker:
 *  what `www/bench.mjs` compares with the native `gggv bench`. */
window.gggvBench = (models) =>
  new Promise((resolve) => {
    app.benchResolve = resolve;
    const setups = {};
    for (const name of models) {
      const s = JSON.parse(W.defaultSetup(name, 'gggv'));
      s.grid = { gz: { min: 9.81, max: 9.81, count: 1 }, v: { min: 40, max: 40, count: 1 }, ax: { min: 0, max: 0, count: 1 }, insert_zero_ax: true };
      setups[name] = JSON.stringify(s);
    }
    app.worker.postMessage({ type: 'bench', setups });
  });

function setState(state) {
  document.body.dataset.state = state;
}

/** Shows (or with '' clears) the message banner. `source` says what it is about, so that a
 *  fixed setup clears only its own errors and a bad share link stays visible. */
function message(text, kind = 'error', source = 'run') {
  const m = $('message');
  m.textContent = text;
  m.className = kind;
  m.dataset.source = source;
  m.hidden = !text;
}

function clearMessage(...sources) {
  if (sources.includes($('message').dataset.source)) message('');
}

// ---------------------------------------------------------------- worker and mode

function chooseMode() {
  const params = new URLSearchParams(location.search);
  const cores = navigator.hardwareConcurrency || 1;
  const asked = params.get('threads');
  const threads = Math.max(1, Math.min(cores, asked ? Number(asked) || 1 : cores));
  if (asked === '0') return { mode: 'single', threads: 1, why: 'threads=0 was asked for in the address' };
  if (!self.crossOriginIsolated || typeof SharedArrayBuffer === 'undefined') {
    return { mode: 'single', threads: 1, why: 'the page is not cross-origin isolated (no COOP/COEP headers), so the browser gives no shared memory' };
  }
  return { mode: 'threads', threads, why: '' };
}

function startWorker() {
  const { mode, threads, why } = chooseMode();
  return new Promise((resolve, reject) => {
    const worker = new Worker(new URL('./sweep-worker.js', import.meta.url), { type: 'module' });
    worker.onerror = (e) => reject(new Error(`the sweep worker failed to start: ${e.message ?? e}`));
    worker.onmessage = (e) => {
      if (e.data.type === 'ready') {
        worker.onmessage = onWorkerMessage;
        app.mode = e.data;
        $('mode').textContent = e.data.mode === 'threads' ? `${e.data.threads} threads (web workers)` : `single-threaded: ${why}`;
        $('mode').title = e.data.mode === 'threads' ? 'The sweep runs on a rayon thread pool in web workers.' : why;
        resolve(worker);
      } else if (e.data.type === 'error') {
        reject(new Error(e.data.message));
      }
    };
    worker.postMessage({ type: 'init', mode, threads });
  });
}

function onWorkerMessage(e) {
  const m = e.data;
  if (m.id !== undefined && m.id !== app.sweepId && !['single', 'bench', 'export'].includes(m.type)) return; // a cancelled sweep
  switch (m.type) {
    case 'started':
      app.grid = m.grid;
      app.records = new Float64Array(m.runs * STRIDE).fill(NaN);
      app.total = m.runs;
      app.cube = m.runs;
      app.rounds = 0;
      fillSelects();
      break;
    case 'records': // the run index, then its record, for each run finished
      app.total = m.total;
      app.rounds = m.rounds;
      if (m.total * STRIDE > app.records.length) {
        // An adaptive round started: room for its probes (runs are numbered as started).
        const grown = new Float64Array(Math.max(m.total * STRIDE, 2 * app.records.length)).fill(NaN);
        grown.set(app.records);
        app.records = grown;
      }
      for (let k = 0; k < m.records.length; k += STRIDE + 1) {
        app.records.set(m.records.subarray(k + 1, k + 1 + STRIDE), m.records[k] * STRIDE);
      }
      app.done += m.records.length / (STRIDE + 1);
      progress();
      scheduleDraw();
      break;
    case 'done':
      finish(m);
      break;
    case 'cancelled':
      app.running = false;
      buttons();
      compareState();
      message(`Sweep cancelled after ${m.done} of ${app.total} runs.`, 'info');
      setState('idle');
      break;
    case 'single':
      showSingle(m);
      break;
    case 'bench':
      app.benchResolve?.(m.usPerStep);
      break;
    case 'export':
      showExport(m);
      break;
    case 'error':
      app.running = false;
      buttons();
      message(m.message);
      setState('error');
      break;
  }
}

// ---------------------------------------------------------------- editor and share link

// The two editors: the general settings, and the double-track parameters (OCD models only).
const parseErrors = { main: new Map(), ocd: new Map() };
const ocdEditor = new OcdEditor($('ocd-params'), {
  onChange: (set, errors) => {
    parseErrors.ocd = new Map(errors);
    if (app.car) {
      // A car from a file keeps its whole set: the edits are applied to it by the core.
      const applied = JSON.parse(W.applyCarEdits(JSON.stringify(app.car.set), JSON.stringify(set)));
      if (applied.ok) app.carSet = applied.set;
      else parseErrors.ocd.set(applied.field ?? '', applied.message);
    }
    edited({ ...editor.setup, ocd: { set: ocdSet() } }, new Map([...parseErrors.main, ...parseErrors.ocd]));
  },
});

/** The setup's `ocd.set`: the edits of a built-in set, or the whole (edited) car from a file. */
const ocdSet = () => (app.car ? app.carSet : ocdEditor.set ?? {});

const editor = new Editor($('params'), {
  onChange: (setup, errors) => {
    parseErrors.main = errors;
    edited({ ...setup, ocd: { set: ocdSet() } }, new Map([...errors, ...parseErrors.ocd]));
  },
  onProcedure: (procedure) => {
    const fresh = JSON.parse(W.defaultSetup(app.setup.model, procedure));
    const setup = { ...editor.setup, maneuver: fresh.maneuver };
    app.defaults = fresh;
    editor.render(setup, fresh);
    edited(setup, new Map());
  },
});

function edited(setup, parseErrors) {
  const errors = new Map();
  // An error at a range's part (grid.v.min) is shown at the range; OCD keys as they are.
  for (const [path, msg] of parseErrors) errors.set(path.startsWith('vehicle_dynamics') || path.startsWith('drivetrain.') || path.startsWith('steering_actuator.') || FIELDS[path] ? path : path.split('.').slice(0, -1).join('.'), msg);
  let ok = errors.size === 0;
  // The core checks the values that did parse (unparsable fields keep their last value).
  const check = JSON.parse(W.checkSetup(JSON.stringify(setup)));
  if (!check.ok) {
    ok = false;
    if (!errors.has(check.field)) errors.set(check.field ?? '', check.message);
    if (!check.field || !document.querySelector(`[data-field="${check.field}"]`)) message(check.message, 'error', 'setup');
  }
  $('run-count').textContent = ok ? `${check.runs} runs` : '';
  editor.showErrors(errors);
  ocdEditor.showErrors(errors);
  stepWarning(setup, check.coarse_step);
  $('run').disabled = !ok || app.running;
  $('run').title = ok ? '' : 'Fix the marked fields first.';
  if (ok) {
    app.setup = setup;
    clearMessage('setup');
    updateHash();
  }
  app.valid = ok;
}

/** The step limit the setup exceeds (`checkSetup`'s `coarse_step`, from the model registry):
 *  the double-track model needs dt <= 2 ms above 40 m/s or at high vertical load. */
function stepWarning(setup, limit) {
  const w = limit
    ? `Warning: dt = ${setup.maneuver.dt_s} s is too coarse for the double-track model above ${limit.v_mps} m/s or g̃ = ${limit.gz_mps2} m/s² (use ≤ ${limit.dt_max_s} s).`
    : '';
  $('run-warning').textContent = w;
}

/** The share link: the setup, the view and a pinned A. One longer than 32 KB is not put in
 *  the address; the page says so and offers the setup as a file instead. */
function updateHash() {
  try {
    const fragment = W.encodeShareLink(JSON.stringify(app.setup), JSON.stringify(app.view), app.pinned ? JSON.stringify(app.pinned.setup) : '');
    const tooLong = fragment.length + 1 > MAX_LINK;
    const note = $('link-too-long');
    note.hidden = !tooLong;
    $('copy-link').disabled = tooLong;
    if (tooLong) {
      const a = $('download-setup');
      if (a.href.startsWith('blob:')) URL.revokeObjectURL(a.href);
      a.href = URL.createObjectURL(new Blob([JSON.stringify({ setup: app.setup }, null, 1)], { type: 'application/json' }));
      note.dataset.length = String(fragment.length + 1);
      history.replaceState(null, '', location.pathname + location.search);
    } else {
      history.replaceState(null, '', `#${fragment}`);
    }
  } catch (e) {
    message(`cannot make a share link: ${e.message}`);
  }
}

/** Whether the model takes OCD double-track parameters (its registry entry says so). */
function isOcd(model) {
  return MODELS.get(model)?.params === 'ocd';
}

function loadModel(model, procedure = 'gggv') {
  app.defaults = JSON.parse(W.defaultSetup(model, procedure));
  return structuredClone(app.defaults);
}

/** The model whose parameters are a car read from a file (the registry's entry without a
 *  built-in base set). */
const isCarFile = (model) => MODELS.get(model)?.params === 'ocd' && MODELS.get(model)?.base == null;

function applySetup(setup, carName) {
  app.defaults = JSON.parse(W.defaultSetup(setup.model, setup.maneuver.procedure));
  const file = isCarFile(setup.model);
  app.car = file ? { name: carName ?? app.car?.name ?? 'from the link', set: setup.ocd.set } : null;
  app.carSet = file ? setup.ocd.set : null;
  if (app.car) app.lastCar = app.car;
  let option = [...$('model').options].find((o) => o.value === setup.model);
  if (!option) {
    option = new Option(MODELS.get(setup.model)?.title ?? setup.model, setup.model);
    $('model').append(option);
  }
  if (file) option.textContent = `${MODELS.get(setup.model).title}: ${app.car.name}`;
  $('model').value = setup.model;
  parseErrors.main = new Map();
  parseErrors.ocd = new Map();
  editor.render(setup, app.defaults);
  const ocd = isOcd(setup.model);
  $('ocd-params').hidden = !ocd;
  if (ocd) {
    const json = JSON.stringify(setup);
    // A car from a file: its own values are the base the edits are shown against.
    const values = JSON.parse(W.ocdParameters(json, true));
    if (file) ocdEditor.render(values, values, {}, 'file');
    else ocdEditor.render(values, JSON.parse(W.ocdParameters(json, false)), setup.ocd?.set ?? {});
  } else {
    ocdEditor.set = {};
  }
  edited(setup, new Map());
}

// ---------------------------------------------------------------- a car from a file

/** Reads a car's OCD parameter file through the core's loader (`loadCarFile`, the one
 *  `--model FILE.json` uses). A refused file changes nothing and runs nothing. */
async function loadCarFile(file) {
  const err = $('model-file-error');
  let text;
  try {
    text = await file.text();
  } catch (e) {
    err.textContent = `cannot read ${file.name}: ${e.message ?? e}`;
    return;
  }
  let setup;
  try {
    setup = JSON.parse(W.loadCarFile(text, file.name, JSON.stringify(app.setup ?? app.defaults)));
  } catch (e) {
    err.textContent = e.message;
    $('model-file').closest('.field').classList.add('invalid');
    return;
  }
  err.textContent = '';
  $('model-file').closest('.field').classList.remove('invalid');
  applySetup(setup, file.name);
  if (app.valid && !app.running) run();
}

function wireCarFile() {
  const input = $('model-file');
  input.addEventListener('change', () => {
    const f = input.files?.[0];
    if (f) loadCarFile(f);
    input.value = ''; // the same file again is a new choice
  });
  const dropping = (on) => document.body.classList.toggle('dropping', on);
  document.addEventListener('dragover', (e) => {
    if (![...(e.dataTransfer?.types ?? [])].includes('Files')) return;
    e.preventDefault();
    dropping(true);
  });
  document.addEventListener('dragleave', (e) => {
    if (e.relatedTarget === null) dropping(false);
  });
  document.addEventListener('drop', (e) => {
    const f = e.dataTransfer?.files?.[0];
    dropping(false);
    if (!f) return;
    e.preventDefault();
    loadCarFile(f);
  });
}

// ---------------------------------------------------------------- A/B comparison

/** Pins the finished result as A: its setup and its numbers stay in the page. */
function pin() {
  if (app.running || !app.grid || !app.recordsSetup) return;
  app.pinned = {
    setup: structuredClone(app.recordsSetup),
    records: app.records.slice(),
    grid: structuredClone(app.grid),
    summary: $('summary').textContent,
  };
  updateHash();
  compareState();
  drawAll();
}

function unpin() {
  app.pinned = null;
  updateHash();
  compareState();
  drawAll();
}

/** A value as the differences list writes it. */
function valueText(v) {
  if (v === null || v === undefined) return '–';
  if (typeof v === 'object' && 'min' in v && 'count' in v) return v.count === 1 ? `${v.min}` : `${v.min} : ${v.max} : ${v.count}`;
  if (Array.isArray(v)) return `[${v.join(', ')}]`;
  return String(v);
}

/** "mass m 782 → 850 kg": each setting and parameter that differs between A and B, in words. */
function differenceWords(d) {
  let label = 'model';
  let unit = '';
  if (FIELDS[d.key]) ({ label, unit } = FIELDS[d.key]);
  else if (d.key !== 'model') {
    const w = JSON.parse(W.ocdWords(d.key));
    ({ label, unit } = w);
    if (w.wheel) label += ` (${w.wheel.replace('_', ' ')})`;
  }
  return `${label}: ${valueText(d.a)} → ${valueText(d.b)}${unit && unit !== '–' ? ` ${unit}` : ''}`;
}

function compareState() {
  const p = app.pinned;
  $('compare-pin').disabled = app.running || !app.grid || app.total === undefined || app.done < app.total;
  $('compare-clear').disabled = !p;
  $('card-diff').hidden = !p;
  const list = $('compare-differences');
  list.replaceChildren();
  if (!p) {
    $('compare-state').textContent = 'Pin a result as A, change anything and run: every chart then shows A dashed and the new result B solid.';
    return;
  }
  const b = app.recordsSetup;
  let diffs = [];
  try {
    diffs = JSON.parse(W.setupDifferences(JSON.stringify(p.setup), JSON.stringify(b)));
  } catch (e) {
    message(`cannot compare the setups: ${e.message}`);
  }
  $('compare-state').textContent = diffs.length
    ? `A is pinned (${p.summary.split(' · ')[0]}). B differs from A in:`
    : 'A is pinned. Change anything and run: B is drawn solid over A dashed.';
  for (const d of diffs) {
    const li = document.createElement('li');
    li.textContent = differenceWords(d);
    li.dataset.key = d.key;
    list.append(li);
  }
}

// ---------------------------------------------------------------- sweep

function run() {
  if (!app.valid || app.running) return;
  app.sweepId += 1;
  document.body.dataset.sweeps = String(app.sweepId); // how many sweeps started (for tests)
  app.running = true;
  app.done = 0;
  app.started = performance.now();
  app.recordsSetup = structuredClone(app.setup);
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
  app.worker.postMessage({ type: 'sweep', id: app.sweepId, setup: JSON.stringify(app.setup) });
}

function cancel() {
  if (!app.running) return;
  app.worker.postMessage({ type: 'cancel', id: app.sweepId });
}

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

// ---------------------------------------------------------------- charts

// While a sweep runs, the charts are redrawn at most every 300 ms: drawing takes the main
// thread's CPU, which on a small machine the worker threads need.
let drawPending = false;
let lastDraw = 0;
function scheduleDraw() {
  if (drawPending) return;
  drawPending = true;
  const wait = app.running ? Math.max(0, lastDraw + 300 - performance.now()) : 0;
  setTimeout(() => requestAnimationFrame(() => {
    drawPending = false;
    lastDraw = performance.now();
    drawAll();
  }), wait);
}

function fillSelects() {
  const fill = (sel, values, unit, index) => {
    sel.replaceChildren(...values.map((v, i) => new Option(`${v} ${unit}`, i)));
    sel.value = Math.min(index, values.length - 1);
  };
  fill($('select-gz'), app.grid.gz, 'm/s²', app.view.gz_index);
  fill($('select-v'), app.grid.v, 'm/s', app.view.v_index);
  fill($('select-mu'), app.grid.mu, '', app.view.mu_index);
  $('overlay').checked = app.view.overlay_speeds;
  $('overlay-mu').checked = app.view.overlay_mu;
  // The μ controls only matter for a sweep of several μ.
  $('mu-controls').hidden = app.grid.mu.length < 2;
}

/** The μ values shown: all of them overlaid, or the selected one. */
function shownMus() {
  return app.grid.mu.length > 1 && $('overlay-mu').checked ? app.grid.mu : [app.grid.mu[Number($('select-mu').value) || 0]];
}

/** The μ of the κ and 3-D charts: the selected one, or none (every run) for a sweep at μ = 1. */
function chartMu() {
  const mu = app.grid.mu[Number($('select-mu').value) || 0];
  return app.grid.mu.length > 1 || mu !== 1 ? mu : null;
}

function ggOptions() {
  const gz = app.grid.gz[Number($('select-gz').value) || 0];
  const speeds = $('overlay').checked ? app.grid.v : [app.grid.v[Number($('select-v').value) || 0]];
  const s = app.recordsSetup;
  const circle = s.model === 'validation' ? [s.validation.a_max_mps2, s.validation.drag_mps2] : null;
  return { gz, speeds, mus: shownMus(), circle };
}

function drawAll() {
  if (!app.grid) return;
  try {
    // Each canvas keeps the options it was drawn with (for the end-to-end tests).
    const pinned = app.pinned?.records ?? NO_RECORDS;
    const draw = (fn, id, options) => {
      const json = JSON.stringify(options);
      $(id).dataset.options = json;
      return JSON.parse(fn($(id), app.records, pinned, json));
    };
    app.mappings.gg = draw(W.drawGg, 'chart-gg', ggOptions());
    app.mappings.kappa = draw(W.drawKappa, 'chart-kappa', kappaOptions());
    app.mappings.surface = draw(W.drawSurface, 'chart-3d', surfaceOptions());
    if (app.pinned) {
      const d = draw(W.drawDiff, 'chart-diff', diffOptions());
      app.mappings.diff = d;
      $('chart-diff').dataset.differences = JSON.stringify(d.differences);
      $('diff-info').textContent = d.differences.length
        ? `${d.differences.length} a_x points feasible in both; Δa_y,max from ${Math.min(...d.differences.map((p) => p[2])).toFixed(4)} to ${Math.max(...d.differences.map((p) => p[2])).toFixed(4)} m/s²` +
          (d.only_b || d.only_a ? ` · feasible in B only: ${d.only_b}, in A only: ${d.only_a}` : '')
        : 'A and B have no feasible (g̃, μ, v, a_x) point in common yet.';
    }
    if (!document.body.dataset.firstDiagramMs && app.records.some((x, i) => i % STRIDE === F.status && Number.isFinite(x))) {
      document.body.dataset.firstDiagramMs = performance.now().toFixed(0);
    }
  } catch (e) {
    message(`cannot draw: ${e.message}`);
  }
}

const kappaOptions = () => ({ gz: ggOptions().gz, mu: chartMu(), highlight: app.highlight });
const surfaceOptions = () => ({ gz: ggOptions().gz, mu: chartMu(), yaw: app.yaw, pitch: app.pitch });
const diffOptions = () => ({ gz: ggOptions().gz, mu: chartMu(), speeds: app.grid.v });

/** A download's file name: the chart's title, the model (or car file) and the setup (its
 *  grid, and a hash of its share link, which names it exactly). */
function fileName(title) {
  const s = app.recordsSetup ?? app.setup;
  const model = app.car ? `car ${app.car.name.replace(/\.json$/i, '')}` : s.model;
  const r = (x) => (x.count === 1 ? `${x.min}` : `${x.min}…${x.max}×${x.count}`);
  const grid = `v ${r(s.grid.v)}, ax ${r(s.grid.ax)}, gz ${r(s.grid.gz)}` + (s.grid.mu.count > 1 || s.grid.mu.min !== 1 ? `, mu ${r(s.grid.mu)}` : '');
  let h = 0x811c9dc5;
  for (const c of location.hash) h = Math.imul(h ^ c.charCodeAt(0), 0x01000193) >>> 0;
  // (A comparison's charts say so in their titles: "… A dashed, B solid".)
  return `${title} - ${model} - ${grid} - setup ${h.toString(16).padStart(8, '0')}`
    .replace(/m\/s/g, 'm-s')
    .replace(/[\\/:*?"<>|#]+/g, '-')
    .replace(/\s+/g, ' ')
    .trim();
}

const rec = (i, k) => app.records[i * STRIDE + k];

/** The finished runs the g-g chart shows (`forKappa`: those of the κ chart, every speed). */
function sliceIndices(forKappa) {
  const gz = app.grid.gz[Number($('select-gz').value) || 0];
  const speeds = forKappa || $('overlay').checked ? app.grid.v : [app.grid.v[Number($('select-v').value) || 0]];
  const mu = chartMu();
  const mus = forKappa ? (mu === null ? app.grid.mu : [mu]) : shownMus();
  const out = [];
  for (let i = 0; i < app.records.length / STRIDE; i++) {
    if (Number.isFinite(rec(i, F.status)) && rec(i, F.gz_mps2) === gz && speeds.includes(rec(i, F.v_mps)) && mus.includes(rec(i, F.mu))) out.push(i);
  }
  return out;
}

function describe(i) {
  const status = STATUS_NAMES[rec(i, F.status)];
  const ay = rec(i, F.ay_corr_mps2);
  const k = rec(i, F.kappa_mps2_per_rad);
  const mu = app.grid.mu.length > 1 || rec(i, F.mu) !== 1 ? `, μ = ${rec(i, F.mu)}` : '';
  const probe = i >= app.cube ? ' (adaptive probe)' : '';
  return `v = ${rec(i, F.v_mps)} m/s, g̃ = ${rec(i, F.gz_mps2)} m/s²${mu}, a_x = ${rec(i, F.ax_mps2).toFixed(3)} m/s²${probe}: ${status}` +
    (Number.isFinite(ay) ? `, a_y,max = ${ay.toFixed(4)} m/s²` : '') +
    (Number.isFinite(k) ? `, κ = ${k.toFixed(2)} m/s²/rad` : '') +
    `, ${rec(i, F.steps)} steps` +
    (status === 'infeasible' || status === 'failed' ? `. Why: ${stopSentence(i)}.` : '');
}

/** Why run `i` stopped, in the core's sentence (the one `gggv run` prints), from its record. */
function stopSentence(i) {
  return W.stopSentence(rec(i, F.stop_reason), rec(i, F.stop_t_s), rec(i, F.stop_wheels));
}

function wireCharts() {
  const gg = $('chart-gg');
  const pickGg = (e) => {
    const p = toData(gg, app.mappings.gg ?? {}, e);
    if (!p.inside) return -1;
    const ayOf = (i) => (Number.isFinite(rec(i, F.ay_corr_mps2)) ? Math.sign(p.x || 1) * rec(i, F.ay_corr_mps2) : 0);
    return nearest(sliceIndices(false), p, app.mappings.gg, ayOf, (i) => rec(i, F.ax_mps2));
  };
  gg.addEventListener('mousemove', (e) => {
    const i = pickGg(e);
    $('gg-info').textContent = i >= 0 ? describe(i) : 'Hover a point for its numbers; click it to run it alone.';
    gg.style.cursor = i >= 0 ? 'pointer' : 'default';
  });
  gg.addEventListener('click', (e) => {
    const i = pickGg(e);
    if (i >= 0) inspect(i);
  });

  const kc = $('chart-kappa');
  const pickKappa = (e) => {
    const p = toData(kc, app.mappings.kappa ?? {}, e);
    if (!p.inside) return -1;
    const kappaOf = (i) => rec(i, F.kappa_mps2_per_rad);
    return nearest(sliceIndices(true).filter((i) => Number.isFinite(kappaOf(i))), p, app.mappings.kappa, (i) => rec(i, F.ax_mps2), kappaOf);
  };
  kc.addEventListener('mousemove', (e) => {
    const i = pickKappa(e);
    $('kappa-info').textContent = i >= 0 ? describe(i) : 'Hover a point for its numbers; click it to run it alone.';
    kc.style.cursor = i >= 0 ? 'pointer' : 'default';
  });
  kc.addEventListener('click', (e) => {
    const i = pickKappa(e);
    if (i >= 0) inspect(i);
  });

  const c3 = $('chart-3d');
  let drag = null;
  c3.addEventListener('pointerdown', (e) => {
    drag = { x: e.clientX, y: e.clientY, yaw: app.yaw, pitch: app.pitch };
    c3.setPointerCapture(e.pointerId);
  });
  c3.addEventListener('pointermove', (e) => {
    if (!drag) return;
    app.yaw = drag.yaw + (e.clientX - drag.x) * 0.01;
    app.pitch = Math.max(-1.5, Math.min(1.5, drag.pitch + (e.clientY - drag.y) * 0.01));
    scheduleDraw();
  });
  c3.addEventListener('pointerup', () => (drag = null));

  for (const id of ['select-gz', 'select-v', 'overlay', 'select-mu', 'overlay-mu']) {
    $(id).addEventListener('change', () => {
      app.view = {
        gz_index: Number($('select-gz').value) || 0,
        v_index: Number($('select-v').value) || 0,
        overlay_speeds: $('overlay').checked,
        mu_index: Number($('select-mu').value) || 0,
        overlay_mu: $('overlay-mu').checked,
      };
      updateHash();
      drawAll();
    });
  }

  const svgOf = (fn, extra) => () => fn(app.records, app.pinned?.records ?? NO_RECORDS, JSON.stringify(extra()), 900, 680);
  const named = (key) => () => fileName(app.mappings[key]?.title ?? key);
  wireDownloads($('card-gg'), gg, named('gg'), svgOf(W.svgGg, ggOptions));
  wireDownloads($('card-kappa'), kc, named('kappa'), svgOf(W.svgKappa, kappaOptions));
  wireDownloads($('card-3d'), c3, named('surface'), svgOf(W.svgSurface, surfaceOptions));
  wireDownloads($('card-diff'), $('chart-diff'), named('diff'), svgOf(W.svgDiff, diffOptions));
  wireDownloads($('card-run'), $('chart-run'), () => fileName($('run-title').textContent), () => W.svgTimeSeries(app.single.flat, app.single.phase, 900, 900));
  wireDownloads($('run-holds'), $('chart-holds'), () => fileName(`held-steering tests - ${$('run-title').textContent}`), () => W.svgHolds(app.single.holds, holdsOptions(app.single.result), 900, 520));
}

// ---------------------------------------------------------------- planner exports

function showExport(m) {
  const list = $('export-files');
  list.querySelectorAll(`[data-format="${m.format}"]`).forEach((e) => e.remove());
  if (m.error) {
    const li = document.createElement('li');
    li.dataset.format = m.format;
    li.className = 'error';
    li.textContent = `${m.format}: ${m.error}`;
    list.append(li);
    return;
  }
  for (const f of m.files) {
    const li = document.createElement('li');
    li.dataset.format = m.format;
    const a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([f.bytes], { type: f.path.endsWith('.csv') ? 'text/csv' : 'application/octet-stream' }));
    a.download = f.path.replaceAll('/', '_');
    a.textContent = f.path;
    li.append(a);
    list.append(li);
  }
}

// ---------------------------------------------------------------- single-run inspector

function inspect(index) {
  app.highlight = index;
  $('run-title').textContent = `Running ${describe(index)} …`;
  app.worker.postMessage({ type: 'single', id: app.sweepId, index });
  drawAll();
}

function showSingle(m) {
  app.single = m;
  const r = m.result;
  const t = r.target;
  $('card-run').hidden = false;
  const mu = app.grid.mu.length > 1 || t.mu !== 1 ? `, μ = ${t.mu}` : '';
  $('run-title').textContent = `One run: v = ${t.v_mps} m/s, g̃ = ${t.gz_mps2} m/s²${mu}, a_x = ${t.ax_mps2} m/s² → ${r.status}` +
    (r.ay_corr_mps2 != null ? `, a_y,max = ${r.ay_corr_mps2.toFixed(4)} m/s²` : '') +
    (r.kappa_mps2_per_rad != null ? `, κ = ${r.kappa_mps2_per_rad.toFixed(2)} m/s²/rad` : '');
  // Why it stopped, in the core's words (`RunResult::stop_sentence`, what `gggv run` prints).
  $('run-why').textContent = `Why it stopped: ${m.stopSentence}.`;
  try {
    W.drawTimeSeries($('chart-run'), m.flat, m.phase);
  } catch (e) {
    message(`cannot draw the run: ${e.message}`);
  }
  const present = new Set(m.phase);
  const list = $('phase-notes');
  list.replaceChildren();
  // Explained in the order of the phases (the phase codes index `phaseNames()`).
  PHASE_NAMES.forEach((key, code) => {
    if (!present.has(code) || !PHASES[key]) return;
    const [title, text] = PHASES[key];
    const li = document.createElement('li');
    li.className = `phase-${key}`;
    const b = document.createElement('b');
    b.textContent = `${title}. `;
    li.append(b, key === 'stopped' ? `${text} Why this run stopped: ${m.stopSentence}.` : text);
    list.append(li);
  });
  showHolds(m);
  $('card-run').scrollIntoView({ behavior: 'smooth', block: 'nearest' });
}

/** The options of the hold chart of run result `r`: the limit it found, as a_y·cosβ. */
const holdsOptions = (r) => JSON.stringify({ limit_ay_vf_mps2: r.ay_vf_mps2 ?? null });

/** The held-steering tests of the stability search, with why the ramp alone overshoots: each
 *  hold's a_y·cosβ over time (the chart), then the table. */
function showHolds(m) {
  const r = m.result;
  const box = $('hold-notes');
  const l = r.limit;
  if (!l || l.method !== 'stability_search') {
    box.hidden = true;
    $('hold-table').replaceChildren();
    return;
  }
  box.hidden = false;
  $('hold-why').textContent = HOLD_NOTE;
  const found = r.ay_corr_mps2 != null ? `${r.ay_corr_mps2.toFixed(4)} m/s² at δ = ${l.delta_rad.toFixed(6)} rad` : 'no steady state';
  $('hold-summary').textContent = `Here the ramp alone gave a_y,corr = ${l.ramp_ay_corr_mps2.toFixed(4)} m/s² at δ = ${l.ramp_delta_rad.toFixed(6)} rad; ` +
    `the held-steering tests give ${found}` + (l.fold ? ' (the fitted fold).' : '.') +
    ' The chart draws each hold\'s a_y·cosβ from its start, numbered as in the table: the steady ones level off, the ones the car left climb away.';
  try {
    const drawn = JSON.parse(W.drawHolds($('chart-holds'), m.holds, holdsOptions(r)));
    app.mappings.holds = drawn;
    $('chart-holds').dataset.lines = JSON.stringify(drawn.lines);
  } catch (e) {
    message(`cannot draw the held-steering tests: ${e.message}`);
  }
  const table = document.createElement('table');
  table.className = 'holds';
  const head = table.createTHead().insertRow();
  for (const h of ['#', 'held δ [rad]', 'verdict', 'a_y,corr [m/s²]', 'β [rad]', 'held [s]']) {
    const th = document.createElement('th');
    th.textContent = h;
    head.append(th);
  }
  const body = table.createTBody();
  l.holds.forEach((h, k) => {
    const row = body.insertRow();
    row.className = `hold-${h.verdict}`;
    for (const v of [k + 1, h.delta_rad.toFixed(7), h.verdict, h.ay_corr_mps2.toFixed(4), h.beta_rad.toFixed(5), h.held_s.toFixed(1)]) {
      row.insertCell().textContent = String(v);
    }
  });
  $('hold-table').replaceChildren(table);
}

// ---------------------------------------------------------------- start

async function main() {
  await init();
  const layout = JSON.parse(W.recordLayout());
  STRIDE = layout.stride;
  F = layout.offsets;
  STATUS_NAMES = W.statusNames();
  PHASE_NAMES = W.phaseNames();
  MODELS = new Map(JSON.parse(W.models()).map((m) => [m.name, m]));
  setFields(W.editorFields());
  setWords((key) => JSON.parse(W.ocdWords(key)));
  for (const m of MODELS.values()) if (m.listed) $('model').append(new Option(m.title, m.name));
  $('model').addEventListener('change', () => {
    const m = $('model').value;
    // Back to the car from a file: the car as it was loaded.
    if (isCarFile(m) && app.lastCar) applySetup({ ...loadModel(m), ocd: { set: app.lastCar.set } }, app.lastCar.name);
    else applySetup(loadModel(m));
  });
  $('run').addEventListener('click', run);
  $('cancel').addEventListener('click', cancel);
  $('reset').addEventListener('click', () => {
    if (app.car) applySetup({ ...loadModel(app.setup.model), ocd: { set: app.car.set } }, app.car.name);
    else applySetup(loadModel(app.setup?.model ?? 'validation'));
  });
  $('copy-link').addEventListener('click', async () => {
    try {
      await navigator.clipboard.writeText(location.href);
      message('Link copied: it opens this exact setup.', 'info');
    } catch {
      message(`Copy this link: ${location.href}`, 'info');
    }
  });
  wireCharts();
  wireCarFile();
  $('compare-pin').addEventListener('click', pin);
  $('compare-clear').addEventListener('click', unpin);
  compareState();
  for (const b of document.querySelectorAll('#exports button[data-format]')) {
    b.addEventListener('click', () => app.worker.postMessage({ type: 'export', id: app.sweepId, format: b.dataset.format }));
  }

  let setup = loadModel('validation');
  if (location.hash.length > 1) {
    try {
      const shared = JSON.parse(W.decodeShareLink(location.hash));
      setup = shared.setup;
      app.view = shared.view;
      if (shared.compare) {
        // A comparison: run A first, pin it, then B (see finish()).
        app.pendingB = { setup: shared.setup };
        setup = shared.compare;
      }
    } catch (e) {
      message(`This link could not be opened: ${e.message}. Showing the defaults instead.`, 'error', 'link');
    }
  }
  applySetup(setup);
  app.worker = await startWorker();
  setState('idle');
  if (app.valid) run(); // a first diagram on load, from the defaults or the shared setup
}

main().catch((e) => {
  message(`The page could not start: ${e.message ?? e}`);
  setState('error');
});
