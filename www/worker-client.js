// The sweep worker seen from the page: started in the mode the page can run (a rayon pool in
// web workers when the page is cross-origin isolated, one thread otherwise), its messages
// handed to the page's handlers, requests posted to it. See sweep-worker.js for the messages.

let worker = null;
let benchResolve = null;

/** The mode to ask the worker for: threads (as many as cores, or `?threads=N`), or one
 *  thread with the reason. */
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

/** Messages answering a request rather than belonging to a sweep: never dropped. */
const ANSWERS = ['single', 'bench', 'export'];

/** Starts the worker. `handlers` take its messages by type; `currentSweep()` is the id of the
 *  sweep the page shows (messages of an older, cancelled one are dropped). Resolves with
 *  `{mode, threads, why}` once the worker is ready. */
export function startWorker(handlers, currentSweep) {
  const { mode, threads, why } = chooseMode();
  return new Promise((resolve, reject) => {
    const w = new Worker(new URL('./sweep-worker.js', import.meta.url), { type: 'module' });
    w.onerror = (e) => reject(new Error(`the sweep worker failed to start: ${e.message ?? e}`));
    w.onmessage = (e) => {
      if (e.data.type === 'ready') {
        w.onmessage = (e) => {
          const m = e.data;
          if (m.id !== undefined && m.id !== currentSweep() && !ANSWERS.includes(m.type)) return;
          if (m.type === 'bench') benchResolve?.(m.usPerStep);
          else handlers[m.type]?.(m);
        };
        worker = w;
        resolve({ mode: e.data.mode, threads: e.data.threads, why });
      } else if (e.data.type === 'error') {
        reject(new Error(e.data.message));
      }
    };
    w.postMessage({ type: 'init', mode, threads });
  });
}

/** Posts a request to the worker. */
export function post(message) {
  worker.postMessage(message);
}

/** µs per step of one QSS run of each model, timed in the worker (the wasm API's
 *  `usPerStep`, the CLI's `gggv bench` procedure). */
export function bench(models) {
  return new Promise((resolve) => {
    benchResolve = resolve;
    post({ type: 'bench', models });
  });
}
