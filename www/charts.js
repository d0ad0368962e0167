// Chart glue: the canvas pixel under the mouse (the core finds the run there) and each
// chart's PNG and SVG downloads. The explanations of a run's phases and of the held-steering
// tests are the core's (`phaseWords()`).

/** The canvas pixel under a mouse event (the canvas may be drawn scaled): what the core's
 *  `pickGg` and `pickKappa` take. */
export function canvasPixel(canvas, event) {
  const r = canvas.getBoundingClientRect();
  return [((event.clientX - r.left) * canvas.width) / r.width, ((event.clientY - r.top) * canvas.height) / r.height];
}

function download(href, name) {
  const a = document.createElement('a');
  a.href = href;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
}

/** Wires the PNG and SVG buttons of a chart card. `name()` gives the file name without its
 *  extension, `svg()` the SVG text. */
export function wireDownloads(card, canvas, name, svg) {
  card.querySelector('.png')?.addEventListener('click', () => download(canvas.toDataURL('image/png'), `${name()}.png`));
  card.querySelector('.svg')?.addEventListener('click', () => {
    const url = URL.createObjectURL(new Blob([svg()], { type: 'image/svg+xml' }));
    download(url, `${name()}.svg`);
    setTimeout(() => URL.revokeObjectURL(url), 10_000);
  });
}

