// The sweep worker: runs the simulation off the main thread, with the rayon thread pool when
// the page is cross-origin isolated. It posts plain numbers; the page draws.
//
// Messages in:  {type: 'init', mode: 'threads'|'single', threads}   {type: 'bench', id, setups}
//               {type: 'sweep', id, setup}   {type: 'cancel', id}   {type: 'single', id, index}
// Messages out: {type: 'ready', mode, threads}   {type: 'started', id, runs, grid}
//               {type: 'batch', id, start, records}   {type: 'done', id, csv, json, computeMs}
//               {type: 'cancelled', id, done}   {type: 'single', id, index, flat, phase, result}
//               {type: 'bench', id, usPerStep: {model: µs}}   {type: 'error', id, message}
//               {type: 'export', id, format, files: [{path, bytes}]}

let wasm = null;
let job = null; // the last finished (or running) SweepJob, kept for single runs
let threads = 1;
const cancelled = new Set();

// Set before the first await, or the first message is lost.
self.onmessage = (event) => {
  const msg = event.data;
  if (msg.type === 'cancel') {
    cancelled.add(msg.id);
    return;
  }
  handle(msg).catch((e) => self.postMessage({ type: 'error', id: msg.id, message: String(e?.message ?? e) }));
};

async function handle(msg) {
  switch (msg.type) {
    case 'init':
      return init(msg);
    case 'sweep':
      return sweep(msg);
    case 'single':
      return single(msg);
    case 'bench':
      return bench(msg);
    case 'export':
      return exportFiles(msg);
    default:
      throw new Error(`unknown message ${msg.type}`);
  }
}

async function init({ mode, threads: n }) {
  const url = mode === 'threads' ? './pkg-mt/gggv_web.js' : './pkg-st/gggv_web.js';
  wasm = await import(url);
  await wasm.default();
  if (mode === 'threads') {
    threads = n;
    await wasm.initThreadPool(n);
  }
  self.postMessage({ type: 'ready', mode, threads: mode === 'threads' ? n : 1 });
}

const tick = () => new Promise((resolve) => setTimeout(resolve, 0));

async function sweep({ id, setup }) {
  if (job) {
    job.free();
    job = null;
  }
  const current = new wasm.SweepJob(setup);
  job = current;
  const runs = current.len;
  self.postMessage({ type: 'started', id, runs, grid: JSON.parse(current.gridJson()) });
  // Batches of about 80 ms keep results streaming and cancel responsive.
  let batch = threads;
  let start = 0;
  let computeMs = 0;
  while (start < runs) {
    await tick(); // lets a 'cancel' message in
    if (cancelled.has(id)) {
      cancelled.delete(id);
      self.postMessage({ type: 'cancelled', id, done: start });
      return;
    }
    const t0 = performance.now();
    const records = current.runBatch(start, batch);
    const ms = performance.now() - t0;
    computeMs += ms;
    self.postMessage({ type: 'batch', id, start, records }, [records.buffer]);
    start += batch;
    const scaled = Math.round((batch * 80) / Math.max(ms, 1));
    batch = Math.max(threads, Math.min(4096, Math.ceil(scaled / threads) * threads));
  }
  self.postMessage({ type: 'done', id, csv: current.csv(), json: current.json(), computeMs });
}

async function single({ id, index }) {
  if (!job) throw new Error('run a sweep first');
  const run = job.runSingle(index);
  const flat = run.flat();
  const phase = run.phase;
  const result = JSON.parse(run.result);
  run.free();
  self.postMessage({ type: 'single', id, index, flat, phase, result }, [flat.buffer, phase.buffer]);
}

// µs per simulated step of one full QSS run (v = 40, g̃ = 9.81, a_x = 0) of each setup, best of
// five, the same measurement as the CLI's `gggv bench`.
async function bench({ id, setups }) {
  const usPerStep = {};
  for (const [name, setup] of Object.entries(setups)) {
    const one = new wasm.SweepJob(setup);
    let best = Infinity;
    for (let k = 0; k < 5; k++) {
      const t0 = performance.now();
      const rec = one.runBatch(0, 1);
      const ms = performance.now() - t0;
      best = Math.min(best, (ms * 1000) / rec[8]);
    }
    one.free();
    usPerStep[name] = best;
  }
  self.postMessage({ type: 'bench', id, usPerStep });
}

async function exportFiles({ id, format }) {
  if (!job || !job.isDone()) throw new Error('run a sweep to the end first');
  try {
    const files = job.exportFiles(format);
    self.postMessage({ type: 'export', id, format, files });
  } catch (e) {
    self.postMessage({ type: 'export', id, format, error: String(e?.message ?? e) });
  }
}
