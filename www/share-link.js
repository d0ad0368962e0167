// The share link: location.hash is always the link of the current setup, the view and a
// pinned setup A (the core's `encodeShareLink`). A link longer than 32 KB is not put in the
// address; the page says so and offers the setup as a file instead.

import * as W from './pkg-st/gggv_web.js';
import { $, app, message } from './state.js';

/** The most characters a share link may have before the page offers a file instead. */
const MAX_LINK = 32 * 1024;

export function updateHash() {
  try {
    const fragment = W.encodeShareLink(JSON.stringify(app.setup), JSON.stringify(app.view), app.pinned ? JSON.stringify(app.pinned.setup) : '');
    const tooLong = fragment.length + 1 > MAX_LINK;
    const note = $('link-too-long');
    note.hidden = !tooLong;
    $('copy-link').disabled = tooLong;
    if (tooLong) {
      const a = $('download-setup');
      if (a.href.startsWith('blob:')) URL.revokeObjectURL(a.href);
      a.href = URL.createObjectURL(new Blob([JSON.stringify({ setup: app.setup }, null, 1)], { type: 'application/json' }));
      note.dataset.length = String(fragment.length + 1);
      history.replaceState(null, '', location.pathname + location.search);
    } else {
      history.replaceState(null, '', `#${fragment}`);
    }
  } catch (e) {
    message(`cannot make a share link: ${e.message}`);
  }
}

/** The setup to start with: the link's (its view taken into `app.view`; for a comparison
 *  link setup A, with B kept in `app.pendingB` to run once A is pinned), or `fallback` when
 *  there is no link or it cannot be read (the banner says why). */
export function setupFromLink(fallback) {
  if (location.hash.length <= 1) return fallback;
  try {
    const shared = JSON.parse(W.decodeShareLink(location.hash));
    app.view = shared.view;
    if (!shared.compare) return shared.setup;
    app.pendingB = { setup: shared.setup };
    return shared.compare;
  } catch (e) {
    message(`This link could not be opened: ${e.message}. Showing the defaults instead.`, 'error', 'link');
    return fallback;
  }
}

/** Wires #copy-link: the address is the link. */
export function wireCopyLink() {
  $('copy-link').addEventListener('click', async () => {
    try {
      await navigator.clipboard.writeText(location.href);
      message('Link copied: it opens this exact setup.', 'info');
    } catch {
      message(`Copy this link: ${location.href}`, 'info');
    }
  });
}
