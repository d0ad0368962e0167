// The sweep's charts on the page: the g-g slice, the κ chart, the 3-D view and, with a
// pinned A, the difference view, drawn by the core's charts (`drawGg`, …) with the options
// of the selects; hover and click find the run under the mouse (`pickGg`, `pickKappa`) and
// say it in the core's words (`describeRecord`).
//
// For tests: each canvas keeps the options it was drawn with (dataset.options);
// window.__gggvMappings holds each chart's mapping; document.body.dataset.firstDiagramMs is
// the time from navigation to the first chart drawn with a finished run.

import * as W from './pkg-st/gggv_web.js';
import { canvasPixel, wireDownloads } from './charts.js';
import { $, NO_RECORDS, app, core, message, record } from './state.js';
import { updateHash } from './share-link.js';

window.__gggvMappings = app.mappings;

// While a sweep runs, the charts are redrawn at most every 300 ms: drawing takes the main
// thread's CPU, which on a small machine the worker threads need.
let drawPending = false;
let lastDraw = 0;
export function scheduleDraw() {
  if (drawPending) return;
  drawPending = true;
  const wait = app.running ? Math.max(0, lastDraw + 300 - performance.now()) : 0;
  setTimeout(() => requestAnimationFrame(() => {
    drawPending = false;
    lastDraw = performance.now();
    drawAll();
  }), wait);
}

/** The selects of g̃, v and μ for the grid of the sweep, at the view's choice. */
export function fillSelects() {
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

const selected = (id, values) => values[Number($(id).value) || 0];

/** The μ values shown: all of them overlaid, or the selected one. */
function shownMus() {
  return app.grid.mu.length > 1 && $('overlay-mu').checked ? app.grid.mu : [selected('select-mu', app.grid.mu)];
}

/** The μ of the κ and 3-D charts: the selected one, or none (every run) where the core's
 *  texts name no μ (`showsMu`: a sweep at μ = 1). */
function chartMu() {
  const mu = selected('select-mu', app.grid.mu);
  return W.showsMu(app.grid.mu, mu) ? mu : null;
}

function ggOptions() {
  const speeds = $('overlay').checked ? app.grid.v : [selected('select-v', app.grid.v)];
  return { gz: selected('select-gz', app.grid.gz), speeds, mus: shownMus(), circle: app.circle };
}

const kappaOptions = () => ({ gz: selected('select-gz', app.grid.gz), mu: chartMu(), highlight: app.highlight });
const surfaceOptions = () => ({ gz: selected('select-gz', app.grid.gz), mu: chartMu(), yaw: app.yaw, pitch: app.pitch });
const diffOptions = () => ({ gz: selected('select-gz', app.grid.gz), mu: chartMu(), speeds: app.grid.v });

export function drawAll() {
  if (!app.grid) return;
  try {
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
      $('diff-info').textContent = d.summary;
    }
    if (!document.body.dataset.firstDiagramMs && app.records.some((x, i) => i % core.stride === core.F.status && Number.isFinite(x))) {
      document.body.dataset.firstDiagramMs = performance.now().toFixed(0);
    }
  } catch (e) {
    message(`cannot draw: ${e.message}`);
  }
}

/** Run `i` in the core's words (its record, the sweep's μ values, whether it is a probe). */
export const describeRun = (i) => W.describeRecord(record(i), app.grid.mu, i >= app.cube);

/** A download's file name: the chart's title, the model (or car file) and the setup (its
 *  grid, and a hash of its share link, which names it exactly). */
export function fileName(title) {
  const s = app.recordsSetup ?? app.setup;
  const model = app.car ? `car ${app.car.name.replace(/\.json$/i, '')}` : s.model;
  const r = (x) => (x.count === 1 ? `${x.min}` : `${x.min}…${x.max}×${x.count}`);
  const mus = app.grid?.mu ?? [s.grid.mu.min];
  const grid = `v ${r(s.grid.v)}, ax ${r(s.grid.ax)}, gz ${r(s.grid.gz)}` + (W.showsMu(mus, mus[0]) ? `, mu ${r(s.grid.mu)}` : '');
  let h = 0x811c9dc5;
  for (const c of location.hash) h = Math.imul(h ^ c.charCodeAt(0), 0x01000193) >>> 0;
  // (A comparison's charts say so in their titles: "… A dashed, B solid".)
  return `${title} - ${model} - ${grid} - setup ${h.toString(16).padStart(8, '0')}`
    .replace(/m\/s/g, 'm-s')
    .replace(/[\\/:*?"<>|#]+/g, '-')
    .replace(/\s+/g, ' ')
    .trim();
}

const HOVER_HINT = 'Hover a point for its numbers; click it to run it alone.';

/** Hover and click on a chart whose run under the mouse `pick(canvas, mapping, px, py)` finds. */
function wirePicking(canvas, key, options, pick, info, onPick) {
  const at = (e) => {
    const mapping = app.mappings[key];
    if (!mapping) return undefined;
    const [px, py] = canvasPixel(canvas, e);
    return pick(app.records, JSON.stringify(options()), JSON.stringify(mapping), px, py);
  };
  canvas.addEventListener('mousemove', (e) => {
    const i = at(e);
    $(info).textContent = i !== undefined ? describeRun(i) : HOVER_HINT;
    canvas.style.cursor = i !== undefined ? 'pointer' : 'default';
  });
  canvas.addEventListener('click', (e) => {
    const i = at(e);
    if (i !== undefined) onPick(i);
  });
}

/** The 3-D view turns as it is dragged. */
function wireRotation(c3) {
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
}

/** Wires the charts: picking (`onPick(i)` for a click on run `i`), rotation, the selects
 *  (which are part of the share link's view) and the downloads. */
export function wireViews(onPick) {
  wirePicking($('chart-gg'), 'gg', ggOptions, W.pickGg, 'gg-info', onPick);
  wirePicking($('chart-kappa'), 'kappa', kappaOptions, W.pickKappa, 'kappa-info', onPick);
  wireRotation($('chart-3d'));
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
  const svgOf = (fn, options) => () => fn(app.records, app.pinned?.records ?? NO_RECORDS, JSON.stringify(options()), 900, 680);
  const named = (key) => () => fileName(app.mappings[key]?.title ?? key);
  wireDownloads($('card-gg'), $('chart-gg'), named('gg'), svgOf(W.svgGg, ggOptions));
  wireDownloads($('card-kappa'), $('chart-kappa'), named('kappa'), svgOf(W.svgKappa, kappaOptions));
  wireDownloads($('card-3d'), $('chart-3d'), named('surface'), svgOf(W.svgSurface, surfaceOptions));
  wireDownloads($('card-diff'), $('chart-diff'), named('diff'), svgOf(W.svgDiff, diffOptions));
}
