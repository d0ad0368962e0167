// The A/B comparison: a finished result pinned as A stays in the page while B is changed and
// run; every chart then draws A dashed under B, and the list says in the core's words what
// differs between the two setups.
//
// For tests: #compare-pin pins the result as A, #compare-clear unpins it.

import * as W from './pkg-st/gggv_web.js';
import { $, app, message } from './state.js';
import { updateHash } from './share-link.js';
import { drawAll } from './views.js';

/** Pins the finished result as A: its setup and its numbers stay in the page. */
export function pin() {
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

/** The buttons, the state line and the list of differences (`differenceTexts`). */
export function compareState() {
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
  let diffs = [];
  try {
    diffs = JSON.parse(W.differenceTexts(JSON.stringify(p.setup), JSON.stringify(app.recordsSetup)));
  } catch (e) {
    message(`cannot compare the setups: ${e.message}`);
  }
  $('compare-state').textContent = diffs.length
    ? `A is pinned (${p.summary.split(' · ')[0]}). B differs from A in:`
    : 'A is pinned. Change anything and run: B is drawn solid over A dashed.';
  for (const d of diffs) {
    const li = document.createElement('li');
    li.textContent = d.text;
    li.dataset.key = d.key;
    list.append(li);
  }
}

export function wireComparison() {
  $('compare-pin').addEventListener('click', pin);
  $('compare-clear').addEventListener('click', unpin);
  compareState();
}
