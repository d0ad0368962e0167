// The sweep worker: runs the simulation off the main thread, with the rayon thread pool when
// the page is cross-origin isolated. It posts plain numbers; the page draws.
//
// Messages in:  {type: 'init', mode: 'threads'|'single', threads}   {type: 'bench', id, models}
//               {type: 'sweep', id, setup}   {type: 'cancel', id}   {type: 'single', id, index}
// Messages out: {type: 'ready', mode, threads}   {type: 'started', id, runs, grid}
//               {type: 'records', id, records (run index first), total, rounds}
//               {type: 'done', id, csv, json, computeMs}
//               {type: 'cancelled', id, done}   {type: 'single', id, index, flat, phase, holds, result, stopSentence}
//               {type: 'bench', id, usPerStep: {model: µs}}   {type: 'error', id, message}
//               {type: 'export', id, format, files: [{path, bytes}]}

let wasm = null;
let job = null; // the last finished (or running) SweepJob, kept for single runs
let threads = 1;
let layout = null; // the record layout (`recordLayout()`: stride and offsets), once the module is loaded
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
  layout = JSON.parse(wasm.recordLayout());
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
  self.postMessage({ type: 'started', id, runs: current.len, grid: JSON.parse(current.gridJson()) });
  const t0 = performance.now();
  // Records posted: the run index, then its record. `total` grows with every adaptive round.
  const post = (records) => {
    if (records.length) self.postMessage({ type: 'records', id, records, total: current.len, rounds: current.rounds }, [records.buffer]);
    return records.length / (layout.stride + 1);
  };
  let done = 0;
  if (threads > 1) {
    // Every run on the pool at once (rayon balances long and short runs, round after
    // round); results are collected every 40 ms.
    current.start();
    for (;;) {
      await new Promise((resolve) => setTimeout(resolve, 40));
      if (cancelled.has(id)) current.cancel();
      const finished = current.isFinished();
      done += post(current.poll());
      if (finished) break;
    }
    if (cancelled.delete(id)) {
      self.postMessage({ type: 'cancelled', id, done });
      return;
    }
    self.postMessage({ type: 'done', id, csv: current.csv(), json: current.json(), computeMs: performance.now() - t0 });
    return;
  }
  // One thread: batches of about 80 ms keep results streaming and cancel responsive.
  let batch = 1;
  let computeMs = 0;
  while (!current.isDone()) {
    await tick(); // lets a 'cancel' message in
    if (cancelled.has(id)) {
      cancelled.delete(id);
      self.postMessage({ type: 'cancelled', id, done });
      return;
    }
    const tb = performance.now();
    const records = current.runBatch(batch);
    const ms = performance.now() - tb;
    computeMs += ms;
    done += post(records);
    batch = Math.max(1, Math.min(4096, Math.round((batch * 80) / Math.max(ms, 1))));
  }
  self.postMessage({ type: 'done', id, csv: current.csv(), json: current.json(), computeMs });
}

async function single({ id, index }) {
  if (!job) throw new Error('run a sweep first');
  const run = job.runSingle(index);
  const flat = run.flat();
  const phase = run.phase;
  const holds = run.holds();
  const result = JSON.parse(run.result);
  const stopSentence = run.stopSentence;
  run.free();
  self.postMessage({ type: 'single', id, index, flat, phase, holds, result, stopSentence }, [flat.buffer, phase.buffer, holds.buffer]);
}

// µs per simulated step of one QSS run of each model, timed in this worker by the core's
// procedure (`usPerStep`: the one `gggv bench` follows).
function bench({ id, models }) {
  const usPerStep = {};
  for (const name of models) usPerStep[name] = wasm.usPerStep(name);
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
