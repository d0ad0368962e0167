// The single-run inspector: a run clicked on a chart is run alone in the worker; its time
// series is drawn by phase with each phase explained, why it stopped is said in the core's
// sentence, and a run whose limit the stability search decided shows its held-steering tests
// (a chart over time and the table, in the core's words and numbers).

import * as W from './pkg-st/gggv_web.js';
import { wireDownloads } from './charts.js';
import { $, app, core, message } from './state.js';
import { post } from './worker-client.js';
import { describeRun, drawAll, fileName } from './views.js';

/** Runs run `index` alone (the worker answers with `showSingle`). */
export function inspect(index) {
  app.highlight = index;
  $('run-title').textContent = `Running ${describeRun(index)} …`;
  post({ type: 'single', id: app.sweepId, index });
  drawAll();
}

/** Each phase explained, `{name: [title, text]}`: the core's words (`Phase::explanation`). */
let phaseWords = null;
const explained = () => (phaseWords ??= JSON.parse(W.phaseWords()));

/** The options of the hold chart of run result `r`: the limit it found, as a_y·cosβ. */
const holdsOptions = (r) => JSON.stringify({ limit_ay_vf_mps2: r.ay_vf_mps2 ?? null });

/** The worker's single run: `{flat, phase, holds, result, stopSentence}`. */
export function showSingle(m) {
  app.single = m;
  const json = JSON.stringify(m.result);
  $('card-run').hidden = false;
  $('run-title').textContent = `One run: ${W.describeResult(json, app.grid.mu)}`;
  // Why it stopped, in the core's words (`RunResult::stop_sentence`, what `gggv run` prints).
  $('run-why').textContent = `Why it stopped: ${m.stopSentence}.`;
  try {
    W.drawTimeSeries($('chart-run'), m.flat, m.phase);
  } catch (e) {
    message(`cannot draw the run: ${e.message}`);
  }
  phaseNotes(m);
  showHolds(m, json);
  $('card-run').scrollIntoView({ behavior: 'smooth', block: 'nearest' });
}

/** Each phase the run went through, explained, in the order of the phases (the phase codes
 *  index `phaseNames()`). */
function phaseNotes(m) {
  const present = new Set(m.phase);
  const list = $('phase-notes');
  list.replaceChildren();
  core.phaseNames.forEach((key, code) => {
    if (!present.has(code) || key === 'hold' || !explained()[key]) return;
    const [title, text] = explained()[key];
    const li = document.createElement('li');
    li.className = `phase-${key}`;
    const b = document.createElement('b');
    b.textContent = `${title}. `;
    li.append(b, key === 'stopped' ? `${text} Why this run stopped: ${m.stopSentence}.` : text);
    list.append(li);
  });
}

/** The held-steering tests of the stability search, with why the ramp alone overshoots: each
 *  hold's a_y·cosβ over time (the chart), then the table (`holdRows`). */
function showHolds(m, json) {
  const summary = W.holdSummary(json);
  const box = $('hold-notes');
  if (summary === undefined) {
    box.hidden = true;
    $('hold-table').replaceChildren();
    return;
  }
  box.hidden = false;
  $('hold-why').textContent = explained().hold[1];
  $('hold-summary').textContent = `Here ${summary}.` +
    ' The chart draws each hold\'s a_y·cosβ from its start, numbered as in the table: the steady ones level off, the ones the car left climb away.';
  const detached = W.detachedWords(json);
  const note = $('hold-detached');
  note.hidden = detached === undefined;
  note.textContent = detached === undefined ? '' :
    `A detached stable branch: ${detached}. The car holds it only when steered into it quickly; ` +
    'steered slowly, as a planner assumes, it leaves the branch that grows from straight running at the fold above, so the limit stays that fold.';
  try {
    const drawn = JSON.parse(W.drawHolds($('chart-holds'), m.holds, holdsOptions(m.result)));
    app.mappings.holds = drawn;
    $('chart-holds').dataset.lines = JSON.stringify(drawn.lines);
  } catch (e) {
    message(`cannot draw the held-steering tests: ${e.message}`);
  }
  const { columns, rows } = JSON.parse(W.holdRows(json));
  const table = document.createElement('table');
  table.className = 'holds';
  const head = table.createTHead().insertRow();
  for (const h of columns) {
    const th = document.createElement('th');
    th.textContent = h;
    head.append(th);
  }
  const body = table.createTBody();
  for (const cells of rows) {
    const row = body.insertRow();
    row.className = `hold-${cells[2]}`;
    for (const c of cells) row.insertCell().textContent = c;
  }
  $('hold-table').replaceChildren(table);
}

/** The inspector's downloads: the time series and the held-steering tests. */
export function wireInspector() {
  const title = () => $('run-title').textContent;
  wireDownloads($('card-run'), $('chart-run'), () => fileName(title()), () => W.svgTimeSeries(app.single.flat, app.single.phase, 900, 900));
  wireDownloads($('run-holds'), $('chart-holds'), () => fileName(`held-steering tests - ${title()}`), () => W.svgHolds(app.single.holds, holdsOptions(app.single.result), 900, 520));
}
