// The setup panel: the model list, the two editors (the general settings, and the
// double-track parameters of OCD models), a car read from a file, the core's check of every
// edit, and Reset. A valid setup becomes `app.setup` and the share link.
//
// #model-file reads a car's OCD parameter file (errors in #model-file-error).

import * as W from './pkg-st/gggv_web.js';
import { Editor, FIELDS } from './editor.js';
import { OcdEditor } from './ocd-editor.js';
import { $, app, clearMessage, core, message } from './state.js';
import { updateHash } from './share-link.js';

// The fields whose text is not a value, of each editor.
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

/** The field an error at `path` is shown at: a setting (or OCD key) itself, a range's part
 *  (grid.v.min) at its range. */
function errorField(path) {
  const parent = path.split('.').slice(0, -1).join('.');
  return !FIELDS[path] && FIELDS[parent] ? parent : path;
}

function edited(setup, parseErrors) {
  const errors = new Map();
  for (const [path, msg] of parseErrors) errors.set(errorField(path), msg);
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

/** Whether the model takes OCD double-track parameters (its registry entry says so). */
const isOcd = (model) => core.models.get(model)?.params === 'ocd';

/** The model whose parameters are a car read from a file (the registry's entry without a
 *  built-in base set). */
const isCarFile = (model) => isOcd(model) && core.models.get(model)?.base == null;

/** The default setup of a model (and procedure), which also becomes the editor's defaults. */
export function loadModel(model, procedure = 'gggv') {
  app.defaults = JSON.parse(W.defaultSetup(model, procedure));
  return structuredClone(app.defaults);
}

/** Shows `setup` in the panel (a car from a file named `carName`) and checks it. */
export function applySetup(setup, carName) {
  app.defaults = JSON.parse(W.defaultSetup(setup.model, setup.maneuver.procedure));
  const file = isCarFile(setup.model);
  app.car = file ? { name: carName ?? app.car?.name ?? 'from the link', set: setup.ocd.set } : null;
  app.carSet = file ? setup.ocd.set : null;
  if (app.car) app.lastCar = app.car;
  let option = [...$('model').options].find((o) => o.value === setup.model);
  if (!option) {
    option = new Option(core.models.get(setup.model)?.title ?? setup.model, setup.model);
    $('model').append(option);
  }
  if (file) option.textContent = `${core.models.get(setup.model).title}: ${app.car.name}`;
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

/** Reads a car's OCD parameter file through the core's loader (`loadCarFile`, the one
 *  `--model FILE.json` uses) and calls `loaded()`. A refused file changes nothing. */
async function loadCarFile(file, loaded) {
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
  loaded();
}

/** A car file chosen in #model-file or dropped on the page. */
function wireCarFile(loaded) {
  const input = $('model-file');
  input.addEventListener('change', () => {
    const f = input.files?.[0];
    if (f) loadCarFile(f, loaded);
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
    loadCarFile(f, loaded);
  });
}

/** Fills the model list and wires it, Reset and the car file; `carLoaded()` runs after a
 *  car file was read. */
export function wireSetupPanel(carLoaded) {
  for (const m of core.models.values()) if (m.listed) $('model').append(new Option(m.title, m.name));
  $('model').addEventListener('change', () => {
    const m = $('model').value;
    // Back to the car from a file: the car as it was loaded.
    if (isCarFile(m) && app.lastCar) applySetup({ ...loadModel(m), ocd: { set: app.lastCar.set } }, app.lastCar.name);
    else applySetup(loadModel(m));
  });
  $('reset').addEventListener('click', () => {
    if (app.car) applySetup({ ...loadModel(app.setup.model), ocd: { set: app.car.set } }, app.car.name);
    else applySetup(loadModel(app.setup?.model ?? 'validation'));
  });
  wireCarFile(carLoaded);
}
