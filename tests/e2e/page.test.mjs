// End-to-end tests of the page in a real headless Chromium (Debian's chromium, driven by
// playwright-core). Needs `www/build` to have run and the release CLI to be built.
//
//   node --test tests/e2e/

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { createRequire } from 'node:module';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const require = createRequire(path.join(root, 'www/package.json'));
const { chromium } = require('playwright-core');
const targetDir = process.env.CARGO_TARGET_DIR ?? path.join(root, 'target');
const gggv = path.join(targetDir, 'release/gggv');
const shots = path.join(root, 'tests/e2e/out');
fs.mkdirSync(shots, { recursive: true });

const servers = [];
let isolated; // base URL with COOP/COEP
let plain; // base URL without them

function serve(extra) {
  return new Promise((resolve, reject) => {
    const p = spawn('python3', [path.join(root, 'www/serve.py'), '--port', '0', ...extra], { stdio: ['ignore', 'pipe', 'inherit'] });
    servers.push(p);
    p.stdout.on('data', (d) => {
      const m = /at (http:\/\/[^ ]+)\/index\.html/.exec(String(d));
      if (m) resolve(m[1]);
    });
    p.on('exit', (code) => reject(new Error(`server exited with ${code}`)));
  });
}

async function browser() {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'gggv-e2e-'));
  const ctx = await chromium.launchPersistentContext(dir, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1400, height: 1000 },
    acceptDownloads: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  const errors = [];
  ctx.on('page', (p) => p.on('pageerror', (e) => errors.push(e.message)));
  return { ctx, errors, close: () => ctx.close() };
}

/** Opens `url` and waits until the page's state is one of `states`. */
async function open(ctx, url, states = ['done', 'error']) {
  const page = await ctx.newPage();
  await page.goto(url);
  await waitState(page, states);
  return page;
}

async function waitState(page, states, timeout = 60_000) {
  await page.waitForFunction((s) => s.includes(document.body?.dataset.state), states, { timeout });
  return page.evaluate(() => document.body.dataset.state);
}

const download = (page, id) => page.evaluate(async (id) => {
  const a = document.getElementById(id);
  if (!a.href.startsWith('blob:') && !a.href.startsWith('data:')) throw new Error(`#${id} has no file: ${a.href}`);
  return (await fetch(a.href)).text();
}, id);

function cliCsv(args) {
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'gggv-cli-'));
  execFileSync(gggv, ['sweep', ...args, '--out', out], { stdio: ['ignore', 'ignore', 'inherit'] });
  return fs.readFileSync(path.join(out, 'gggv.csv'), 'utf8');
}

function cliCsvFromJson(json) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'gggv-json-'));
  const file = path.join(dir, 'gggv.json');
  fs.writeFileSync(file, json);
  return cliCsv(['--config', file]);
}

before(async () => {
  assert.ok(fs.existsSync(path.join(root, 'www/pkg-mt/gggv_web_bg.wasm')), 'run www/build first');
  assert.ok(fs.existsSync(gggv), 'build the CLI first: cargo build --release --bin gggv');
  isolated = await serve([]);
  plain = await serve(['--no-isolation']);
});

after(() => {
  for (const s of servers) s.kill();
});

test('the default sweep runs with threads and its CSV is byte-identical to the CLI', async () => {
  const b = await browser();
  try {
    const page = await open(b.ctx, `${isolated}/index.html`);
    assert.equal(await page.evaluate(() => document.body.dataset.state), 'done');
    const mode = await page.textContent('#mode');
    assert.match(mode, /^\d+ threads/, mode);
    // The model list is the registry's (the wasm API's models()): every model, each with
    // its title, not its bare name.
    const options = await page.$$eval('#model option', (os) => os.map((o) => [o.value, o.textContent]));
    assert.deepEqual(options.map(([v]) => v), ['validation', 'ocd-mf52', 'ocd-mf-simple', 'ocd-mf-simple-extended', 'ocd-linear']);
    for (const [value, title] of options) assert.ok(title.length > value.length && title !== value, `${value}: ${title}`);
    assert.equal(options[1][1], 'double-track race car, MF 5.2 tires');
    const csv = await download(page, 'download-csv');
    assert.equal(csv, cliCsv(['--model', 'validation']));
    const json = await download(page, 'download-json');
    assert.equal(cliCsvFromJson(json), csv);
    // A chart was drawn: the g-g canvas is not blank.
    const inked = await page.evaluate(() => {
      const c = document.getElementById('chart-gg');
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i] < 200 || d[i + 1] < 200 || d[i + 2] < 200) n++;
      return n;
    });
    assert.ok(inked > 5000, `only ${inked} inked pixels`);
    assert.ok((await page.evaluate(() => location.hash)).startsWith('#v7='));
    // Each chart downloads as SVG and PNG.
    for (const card of ['card-gg', 'card-kappa', 'card-3d']) {
      const [svg] = await Promise.all([page.waitForEvent('download'), page.click(`#${card} .svg`)]);
      const text = fs.readFileSync(await svg.path(), 'utf8');
      assert.match(text, /^<svg[^>]*width="900"/, card);
      assert.match(text, /<text/, card);
      const [png] = await Promise.all([page.waitForEvent('download'), page.click(`#${card} .png`)]);
      assert.deepEqual([...fs.readFileSync(await png.path()).subarray(1, 4)], [0x50, 0x4e, 0x47], card);
    }
    await page.screenshot({ path: path.join(shots, 'default-threads.png'), fullPage: true });
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
});

test('planner exports from the page are the CLI\'s bytes', async () => {
  const b = await browser();
  try {
    const page = await open(b.ctx, `${isolated}/index.html`);
    await page.click('#exports summary');
    await page.click('#exports button[data-format="ggv-csv"]');
    await page.click('#exports button[data-format="tumrt"]');
    await page.waitForFunction(() => document.querySelectorAll('#export-files a').length >= 18);
    const files = await page.evaluate(async () => {
      const out = {};
      for (const a of document.querySelectorAll('#export-files a')) {
        out[a.textContent] = [...new Uint8Array(await (await fetch(a.href)).arrayBuffer())];
      }
      return out;
    });
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'gggv-exp-'));
    execFileSync(gggv, ['sweep', '--model', 'validation', '--export', 'ggv-csv,tumrt', '--out', dir], { stdio: 'ignore' });
    for (const name of ['ggv.csv', 'ax_max_machines.csv', 'tumrt/velocity_frame/rho.npy', 'tumrt/vehicle_frame/gg_exponent.npy']) {
      assert.deepEqual(files[name], [...fs.readFileSync(path.join(dir, name))], name);
    }
    // MLTS needs at least 4 speeds; the default grid has 3: the page says so.
    await page.click('#exports button[data-format="mlts"]');
    await page.waitForSelector('#export-files li.error');
    assert.match(await page.textContent('#export-files li.error'), /mlts: .*4 speeds/);
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
});

test('a double-track sweep in the page gives the CLI\'s bytes, with threads and without', async () => {
  const cli = cliCsv(['--model', 'ocd-mf52', '--v', '30:50:2', '--gz', '9.81', '--ax', '-9:7:3']);
  for (const base of [`${isolated}/index.html`, `${plain}/index.html?threads=0`]) {
    const b = await browser();
    try {
      const page = await open(b.ctx, base);
      await page.selectOption('#model', 'ocd-mf52');
      for (const [id, v] of [['grid.v.min', '30'], ['grid.v.max', '50'], ['grid.v.count', '2'], ['grid.gz.min', '9.81'], ['grid.gz.max', '9.81'], ['grid.gz.count', '1'], ['grid.ax.min', '-9'], ['grid.ax.max', '7'], ['grid.ax.count', '3']]) {
        await page.fill(`[id="f-${id}"]`, v);
      }
      await page.click('#run');
      await waitState(page, ['running', 'done']);
      await waitState(page, ['done']);
      assert.equal(await download(page, 'download-csv'), cli, base);
      assert.deepEqual(b.errors, []);
    } finally {
      await b.close();
    }
  }
});

test('the single-threaded fallback gives the same bytes', async () => {
  const b = await browser();
  try {
    const page = await open(b.ctx, `${plain}/index.html?threads=0`);
    assert.match(await page.textContent('#mode'), /^single-threaded/);
    assert.equal(await page.evaluate(() => self.crossOriginIsolated), false);
    const csv = await download(page, 'download-csv');
    assert.equal(csv, cliCsv(['--model', 'validation']));
    await page.screenshot({ path: path.join(shots, 'default-single.png'), fullPage: true });
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
});

test('on a host without COOP/COEP headers the service worker makes the page isolated', async () => {
  const b = await browser();
  try {
    const page = await b.ctx.newPage();
    await page.goto(`${plain}/index.html`);
    // coi-serviceworker registers, reloads once, and the page runs with threads.
    await page.waitForFunction(() => self.crossOriginIsolated && document.body?.dataset.state === 'done', null, { timeout: 60_000 });
    assert.match(await page.textContent('#mode'), /^\d+ threads/);
    assert.equal(await download(page, 'download-csv'), cliCsv(['--model', 'validation']));
  } finally {
    await b.close();
  }
});

test('an edited setup round-trips through its share link in a fresh browser', async () => {
  let link;
  let csv;
  {
    const b = await browser();
    try {
      const page = await open(b.ctx, `${isolated}/index.html`);
      await page.fill('[id="f-validation.mass_kg"]', '900');
      await page.fill('[id="f-grid.ax.count"]', '13');
      await page.fill('[id="f-grid.v.min"]', '25');
      await page.click('#run');
      await waitState(page, ['running', 'done']);
      await waitState(page, ['done']);
      csv = await download(page, 'download-csv');
      link = page.url();
      assert.match(link, /#v7=/);
      assert.equal(csv, cliCsvFromJson(await download(page, 'download-json')));
      assert.match(csv.split('\n')[1], /^10,25,-30,/);
      assert.deepEqual(b.errors, []);
    } finally {
      await b.close();
    }
  }
  const b = await browser();
  try {
    const page = await open(b.ctx, link);
    assert.equal(await download(page, 'download-csv'), csv);
    assert.equal(await page.inputValue('[id="f-validation.mass_kg"]'), '900');
    assert.equal(page.url(), link);
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
});

test('a malformed or future-version link says what is wrong and falls back to the defaults', async () => {
  const b = await browser();
  try {
    for (const [hash, words] of [['#v1=%%%garbage', /not valid base64/], ['#v9=e30', /newer gggv/], ['#hello', /expected '#v1=/]]) {
      const page = await open(b.ctx, `${isolated}/index.html${hash}`);
      const text = await page.textContent('#message');
      assert.match(text, /could not be opened/);
      assert.match(text, words);
      assert.equal(await page.inputValue('[id="f-validation.mass_kg"]'), '782');
      assert.equal(await page.evaluate(() => document.body.dataset.state), 'done');
      await page.screenshot({ path: path.join(shots, 'malformed-link.png') });
      await page.close();
    }
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
});

test('bad input is shown at the field and nothing runs until it is fixed', async () => {
  const b = await browser();
  try {
    const page = await open(b.ctx, `${isolated}/index.html`);
    await page.fill('[id="f-validation.mass_kg"]', '-5');
    const row = page.locator('[data-field="validation.mass_kg"]');
    assert.match(await row.locator('.error').textContent(), /validation\.mass_kg = -5: must be a finite number > 0/);
    assert.equal(await page.isDisabled('#run'), true);
    await page.fill('[id="f-grid.v.min"]', 'fast');
    assert.match(await page.locator('[data-field="grid.v"] .error').textContent(), /not a number/);
    await page.screenshot({ path: path.join(shots, 'invalid-input.png') });
    await page.fill('[id="f-grid.v.min"]', '30');
    await page.fill('[id="f-validation.mass_kg"]', '782');
    assert.equal(await page.isDisabled('#run'), false);
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
});

test('every setting has the core\'s words; the held-steering settings are editable with their own errors', async () => {
  const b = await browser();
  try {
    const page = await open(b.ctx, `${isolated}/index.html`);
    await page.click('details.advanced > summary');
    const labels = await page.$$eval('#params .field > label', (ls) => ls.map((l) => l.textContent));
    assert.ok(labels.length > 60, `${labels.length} settings`);
    assert.deepEqual(labels.filter((t) => /^[a-z_]+\.[a-z_.]+/.test(t)), [], 'a label that is a raw key');
    const options = (id) => page.$$eval(`[id="${id}"] option`, (o) => o.map((x) => x.value));
    assert.deepEqual(await options('f-maneuver.ramp.scoring'), ['last-stable', 'reference']);
    assert.deepEqual(await options('f-maneuver.settle.signal'), ['speed', 'model-ax']);
    assert.deepEqual(await options('f-maneuver.procedure'), ['gggv', 'reference']);
    assert.match(await page.textContent('[data-field="maneuver.search.max_s"] label'), /Hold: longest.*\[s\]/);
    await page.fill('[id="f-maneuver.search.max_s"]', '-1');
    assert.match(await page.locator('[data-field="maneuver.search.max_s"] .error').textContent(), /maneuver\.search\.max_s = -1: must be a finite number > 0/);
    assert.equal(await page.isDisabled('#run'), true);
    await page.fill('[id="f-maneuver.search.max_s"]', '20');
    assert.equal(await page.isDisabled('#run'), false);
    assert.equal(await page.textContent('[data-field="maneuver.search.max_s"] .default'), 'default: 30');
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
});

test('a coarse step on the double-track model is warned about with the registry\'s limits', async () => {
  const b = await browser();
  try {
    const page = await open(b.ctx, `${isolated}/index.html`);
    await page.click('details.advanced > summary'); // the manoeuvre settings
    await page.fill('[id="f-maneuver.dt_s"]', '0.004');
    assert.equal(await page.textContent('#run-warning'), '', 'the validation model has no step limit');
    await page.selectOption('#model', 'ocd-mf52');
    await page.click('details.advanced > summary');
    await page.fill('[id="f-maneuver.dt_s"]', '0.004');
    await page.fill('[id="f-grid.v.max"]', '50');
    assert.equal(await page.textContent('#run-warning'),
      'Warning: dt = 0.004 s is too coarse for the double-track model above 40 m/s or g̃ = 12 m/s² (use ≤ 0.002 s).');
    await page.fill('[id="f-maneuver.dt_s"]', '0.002');
    assert.equal(await page.textContent('#run-warning'), '');
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
});

test('cancel stops a long sweep within a fraction of a second', async () => {
  const b = await browser();
  try {
    const page = await open(b.ctx, `${isolated}/index.html`);
    // 41 speeds × 2 g̃ × 601 a_x: many seconds of work.
    await page.fill('[id="f-grid.v.min"]', '10');
    await page.fill('[id="f-grid.v.max"]', '90');
    await page.fill('[id="f-grid.v.count"]', '41');
    await page.fill('[id="f-grid.ax.count"]', '600');
    await page.click('#run');
    await page.waitForFunction(() => document.getElementById('progress-bar').value > 0);
    const ms = await page.evaluate(async () => {
      const t0 = performance.now();
      document.getElementById('cancel').click();
      while (document.body.dataset.state === 'running') await new Promise((r) => setTimeout(r, 5));
      return performance.now() - t0;
    });
    assert.equal(await page.evaluate(() => document.body.dataset.state), 'idle');
    assert.ok(ms < 500, `cancel took ${ms} ms`);
    assert.match(await page.textContent('#message'), /cancelled after \d+ of 49282 runs/);
    // The page still works: a new sweep runs to the end.
    await page.click('#reset');
    await page.click('#run');
    await waitState(page, ['done']);
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
});

test('clicking a point runs it alone and shows its phases', async () => {
  const b = await browser();
  try {
    const page = await open(b.ctx, `${isolated}/index.html`);
    const box = await page.locator('#chart-gg').boundingBox();
    const m = await page.evaluate(() => JSON.parse(JSON.stringify(window.__gggvMappings?.gg ?? null)));
    assert.ok(m, 'the g-g chart exposes its mapping');
    // The run at a_x = 0, on the right side of the envelope (a_y = √396 at v = 30).
    const fx = (Math.sqrt(396) - m.x[0]) / (m.x[1] - m.x[0]);
    const fy = (m.y[1] - 0) / (m.y[1] - m.y[0]);
    const scale = box.width / 760;
    await page.mouse.click(box.x + (m.left + fx * (m.right - m.left)) * scale, box.y + (m.top + fy * (m.bottom - m.top)) * scale);
    await page.waitForSelector('#card-run:not([hidden])');
    await page.waitForFunction(() => document.querySelectorAll('#phase-notes li').length >= 3);
    const title = await page.textContent('#run-title');
    assert.match(title, /a_x = 0 m\/s² → understeer, a_y,max = 19\.8997/);
    const notes = await page.textContent('#phase-notes');
    assert.match(notes, /Settle/);
    assert.match(notes, /Gain test/);
    // Why it stopped, in the core's words (`stop_sentence`).
    assert.match(notes, /Why this run stopped: the ramp found the understeer peak: /);
    assert.match(await page.textContent('#run-why'), /^Why it stopped: the ramp found the understeer peak: .*\.$/);
    await page.locator('#card-run').screenshot({ path: path.join(shots, 'single-run.png') });
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
});

test('an oversteer point shows its held-steering tests and why the ramp alone overshoots', async () => {
  // MF52 at v = 30, a_x = −9: the ramp runs past a fold of the steady states; the stability
  // search's holds decide the limit. The page's run is the CLI's (same CSV bytes).
  const args = ['--model', 'ocd-mf52', '--v', '30:30:1', '--gz', '9.81:9.81:1', '--ax', '-13:-5:3'];
  const cli = cliCsv(args);
  const row = cli.trim().split('\n')[2].split(',');
  assert.equal(row[2], '-9');
  const ay = Number(row[3]);
  assert.equal(row[7], 'oversteer');
  const b = await browser();
  try {
    const page = await open(b.ctx, `${isolated}/index.html`);
    await page.selectOption('#model', 'ocd-mf52');
    for (const [id, v] of [['grid.v.min', '30'], ['grid.v.max', '30'], ['grid.v.count', '1'], ['grid.gz.min', '9.81'], ['grid.gz.max', '9.81'], ['grid.gz.count', '1'], ['grid.ax.min', '-13'], ['grid.ax.max', '-5'], ['grid.ax.count', '3']]) {
      await page.fill(`[id="f-${id}"]`, v);
    }
    await page.click('#run');
    await waitState(page, ['running', 'done']);
    await waitState(page, ['done']);
    assert.equal(await download(page, 'download-csv'), cli);
    const box = await page.locator('#chart-gg').boundingBox();
    const m = await page.evaluate(() => JSON.parse(JSON.stringify(window.__gggvMappings?.gg ?? null)));
    const fx = (ay - m.x[0]) / (m.x[1] - m.x[0]);
    const fy = (m.y[1] - -9) / (m.y[1] - m.y[0]);
    const scale = box.width / 760;
    await page.mouse.click(box.x + (m.left + fx * (m.right - m.left)) * scale, box.y + (m.top + fy * (m.bottom - m.top)) * scale);
    await page.waitForSelector('#hold-notes:not([hidden])', { timeout: 60_000 });
    const text = await page.textContent('#hold-notes');
    assert.match(text, /runs past the fold/);
    assert.match(text, /the ramp alone gave a_y,corr = /);
    const rows = await page.$$eval('#hold-notes tbody tr', (rs) => rs.map((r) => r.className));
    assert.ok(rows.length >= 3, `${rows.length} holds`);
    assert.ok(rows.includes('hold-steady') && rows.some((c) => c !== 'hold-steady'), rows.join(' '));
    const title = await page.textContent('#run-title');
    assert.match(title, new RegExp(`oversteer, a_y,max = ${ay.toFixed(4).replace('.', '\\.')}`));
    // The hold chart: one line per hold, in the table's order, with its verdict and its held
    // δ, each the series `gggv run` writes to holds.csv (as many samples per hold).
    assert.equal(await page.isVisible('#chart-holds'), true);
    const lines = JSON.parse(await page.getAttribute('#chart-holds', 'data-lines'));
    const cells = await page.$$eval('#hold-notes tbody tr', (rs) => rs.map((r) => [...r.cells].map((c) => c.textContent)));
    assert.equal(lines.length, cells.length);
    lines.forEach((l, k) => {
      assert.equal(l.delta_rad.toFixed(7), cells[k][1], `hold ${k + 1}`);
      assert.equal(l.verdict, cells[k][2], `hold ${k + 1}`);
      assert.equal(l.label, `${k + 1}: δ = ${l.delta_rad.toFixed(6)} rad`);
    });
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'gggv-run-'));
    execFileSync(gggv, ['run', '--model', 'ocd-mf52', '--v', '30', '--gz', '9.81', '--ax', '-9', '--out', dir], { stdio: 'ignore' });
    const perHold = new Map();
    for (const row of fs.readFileSync(path.join(dir, 'holds.csv'), 'utf8').trim().split('\n').slice(1)) {
      const h = row.slice(0, row.indexOf(','));
      perHold.set(h, (perHold.get(h) ?? 0) + 1);
    }
    assert.deepEqual(lines.map((l) => l.samples), [...perHold.values()]);
    // Drawn in the verdicts' colours: the canvas has ink of each verdict present.
    const inks = await page.evaluate(() => {
      const c = document.getElementById('chart-holds');
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      const near = (i, [r, g, b]) => Math.abs(d[i] - r) + Math.abs(d[i + 1] - g) + Math.abs(d[i + 2] - b) < 30;
      const n = { steady: 0, leaving: 0 };
      for (let i = 0; i < d.length; i += 4) {
        if (near(i, [0, 158, 115])) n.steady++;
        if (near(i, [213, 94, 0])) n.leaving++;
      }
      return n;
    });
    assert.ok(inks.steady > 500 && inks.leaving > 500, JSON.stringify(inks));
    // Its SVG: a solid line per steady and per leaving hold, and one in the legend of each.
    const [svg] = await Promise.all([page.waitForEvent('download'), page.click('#run-holds .svg')]);
    const svgText = fs.readFileSync(await svg.path(), 'utf8');
    assert.match(svg.suggestedFilename(), /^held-steering tests - One run- v = 30 m-s/);
    for (const [verdict, rgb] of [['steady', '#009E73'], ['leaving', '#D55E00']]) {
      const solid = svgText.split(`<polyline fill="none" opacity="1" stroke="${rgb}" stroke-width="2"`).length - 1;
      assert.equal(solid, lines.filter((l) => l.verdict === verdict).length + 1, verdict);
    }
    for (const l of lines) assert.ok(svgText.includes(`\n${l.label}\n`), l.label);
    assert.match(await page.textContent('#phase-notes'), /Why this run stopped: open-loop instability: /);
    await page.locator('#card-run').screenshot({ path: path.join(shots, 'single-run-holds.png') });
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
});

test('an infeasible point says why it stopped in the core\'s words, on hover and in the inspector', async () => {
  // MF52 at v = 30, a_x = −25 brakes beyond its limit: its wheels lock. The sentence is the
  // one `gggv run` prints after "why:".
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'gggv-run-'));
  const out = execFileSync(gggv, ['run', '--model', 'ocd-mf52', '--v', '30', '--gz', '9.81', '--ax', '-25', '--out', dir], { encoding: 'utf8' });
  assert.match(out, /infeasible \(brake_limit\)/);
  const why = /^\s*why: (.*)$/m.exec(out)?.[1];
  assert.match(why ?? '', /^beyond the braking limit: .* lock at \d+\.\d s$/, out);
  const b = await browser();
  try {
    const page = await open(b.ctx, `${isolated}/index.html`);
    await page.selectOption('#model', 'ocd-mf52');
    await fillGrid(page, { v: [30, 30, 1], gz: [9.81, 9.81, 1], ax: [-25, -25, 1] });
    assert.equal(await runToEnd(page), 'done');
    // The infeasible point sits at a_y = 0, a_x = −25 on the g-g slice.
    const box = await page.locator('#chart-gg').boundingBox();
    const m = await page.evaluate(() => JSON.parse(JSON.stringify(window.__gggvMappings?.gg ?? null)));
    const fx = (0 - m.x[0]) / (m.x[1] - m.x[0]);
    const fy = (m.y[1] - -25) / (m.y[1] - m.y[0]);
    const scale = box.width / 760;
    const at = [box.x + (m.left + fx * (m.right - m.left)) * scale, box.y + (m.top + fy * (m.bottom - m.top)) * scale];
    await page.mouse.move(...at);
    const hover = await page.textContent('#gg-info');
    assert.match(hover, /a_x = -25\.000 m\/s²: infeasible/);
    assert.ok(hover.endsWith(`. Why: ${why}.`), hover);
    await page.mouse.click(...at);
    await page.waitForFunction(() => document.querySelector('#run-title').textContent.startsWith('One run'));
    assert.match(await page.textContent('#run-title'), /a_x = -25 m\/s² → infeasible$/);
    assert.equal(await page.textContent('#run-why'), `Why it stopped: ${why}.`);
    assert.ok((await page.textContent('#phase-notes')).includes(`Why this run stopped: ${why}.`));
    assert.equal(await page.isHidden('#hold-notes'), true, 'no stability search, no holds');
    await page.locator('#card-run').screenshot({ path: path.join(shots, 'single-run-infeasible.png') });
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
});

test('the inspector names a detached stable branch above the fold, as gggv run prints it', async () => {
  // ocd-mf-simple at v = 90, g̃ = 34.3, a_x = −18: the branch from straight running folds at
  // a_y cosβ ≈ 65.7; held at 10 times its largest steady δ, raised in 4 s, the car settles on
  // a second, understeering branch with 6.5 % more grip (tests/planner_grid.rs).
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'gggv-run-'));
  const out = execFileSync(gggv, ['run', '--model', 'ocd-mf-simple', '--v', '90', '--gz', '34.3', '--ax', '-18', '--out', dir], { encoding: 'utf8' });
  const words = /detached stable branch \(not the limit[^)]*\): (.*)$/m.exec(out)?.[1];
  assert.match(words ?? '', /^a_y cosβ = \d+\.\d\d m\/s² held at δ = /, out);
  const held = Number(/a_y cosβ = (\d+\.\d\d)/.exec(words)[1]);
  const b = await browser();
  try {
    const page = await open(b.ctx, `${isolated}/index.html`);
    await page.selectOption('#model', 'ocd-mf-simple');
    await fillGrid(page, { v: [90, 90, 1], gz: [34.3, 34.3, 1], ax: [-18, -18, 1] });
    assert.equal(await runToEnd(page), 'done');
    const row = (await download(page, 'download-csv')).trim().split('\n')[1].split(',');
    const ay = Number(row[3]);
    assert.ok(held > 1.05 * ay, `${held} against the limit ${ay}`);
    const box = await page.locator('#chart-gg').boundingBox();
    const m = await page.evaluate(() => JSON.parse(JSON.stringify(window.__gggvMappings?.gg ?? null)));
    const fx = (ay - m.x[0]) / (m.x[1] - m.x[0]);
    const fy = (m.y[1] - -18) / (m.y[1] - m.y[0]);
    const scale = box.width / 760;
    await page.mouse.click(box.x + (m.left + fx * (m.right - m.left)) * scale, box.y + (m.top + fy * (m.bottom - m.top)) * scale);
    await page.waitForSelector('#hold-detached:not([hidden])', { timeout: 90_000 });
    const note = await page.textContent('#hold-detached');
    assert.ok(note.startsWith(`A detached stable branch: ${words}.`), note);
    assert.match(note, /steered slowly, as a planner assumes/);
    await page.locator('#card-run').screenshot({ path: path.join(shots, 'single-run-detached.png') });
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
});

/** Fills the grid fields: `ranges` maps a grid key to [min, max, count]. */
async function fillGrid(page, ranges) {
  for (const [key, [min, max, count]] of Object.entries(ranges)) {
    await page.fill(`[id="f-grid.${key}.min"]`, String(min));
    await page.fill(`[id="f-grid.${key}.max"]`, String(max));
    await page.fill(`[id="f-grid.${key}.count"]`, String(count));
  }
}

async function runToEnd(page) {
  await page.click('#run');
  await waitState(page, ['running', 'done']);
  return waitState(page, ['done', 'error'], 120_000);
}

test('a μ sweep runs in the page with the CLI\'s bytes, overlays its slices and keeps the view in the link', async () => {
  const b = await browser();
  let link;
  try {
    const page = await open(b.ctx, `${isolated}/index.html`);
    await fillGrid(page, { gz: [9.81, 9.81, 1], v: [40, 40, 1], ax: [-30, 20, 24], mu: [0.6, 1, 3] });
    assert.equal(await runToEnd(page), 'done');
    const csv = await download(page, 'download-csv');
    assert.equal(csv, cliCsv(['--model', 'validation', '--v', '40', '--gz', '9.81', '--ax', '-30:20:24', '--mu', '0.6:1:3']));
    assert.match(csv.split('\n')[0], /^gz_mps2,mu,v_mps,ax_mps2,/);
    // The μ controls appear for a μ sweep; overlaying draws every μ's envelope and circle.
    assert.equal(await page.isVisible('#select-mu'), true);
    assert.deepEqual(await page.$$eval('#select-mu option', (o) => o.map((x) => x.textContent.trim())), ['0.6', '0.8', '1']);
    await page.check('#overlay-mu');
    const options = await page.evaluate(() => JSON.parse(document.getElementById('chart-gg').dataset.options ?? 'null'));
    assert.deepEqual(options?.mus, [0.6, 0.8, 1]);
    await page.locator('#card-gg').screenshot({ path: path.join(shots, 'mu-overlay-validation.png') });
    // The κ chart follows the selected μ.
    await page.selectOption('#select-mu', '0');
    assert.equal(await page.evaluate(() => JSON.parse(document.getElementById('chart-kappa').dataset.options).mu), 0.6);
    link = page.url();
    // Planner exports: one set per μ, each the CLI's bytes for that μ alone.
    await page.click('#exports summary');
    await page.click('#exports button[data-format="ggv-csv"]');
    await page.waitForFunction(() => document.querySelectorAll('#export-files a').length >= 6);
    const ggv = await page.evaluate(async () => {
      const a = [...document.querySelectorAll('#export-files a')].find((x) => x.textContent === 'mu_0.8/ggv.csv');
      return a ? (await fetch(a.href)).text() : null;
    });
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'gggv-mu-'));
    execFileSync(gggv, ['sweep', '--model', 'validation', '--v', '40', '--gz', '9.81', '--ax', '-30:20:24', '--mu', '0.8', '--export', 'ggv-csv', '--out', dir], { stdio: 'ignore' });
    assert.equal(ggv, fs.readFileSync(path.join(dir, 'ggv.csv'), 'utf8'));
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
  const b2 = await browser();
  try {
    const page = await open(b2.ctx, link);
    assert.equal(await page.isChecked('#overlay-mu'), true);
    assert.equal(await page.inputValue('#select-mu'), '0');
    assert.deepEqual(b2.errors, []);
  } finally {
    await b2.close();
  }
});

test('friction overlay on the double-track model: the peak a_y rises with μ (README picture)', async () => {
  const args = ['--model', 'ocd-mf52', '--v', '40', '--gz', '9.81', '--ax', '-16:10:14', '--mu', '0.6:1:3'];
  const b = await browser();
  try {
    const page = await open(b.ctx, `${isolated}/index.html`);
    await page.selectOption('#model', 'ocd-mf52');
    await fillGrid(page, { gz: [9.81, 9.81, 1], v: [40, 40, 1], ax: [-16, 10, 14], mu: [0.6, 1, 3] });
    assert.equal(await runToEnd(page), 'done');
    const csv = await download(page, 'download-csv');
    assert.equal(csv, cliCsv(args));
    const peak = {};
    for (const line of csv.trim().split('\n').slice(1)) {
      const [, mu, , , ay] = line.split(',');
      if (ay !== '') peak[mu] = Math.max(peak[mu] ?? 0, Number(ay));
    }
    assert.ok(peak['0.6'] < peak['0.8'] && peak['0.8'] < peak['1'], JSON.stringify(peak));
    await page.check('#overlay-mu');
    await page.locator('#chart-gg').screenshot({ path: path.join(shots, 'friction-overlay-mf52.png') });
    await page.screenshot({ path: path.join(shots, 'friction-page.png') });
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
});

test('adaptive a_x refinement in the page is the CLI\'s, with threads and without', async () => {
  const cli = cliCsv(['--model', 'validation', '--v', '40', '--gz', '9.81', '--ax', '-30:20:9', '--ax-adaptive', '0.5']);
  const rows = cli.trim().split('\n').length - 1;
  for (const base of [`${isolated}/index.html`, `${plain}/index.html?threads=0`]) {
    const b = await browser();
    try {
      const page = await open(b.ctx, base);
      await fillGrid(page, { gz: [9.81, 9.81, 1], v: [40, 40, 1], ax: [-30, 20, 9] });
      await page.check('[id="f-grid.ax_adaptive_tol_mps2.on"]');
      await page.fill('[id="f-grid.ax_adaptive_tol_mps2"]', '0.5');
      assert.equal(await runToEnd(page), 'done');
      assert.equal(await download(page, 'download-csv'), cli, base);
      const summary = await page.textContent('#summary');
      assert.match(summary, new RegExp(`^${rows} runs \\(${rows - 10} of them adaptive a_x probes\\)`), summary);
      assert.match(await page.textContent('#progress-text'), new RegExp(`${rows} / ${rows} runs \\(10 on the grid, ${rows - 10} adaptive probes in \\d+ rounds\\)`));
      if (base.startsWith(isolated)) await page.locator('#card-gg').screenshot({ path: path.join(shots, 'adaptive.png') });
      assert.deepEqual(b.errors, []);
    } finally {
      await b.close();
    }
  }
});

// ---------------------------------------------------------------- issue 12: the page for engineers

const MF52_FILE = path.join(root, 'crate/data/ocd/OCD_Vehicle_WHEEL_TORQUE__PT1__DOUBLE_TRACK__MF52__DEFAULT.json');
const MASS = 'vehicle_dynamics_double_track.mass_vehicle_kg';
const SMALL_GRID = [['grid.v.min', '30'], ['grid.v.max', '50'], ['grid.v.count', '2'], ['grid.gz.min', '9.81'], ['grid.gz.max', '9.81'], ['grid.gz.count', '1'], ['grid.ax.min', '-9'], ['grid.ax.max', '7'], ['grid.ax.count', '3']];

/** An MF52 parameter file with another vehicle mass, written to a fresh folder. */
function carFile(mass) {
  const params = JSON.parse(fs.readFileSync(MF52_FILE, 'utf8'));
  params[MASS] = mass;
  const file = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'gggv-car-')), `mf52-${mass}kg.json`);
  fs.writeFileSync(file, JSON.stringify(params, null, 2));
  return file;
}

function writeTemp(name, text) {
  const file = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'gggv-file-')), name);
  fs.writeFileSync(file, text);
  return file;
}

/** gggv.csv rows by (v, a_x): a_y,max (NaN where empty). */
function ayByPoint(csv) {
  const [head, ...rows] = csv.trim().split('\n');
  const cols = head.split(',');
  const at = (name) => cols.indexOf(name);
  const out = new Map();
  for (const r of rows) {
    const c = r.split(',');
    out.set(`${Number(c[at('v_mps')])},${Number(c[at('ax_mps2')])}`, { ay: c[at('ay_max_mps2')] === '' ? NaN : Number(c[at('ay_max_mps2')]), status: c[at('status')] });
  }
  return out;
}

async function fillAll(page, fields) {
  for (const [id, v] of fields) await page.fill(`[id="f-${id}"]`, v);
}

test('an own car file runs as `--model FILE.json`, its gggv.json alone reproduces it, and its link opens it in a fresh browser', async () => {
  const file = carFile(850);
  const b = await browser();
  let hash;
  let csv;
  try {
    const page = await open(b.ctx, `${isolated}/index.html`);
    await fillAll(page, SMALL_GRID);
    const sweeps = await page.evaluate(() => Number(document.body.dataset.sweeps));
    await page.setInputFiles('#model-file', file);
    await page.waitForFunction((n) => Number(document.body.dataset.sweeps) > n, sweeps);
    await waitState(page, ['done']);
    assert.equal(await page.textContent('#model-file-error'), '');
    // The editor shows the car's parameters.
    assert.equal(await page.inputValue(`[id="f-${MASS}"]`), '850');
    assert.match(await page.textContent('#model option:checked'), /parameters from a file: mf52-850kg\.json/);
    await page.locator('#editor').screenshot({ path: path.join(shots, 'car-file-editor.png') });
    csv = await download(page, 'download-csv');
    const json = await download(page, 'download-json');
    const config = writeTemp('gggv.json', json);
    assert.equal(csv, cliCsv(['--model', file, '--config', config]));
    assert.equal(csv, cliCsv(['--config', config]), 'the page\'s gggv.json carries the whole car');
    // The link holds the car as its one difference from the built-in MF52 set: short.
    hash = await page.evaluate(() => location.hash);
    assert.match(hash, /^#v7=/);
    assert.ok(hash.length < 400, `${hash.length} characters`);
    // A chart's download is named by its title, the model and the setup.
    const [png] = await Promise.all([page.waitForEvent('download'), page.click('#card-gg .png')]);
    const name = png.suggestedFilename();
    assert.match(name, /^g-g slice.* - car mf52-850kg - v 30…50×2, ax -9…7×3, gz 9\.81 - setup [0-9a-f]{8}\.png$/, name);
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
  const fresh = await browser();
  try {
    const page = await open(fresh.ctx, `${isolated}/index.html${hash}`);
    assert.equal(await page.evaluate(() => document.body.dataset.state), 'done');
    assert.equal(await page.inputValue(`[id="f-${MASS}"]`), '850');
    assert.equal(await download(page, 'download-csv'), csv);
    assert.deepEqual(fresh.errors, []);
  } finally {
    await fresh.close();
  }
});

test('a malformed car file and a SINGLE_TRACK file are refused at the control, and nothing changes or runs', async () => {
  const b = await browser();
  try {
    const page = await open(b.ctx, `${isolated}/index.html`);
    const before = await page.evaluate(() => ({ hash: location.hash, sweeps: document.body.dataset.sweeps, model: document.getElementById('model').value }));
    const cases = [
      [writeTemp('broken.json', '{"vehicle_dynamics_double_track.mass_vehicle_kg": 800,'), /broken\.json.*not a JSON object of OCD parameters/],
      [writeTemp('single.json', JSON.stringify({ 'vehicle_dynamics_single_track.mass_vehicle_kg': 800, 'vehicle_dynamics_single_track.wheelbase_m': 2.9 })), /SINGLE_TRACK models are not supported; use a DOUBLE_TRACK file/],
      [writeTemp('typo.json', fs.readFileSync(MF52_FILE, 'utf8').replace(`"${MASS}"`, '"vehicle_dynamics_double_track.mass_vehicel_kg"')), /mass_vehic/],
    ];
    for (const [file, words] of cases) {
      await page.setInputFiles('#model-file', file);
      await page.waitForFunction(() => document.getElementById('model-file-error').textContent !== '');
      assert.match(await page.textContent('#model-file-error'), words);
      await page.waitForTimeout(300);
      const now = await page.evaluate(() => ({ hash: location.hash, sweeps: document.body.dataset.sweeps, model: document.getElementById('model').value }));
      assert.deepEqual(now, before, file);
      assert.equal(await page.evaluate(() => document.body.dataset.state), 'done');
      await page.evaluate(() => (document.getElementById('model-file-error').textContent = ''));
    }
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
});

test('A/B: pin, change the mass, run: both envelopes, the difference view (the two CLI runs\' numbers) and the link reproduce the comparison', async () => {
  const grid = ['--v', '30:50:2', '--gz', '9.81', '--ax', '-9:7:3'];
  const cliA = ayByPoint(cliCsv(['--model', 'ocd-mf52', ...grid]));
  const cliB = ayByPoint(cliCsv(['--model', 'ocd-mf52', ...grid, '--set', `${MASS}=850`]));
  const b = await browser();
  let hash;
  let shown;
  try {
    const page = await open(b.ctx, `${isolated}/index.html`);
    await page.selectOption('#model', 'ocd-mf52');
    await fillAll(page, SMALL_GRID);
    await page.click('#run');
    await waitState(page, ['running']);
    await waitState(page, ['done']);
    const massA = await page.inputValue(`[id="f-${MASS}"]`);
    await page.click('#compare-pin');
    assert.equal(await page.isEnabled('#compare-clear'), true);
    await page.fill(`[id="f-${MASS}"]`, '850');
    await page.click('#run');
    await waitState(page, ['running']);
    await waitState(page, ['done']);
    assert.equal(await page.isVisible('#card-diff'), true);
    const words = await page.$$eval('#compare-differences li', (ls) => ls.map((l) => l.textContent));
    assert.deepEqual(words, [`mass vehicle: ${massA} → 850 kg`]);
    // The differences drawn are the two CLI runs' differences, at every point feasible in both.
    shown = JSON.parse(await page.getAttribute('#chart-diff', 'data-differences'));
    const expected = [];
    for (const [k, a] of cliA) {
      const bb = cliB.get(k);
      if (Number.isFinite(a.ay) && Number.isFinite(bb.ay)) expected.push([...k.split(',').map(Number), bb.ay - a.ay]);
    }
    expected.sort((p, q) => p[0] - q[0] || p[1] - q[1]);
    assert.ok(expected.length >= 4, `${expected.length} points`);
    assert.equal(shown.length, expected.length);
    shown.forEach((p, i) => {
      assert.deepEqual(p.slice(0, 2), expected[i].slice(0, 2));
      assert.ok(Math.abs(p[2] - expected[i][2]) < 1e-9, `${p} vs ${expected[i]}`);
    });
    // A and B both drawn: the g-g slice's dashed A shows in its options and title.
    assert.match(await page.evaluate(() => window.__gggvMappings.gg.title), /A dashed, B solid/);
    await page.check('#overlay');
    await page.waitForTimeout(300);
    await page.locator('#views').screenshot({ path: path.join(shots, 'compare.png') });
    await page.locator('#card-gg').screenshot({ path: path.join(shots, 'compare-gg.png') });
    await page.locator('#card-diff').screenshot({ path: path.join(shots, 'compare-diff.png') });
    await page.locator('#compare').screenshot({ path: path.join(shots, 'compare-differences.png') });
    // The difference view downloads as SVG, named by its title, the model and the setup.
    const [svg] = await Promise.all([page.waitForEvent('download'), page.click('#card-diff .svg')]);
    assert.match(svg.suggestedFilename(), /^a_y,max\(B\) − a_y,max\(A\) at g̃ = 9\.81 m-s² - ocd-mf52 - v 30…50×2, ax -9…7×3, gz 9\.81 - setup [0-9a-f]{8}\.svg$/, svg.suggestedFilename());
    assert.match(fs.readFileSync(await svg.path(), 'utf8'), /^<svg[^>]*width="900"[\s\S]*Δa_y,max = B − A/);
    hash = await page.evaluate(() => location.hash);
    assert.match(hash, /^#v7=/);
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
  // The link alone reproduces the comparison in a fresh browser: A runs, is pinned, B runs.
  const fresh = await browser();
  try {
    const page = await open(fresh.ctx, `${isolated}/index.html${hash}`);
    await page.waitForFunction(() => document.body.dataset.state === 'done' && Number(document.body.dataset.sweeps) === 2, null, { timeout: 120_000 });
    assert.equal(await page.isEnabled('#compare-clear'), true);
    assert.deepEqual(JSON.parse(await page.getAttribute('#chart-diff', 'data-differences')), shown);
    await page.click('#compare-clear');
    assert.equal(await page.isVisible('#card-diff'), false);
    assert.doesNotMatch(await page.evaluate(() => window.__gggvMappings.gg.title), /A dashed/);
    assert.deepEqual(fresh.errors, []);
  } finally {
    await fresh.close();
  }
});

test('charts that read true: the g-g slice at one scale (a circle is a circle), the 3-D axes named once; first diagram time on a cold load', async () => {
  const b = await browser();
  try {
    // A cold load of the default share link (a fresh profile: nothing cached).
    const page = await b.ctx.newPage();
    await page.goto(`${isolated}/index.html#v1=eyJtb2RlbCI6InZhbGlkYXRpb24iLCJtYW5ldXZlciI6eyJwcm9jZWR1cmUiOiJnZ2d2In19`);
    await waitState(page, ['done']);
    const first = Number(await page.evaluate(() => document.body.dataset.firstDiagramMs));
    assert.ok(first > 0);
    console.log(`# first diagram after a cold load of the default share link: ${first} ms`);
    fs.writeFileSync(path.join(shots, 'first-diagram-ms.txt'), `${first}\n`);
    const m = await page.evaluate(() => window.__gggvMappings.gg);
    const sx = (m.right - m.left) / (m.x[1] - m.x[0]);
    const sy = (m.bottom - m.top) / (m.y[1] - m.y[0]);
    assert.ok(Math.abs(sx / sy - 1) < 0.01, `${sx} vs ${sy} px per m/s²`);
    await page.locator('#card-gg').screenshot({ path: path.join(shots, 'gg-equal-scale.png') });
    await page.locator('#card-3d').screenshot({ path: path.join(shots, '3d-view.png') });
    // The 3-D view's SVG names each axis once and its ticks carry numbers only.
    const [svg] = await Promise.all([page.waitForEvent('download'), page.click('#card-3d .svg')]);
    const text = fs.readFileSync(await svg.path(), 'utf8');
    for (const axis of ['a_y [m/s²]', 'a_x [m/s²]', 'v [m/s]']) assert.equal(text.split(axis).length - 1, 1, axis);
    assert.doesNotMatch(text, />a_y -?\d/);
    assert.match(svg.suggestedFilename(), /^g-g-g-v envelope at g̃ = 10 m-s² - validation - .* - setup [0-9a-f]{8}\.svg$/);
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
});

test('a setup whose link would pass 32 KB says so and offers the setup as a file, which the CLI reads', async () => {
  // An MF52 car with a 4000-row rolling-radius table of arbitrary digits: a link of it cannot
  // be compressed below 32 KB.
  const params = JSON.parse(fs.readFileSync(MF52_FILE, 'utf8'));
  const n = 4000;
  const key = 'vehicle_dynamics_double_track.tire.rolling_radius_m.velocity_scaling.';
  params[`${key}velocity_points_mps`] = Array.from({ length: n }, (_, i) => i * 0.05);
  params[`${key}factors`] = Array.from({ length: n }, (_, i) => 1 + 1e-4 * Math.sin(i * 1.234567));
  const file = writeTemp('long-table.json', JSON.stringify(params));
  const b = await browser();
  try {
    const page = await open(b.ctx, `${isolated}/index.html`);
    await fillAll(page, [['grid.v.min', '30'], ['grid.v.max', '30'], ['grid.v.count', '1'], ['grid.gz.min', '9.81'], ['grid.gz.max', '9.81'], ['grid.gz.count', '1'], ['grid.ax.min', '0'], ['grid.ax.max', '0'], ['grid.ax.count', '1']]);
    const sweeps = await page.evaluate(() => Number(document.body.dataset.sweeps));
    await page.setInputFiles('#model-file', file);
    await page.waitForFunction((k) => Number(document.body.dataset.sweeps) > k, sweeps);
    await waitState(page, ['done']);
    assert.equal(await page.isVisible('#link-too-long'), true);
    assert.ok(Number(await page.getAttribute('#link-too-long', 'data-length')) > 32 * 1024);
    assert.equal(await page.isDisabled('#copy-link'), true);
    assert.equal(await page.evaluate(() => location.hash), '');
    const setup = await download(page, 'download-setup');
    const config = writeTemp('gggv.json', setup);
    assert.equal(cliCsv(['--config', config]), await download(page, 'download-csv'));
    assert.deepEqual(b.errors, []);
  } finally {
    await b.close();
  }
});
