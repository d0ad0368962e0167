// Chart glue and the page's help texts: the canvas pixel under the mouse (the core finds the
// run there), each chart's PNG and SVG downloads, and the plain explanations of a run's
// phases and of the held-steering tests.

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

/** Plain explanations of the phases of one run, for teaching, by phase name (the names of
 *  `phaseNames()`, the Rust `Phase` enum's; a wasm test checks each key is one): [title, text]. */
export const PHASES = {
  settle: ['Settle', 'The external forces F_x,ext = −m·a_x and F_z,ext = −m·(g̃ − 9.81) ramp in while the speed PID holds v. The tires now carry the loads of the target accelerations, but the car does not speed up or slow down. Should braked wheels lock or driven wheels spin, the target is beyond the tires\' braking or traction limit and the run stops.'],
  settle_check: ['Settle check', 'The car did not settle in time. The speed PID\'s torque is held fixed for a while to tell the car from the driver: if the car keeps oscillating with its inputs fixed, it cannot hold this a_x at this speed (a braking or traction limit); if the oscillation dies out, the controller drove it, and the settle starts again with gentler gains.'],
  step_test: ['Gain test', 'On the settled car a small steering step Δδ is applied and held (by gggv\'s procedure until the lateral response is steady). The lateral acceleration it produces gives the gain κ = Δa_y/Δδ, which sets the ramp rate δ̇ = (target rate of a_y)/κ, 1 m/s³ by default: slow enough to stay quasi-steady.'],
  step_return: ['Return (reference)', 'The reference procedure steers back to straight and waits for a_y to decay before ramping.'],
  wait_ramp: ['Wait', 'κ is known; the ramp starts on the next settled, calm sample.'],
  ramp: ['Ramp', 'The steering rises at δ̇, so a_y rises at about the target rate. The ramp ends at the understeer peak (a_y has stopped rising), at open-loop instability (the yaw rate departs from a_y·cosβ/v, or that error grows fast) or at the steering limit. States are saved on the way for the stability search.'],
  stopped: ['Stop', 'The run ends. At a clean understeer peak (the car steady there) the ramp\'s a_y peak is the limit, corrected for side slip. Any other end of the ramp (an instability, the steering limit, a peak the car was not steady at) is decided by the held-steering tests of the stability search below; the reference procedure, which has none, scores the ramp itself. A run stopped before the ramp has no limit.'],
};

/** Why the ramp alone overshoots, and what the held-steering tests do (shown with them). */
export const HOLD_NOTE = 'Why the ramp alone is not enough: where the limit is oversteer, the steady states end in a fold. ' +
  'Just above the largest stable steering angle the car does not spin at once; it drifts for tens of seconds with a_y still ' +
  'climbing and small yaw-error signals, so any ramp, at any rate, runs past the fold and counts the a_y of a beginning spin. ' +
  'The stability search therefore holds the steering fixed at chosen angles, each reached slowly from a state on the branch ' +
  '(the end of the steady hold just below, or a state saved during the ramp), and watches whether a_y·cosβ, β and the yaw ' +
  'rate settle (steady) or run away (leaving). The limit is the largest a_y the car holds: the fold of the steady holds just ' +
  'below the smallest angle the car left, the top of the cubic δ(a_y) through four of them (with three, the fit ' +
  'a_f − c·√(δ_f − δ)), where it lies close above the best steady hold; otherwise that hold itself.';
