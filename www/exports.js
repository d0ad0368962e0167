// Planner exports: the files `gggv sweep --export` writes, made by the worker from the
// finished sweep (`exportFiles`) and listed as downloads.

import { $, app } from './state.js';
import { post } from './worker-client.js';

/** The worker's files of one format (or why it cannot make them). */
export function showExport(m) {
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

export function wireExports() {
  for (const b of document.querySelectorAll('#exports button[data-format]')) {
    b.addEventListener('click', () => post({ type: 'export', id: app.sweepId, format: b.dataset.format }));
  }
}
