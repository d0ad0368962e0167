// Benchmark of the page in headless Chromium (not a test; run after www/build):
//   node www/bench.mjs [setup-link-fragment]
// Prints wasm µs per step of each model next to the native `gggv bench`, and the compute time
// measured inside the worker for one sweep with 1 and with 2 threads.
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { createRequire } from 'node:module';

const www = path.dirname(fileURLToPath(import.meta.url));
const root = path.dirname(www);
const { chromium } = createRequire(path.join(www, 'package.json'))('playwright-core');
const gggv = path.join(process.env.CARGO_TARGET_DIR ?? path.join(root, 'target'), 'release/gggv');

const server = spawn('python3', [path.join(www, 'serve.py'), '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
const base = await new Promise((resolve) => server.stdout.on('data', (d) => {
  const m = /at (http:\/\/[^ ]+)\/index\.html/.exec(String(d));
  if (m) resolve(m[1]);
}));
const ctx = await chromium.launchPersistentContext(fs.mkdtempSync(path.join(os.tmpdir(), 'gggv-bench-')), {
  executablePath: '/usr/bin/chromium',
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
try {
  const native = JSON.parse(execFileSync(gggv, ['bench', '--json'], { encoding: 'utf8' }));
  const page = await ctx.newPage();
  await page.goto(`${base}/index.html?threads=1`);
  await page.waitForFunction(() => document.body.dataset.state === 'done');
  const models = Object.keys(native.us_per_step);
  const wasm = await page.evaluate((m) => window.gggvBench(m), models);
  console.log('µs per step (full QSS run, v = 40 m/s, a_x = 0), one run of each in this process:');
  for (const m of models) {
    const ratio = native.us_per_step[m] / wasm[m];
    console.log(`  ${m.padEnd(24)} native ${native.us_per_step[m].toFixed(4)}  wasm ${wasm[m].toFixed(4)}  native/wasm = ${ratio.toFixed(2)} (target >= 0.7)`);
  }
  const fragment = process.argv[2];
  if (fragment) {
    const times = {};
    for (const threads of [1, 2]) {
      const p = await ctx.newPage();
      await p.goto(`${base}/index.html?threads=${threads}#${fragment}`);
      await p.waitForFunction(() => document.body.dataset.state === 'done', null, { timeout: 600_000 });
      times[threads] = Number(await p.evaluate(() => document.getElementById('summary').dataset.computeMs));
      await p.close();
    }
    console.log(`sweep compute time in the worker: 1 thread ${(times[1] / 1000).toFixed(2)} s, 2 threads ${(times[2] / 1000).toFixed(2)} s, speed-up ${(times[1] / times[2]).toFixed(2)}x (target >= 1.7)`);
  }
} finally {
  await ctx.close();
  server.kill();
}
