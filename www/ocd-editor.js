// The double-track (Open Car Dynamics) parameter editor: every parameter by its OCD key, in
// labelled groups, tire parameters once for all four wheels, lookup tables as editable rows
// with a preview plot. Edits become `setup.ocd.set[key] = value`.

const TIRE = '.tire_model.front_left.';
const ALL_WHEELS = '.tire_model.*.';

/** Lookup tables: [title, breakpoint key, value key, x label, y label]. */
const TABLES = [
  ['Aero: lift change Δc_l over speed', 'vehicle_dynamics_double_track.aerodynamics.c_l_velocity_scaling.vel_mps', 'vehicle_dynamics_double_track.aerodynamics.c_l_velocity_scaling.delta_c_l', 'v [m/s]', 'Δc_l [–]'],
  ['Aero: aero-centre shift over pitch', 'vehicle_dynamics_double_track.aerodynamics.pitch_aero_center_translation.pitch_rad', 'vehicle_dynamics_double_track.aerodynamics.pitch_aero_center_translation.aero_center_translation_m', 'pitch θ [rad]', 'shift [m]'],
  ['Tire: rolling-radius factor over speed', 'vehicle_dynamics_double_track.tire.rolling_radius_m.velocity_scaling.velocity_points_mps', 'vehicle_dynamics_double_track.tire.rolling_radius_m.velocity_scaling.factors', 'v [m/s]', 'factor [–]'],
];
const TABLE_KEYS = new Set(TABLES.flatMap((t) => [t[1], t[2]]));

/** Groups by key prefix, in display order. */
const GROUPS = [
  ['Vehicle: mass, inertia, geometry', (k) => /\.(mass_|moment_of_inertia|cog\.|wheelbase|track_width)/.test(k)],
  ['Aerodynamics', (k) => k.includes('.aerodynamics.')],
  ['Suspension', (k) => k.includes('.suspension.')],
  ['Tires (all four wheels)', (k) => k.includes('.tire.') || k.includes(TIRE)],
  ['Drivetrain and steering actuator', (k) => k.startsWith('drivetrain.') || k.startsWith('steering_actuator.')],
];

/** How an OCD key reads, `{label, unit, wheel}`: the core's `ocdWords` (set by the page once
 *  the wasm module is loaded), so the page keeps no table of units. */
let words = () => ({ label: '', unit: '', wheel: null });
export function setWords(fn) {
  words = fn;
}
const unit = (key) => words(key).unit;
const label = (key) => words(key).label;

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) if (c != null) e.append(c);
  return e;
}

/** The key under which an edit is stored: tire keys apply to all four wheels. */
const storeKey = (key) => key.replace(TIRE, ALL_WHEELS);

export class OcdEditor {
  /** `onChange(set, parseErrors)` gets the new `ocd.set` and the unparsable fields. */
  constructor(container, { onChange }) {
    this.container = container;
    this.onChange = onChange;
    this.parseErrors = new Map();
  }

  /** `values`: the resolved parameters; `base`: the defaults (or a car file's own values,
   *  `baseName` 'file'); `set`: the overrides. */
  render(values, base, set, baseName = 'default') {
    this.values = values;
    this.base = base;
    this.baseName = baseName;
    this.set = structuredClone(set);
    this.parseErrors.clear();
    this.container.replaceChildren();
    const keys = Object.keys(values).filter((k) => !k.startsWith('initial_state.') && k !== 'integration_step_size_s' && !TABLE_KEYS.has(k) && (!k.includes('.tire_model.') || k.includes(TIRE)));
    for (const [title, test] of GROUPS) {
      const box = el('details', { class: 'group ocd' }, el('summary', {}, title));
      if (title.startsWith('Vehicle')) box.open = true;
      for (const k of keys.filter(test)) box.append(this.field(k));
      if (title === 'Aerodynamics' || title.startsWith('Tires')) {
        for (const t of TABLES.filter((t) => (title === 'Aerodynamics') === t[1].includes('.aerodynamics.'))) box.append(this.table(t));
      }
      this.container.append(box);
    }
    this.refreshDefaults();
  }

  field(key) {
    const row = el('div', { class: 'field', 'data-field': storeKey(key), 'data-key': key });
    const u = unit(key);
    row.append(el('label', { for: `f-${key}` }, label(key), u ? el('span', { class: 'unit' }, ` [${u}]`) : null));
    const input = el('input', { id: `f-${key}`, type: 'text', inputmode: 'decimal', value: String(this.values[key]) });
    input.addEventListener('input', () => {
      const x = Number(input.value.trim());
      if (input.value.trim() === '' || !Number.isFinite(x)) {
        this.parseErrors.set(storeKey(key), `'${input.value}' is not a number`);
      } else {
        this.parseErrors.delete(storeKey(key));
        if (x === this.base[key]) delete this.set[storeKey(key)];
        else this.set[storeKey(key)] = x;
      }
      this.changed();
    });
    row.append(el('div', { class: 'inputs' }, input), el('div', { class: 'default' }), el('div', { class: 'error', role: 'alert' }));
    return row;
  }

  /** A lookup table as rows of (breakpoint, value) with a preview plot. */
  table([title, xKey, yKey, xLabel, yLabel]) {
    const box = el('div', { class: 'table-editor', 'data-field': xKey });
    const rows = el('tbody');
    const canvas = el('canvas', { width: 300, height: 120, class: 'preview' });
    const err = el('div', { class: 'error', role: 'alert' });
    box.dataset.fields = `${xKey} ${yKey}`;
    const read = () => [...rows.querySelectorAll('tr')].map((tr) => [...tr.querySelectorAll('input')].map((i) => Number(i.value.trim())));
    const commit = () => {
      const pts = read();
      const bad = pts.some((p) => p.some((v) => !Number.isFinite(v)));
      if (bad) {
        this.parseErrors.set(xKey, 'every cell must be a number');
      } else {
        this.parseErrors.delete(xKey);
        const xs = pts.map((p) => p[0]);
        const ys = pts.map((p) => p[1]);
        for (const [k, v] of [[xKey, xs], [yKey, ys]]) {
          if (JSON.stringify(v) === JSON.stringify(this.base[k])) delete this.set[k];
          else this.set[k] = v;
        }
        preview(canvas, xs, ys);
      }
      this.changed();
    };
    const addRow = (x, y) => {
      const tr = el('tr');
      for (const v of [x, y]) {
        const input = el('input', { type: 'text', inputmode: 'decimal', value: String(v) });
        input.addEventListener('input', commit);
        tr.append(el('td', {}, input));
      }
      const del = el('button', { type: 'button', title: 'remove this row' }, '×');
      del.addEventListener('click', () => {
        tr.remove();
        commit();
      });
      tr.append(el('td', {}, del));
      rows.append(tr);
    };
    const xs = this.values[xKey];
    const ys = this.values[yKey];
    xs.forEach((x, i) => addRow(x, ys[i]));
    const add = el('button', { type: 'button' }, '+ row');
    add.addEventListener('click', () => {
      const pts = read();
      const last = pts.at(-1) ?? [0, 0];
      addRow(last[0] + 1, last[1]);
      commit();
    });
    box.append(
      el('div', { class: 'table-title' }, title),
      el('table', {}, el('thead', {}, el('tr', {}, el('th', {}, xLabel), el('th', {}, yLabel), el('th'))), rows),
      add,
      canvas,
      el('div', { class: 'default' }),
      err,
    );
    requestAnimationFrame(() => preview(canvas, xs, ys));
    return box;
  }

  changed() {
    this.refreshDefaults();
    this.onChange(structuredClone(this.set), new Map(this.parseErrors));
  }

  refreshDefaults() {
    for (const row of this.container.querySelectorAll('.field')) {
      const key = row.dataset.key;
      const changed = storeKey(key) in this.set;
      row.classList.toggle('changed', changed);
      row.querySelector('.default').textContent = changed ? `${this.baseName}: ${this.base[key]}` : '';
    }
    for (const box of this.container.querySelectorAll('.table-editor')) {
      const [xKey, yKey] = box.dataset.fields.split(' ');
      const changed = xKey in this.set || yKey in this.set;
      box.classList.toggle('changed', changed);
      box.querySelector('.default').textContent = changed ? `${this.baseName}: ${JSON.stringify(this.base[xKey])} → ${JSON.stringify(this.base[yKey])}` : '';
    }
  }

  /** Marks the fields named in `errors` (by OCD key, as the core names them). */
  showErrors(errors) {
    for (const row of this.container.querySelectorAll('.field')) {
      const msg = errors.get(row.dataset.field) ?? errors.get(row.dataset.key) ?? '';
      row.classList.toggle('invalid', msg !== '');
      row.querySelector('.error').textContent = msg;
    }
    for (const box of this.container.querySelectorAll('.table-editor')) {
      const [xKey, yKey] = box.dataset.fields.split(' ');
      const msg = errors.get(xKey) ?? errors.get(yKey) ?? '';
      box.classList.toggle('invalid', msg !== '');
      box.querySelector('.error').textContent = msg;
    }
  }
}

/** A small line plot of a lookup table. */
function preview(canvas, xs, ys) {
  const g = canvas.getContext('2d');
  const w = canvas.width;
  const h = canvas.height;
  g.clearRect(0, 0, w, h);
  g.strokeStyle = '#c8ced8';
  g.strokeRect(0.5, 0.5, w - 1, h - 1);
  if (xs.length < 2) return;
  const pad = 18;
  const [x0, x1] = [Math.min(...xs), Math.max(...xs)];
  let [y0, y1] = [Math.min(...ys), Math.max(...ys)];
  if (y1 - y0 < 1e-12) [y0, y1] = [y0 - 1, y1 + 1];
  const px = (x) => pad + ((x - x0) / (x1 - x0 || 1)) * (w - 2 * pad);
  const py = (y) => h - pad - ((y - y0) / (y1 - y0)) * (h - 2 * pad);
  g.fillStyle = '#5d6878';
  g.font = '10px sans-serif';
  g.fillText(`${y1.toPrecision(3)}`, 2, 10);
  g.fillText(`${y0.toPrecision(3)}`, 2, h - 4);
  g.fillText(`${x0.toPrecision(3)} … ${x1.toPrecision(3)}`, w / 2 - 30, h - 4);
  g.strokeStyle = '#0072b2';
  g.lineWidth = 2;
  g.beginPath();
  xs.forEach((x, i) => (i ? g.lineTo(px(x), py(ys[i])) : g.moveTo(px(x), py(ys[i]))));
  g.stroke();
  g.fillStyle = '#0072b2';
  xs.forEach((x, i) => g.fillRect(px(x) - 2, py(ys[i]) - 2, 4, 4));
}
