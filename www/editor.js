// The parameter editor: every setting of the setup in labelled groups with units, the default
// beside each changed value, errors shown at the field.

/**
 * Label and unit of every setting, by its key in the setup (`validation.mass_kg`,
 * `maneuver.hold.max_s`), and the choices of the settings that are one: the core's table
 * (`settingFields()` of the wasm API), filled by `loadFields` once the module is loaded.
 */
export const FIELDS = {};
const OPTIONS = {};
const GROUPS = new Map();

/** Takes the core's table of settings (the JSON of `settingFields()`). */
export function loadFields(json) {
  const { groups, fields } = JSON.parse(json);
  for (const g of groups) GROUPS.set(g.key, g.title);
  for (const f of fields) {
    FIELDS[f.key] = [f.label, f.unit];
    if (f.options.length) OPTIONS[f.key] = f.options;
  }
}

/** The value at a dotted path of `o` (undefined where there is none). */
const at = (o, path) => path.split('.').reduce((x, k) => x?.[k], o);

const RANGE_PARTS = ['min', 'max', 'count'];

const isRange = (v) => v && typeof v === 'object' && 'min' in v && 'max' in v && 'count' in v;
const isTable = (v) => v && typeof v === 'object' && !Array.isArray(v) && !isRange(v);

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k in e && typeof v !== 'string') e[k] = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) if (c != null) e.append(c);
  return e;
}

const fmt = (x) => (typeof x === 'number' ? String(x) : String(x));

/**
 * Renders the editor for `setup` into `form`. `onChange(setup, parseErrors)` is called after
 * every edit with the setup as far as it parses and the fields whose text is not a value.
 */
export class Editor {
  constructor(form, { onChange, onProcedure }) {
    this.form = form;
    this.onChange = onChange;
    this.onProcedure = onProcedure;
    this.parseErrors = new Map();
  }

  render(setup, defaults) {
    this.setup = structuredClone(setup);
    this.defaults = defaults;
    this.parseErrors.clear();
    this.form.replaceChildren();
    for (const [group, title] of GROUPS) {
      if (group.includes('.') || !(group in setup)) continue; // nested tables go inside theirs
      if (group === 'validation' && setup.model !== 'validation') continue;
      const box = group === 'maneuver' ? el('details', { class: 'group advanced' }, el('summary', {}, title)) : el('fieldset', { class: 'group' }, el('legend', {}, title));
      this.fill(box, group, setup[group], defaults[group], setup.model);
      this.form.append(box);
    }
    this.refreshDefaults();
  }

  /** Adds a row per setting of the table `values` at `prefix` to `box`; a nested table as a box of its own. */
  fill(box, prefix, values, defaults, model) {
    for (const [key, value] of Object.entries(values)) {
      const path = `${prefix}.${key}`;
      if (path === 'grid.mu_axles' && model === 'validation') continue; // one force circle
      if (isTable(value)) {
        const inner = el('fieldset', { class: 'group nested' }, el('legend', {}, GROUPS.get(path) ?? path));
        this.fill(inner, path, value, defaults?.[key], model);
        box.append(inner);
      } else {
        box.append(this.field(path, value, defaults?.[key]));
      }
    }
  }

  field(path, value, def) {
    const [label, unit] = FIELDS[path] ?? [path, ''];
    const row = el('div', { class: 'field', 'data-field': path });
    const id = `f-${path}`;
    row.append(el('label', { for: isRange(value) ? `${id}.min` : id }, label, unit ? el('span', { class: 'unit' }, ` [${unit}]`) : null));
    const inputs = el('div', { class: 'inputs' });
    if (OPTIONS[path] && path !== 'maneuver.procedure') {
      const sel = el('select', { id });
      for (const o of OPTIONS[path]) sel.append(el('option', { value: o.value }, o.label));
      sel.value = value;
      sel.addEventListener('change', () => this.set(path, sel.value));
      inputs.append(sel);
    } else if (path === 'grid.ax_adaptive_tol_mps2') {
      // A switch and its tolerance: off is 0 (the a_x values as given).
      const box = el('input', { id: `${id}.on`, type: 'checkbox', 'aria-label': 'refine a_x adaptively' });
      const input = el('input', { id, type: 'text', inputmode: 'decimal', value: fmt(value > 0 ? value : 0.5), 'aria-label': `${label}` });
      box.checked = value > 0;
      input.disabled = !box.checked;
      const apply = () => {
        input.disabled = !box.checked;
        if (box.checked) this.setNumber(path, input, false);
        else {
          this.parseErrors.delete(path);
          this.set(path, 0);
        }
      };
      box.addEventListener('change', apply);
      input.addEventListener('input', apply);
      inputs.append(el('label', { class: 'switch' }, box, ' refine'), input);
    } else if (path === 'maneuver.procedure') {
      // A preset: choosing one resets the manoeuvre settings to its values.
      const sel = el('select', { id });
      for (const o of OPTIONS[path] ?? []) sel.append(el('option', { value: o.value }, o.label));
      sel.value = value;
      sel.addEventListener('change', () => this.onProcedure(sel.value));
      inputs.append(sel);
    } else if (typeof value === 'boolean') {
      const box = el('input', { id, type: 'checkbox' });
      box.checked = value;
      box.addEventListener('change', () => this.set(path, box.checked));
      inputs.append(box);
    } else if (isRange(value)) {
      for (const part of RANGE_PARTS) {
        const input = el('input', { id: `${id}.${part}`, type: 'text', inputmode: 'decimal', class: `range-${part}`, title: part, value: fmt(value[part]), 'aria-label': `${label} ${part}` });
        input.addEventListener('input', () => this.setNumber(`${path}.${part}`, input, part === 'count'));
        inputs.append(input);
      }
    } else {
      const input = el('input', { id, type: 'text', inputmode: 'decimal', value: fmt(value) });
      input.addEventListener('input', () => this.setNumber(path, input, false));
      inputs.append(input);
    }
    row.append(inputs, el('div', { class: 'default' }), el('div', { class: 'error', role: 'alert' }));
    return row;
  }

  setNumber(path, input, integer) {
    const text = input.value.trim();
    const x = Number(text);
    const ok = text !== '' && Number.isFinite(x) && (!integer || (Number.isInteger(x) && x >= 0));
    const field = path.split('.').slice(0, 2).join('.');
    if (!ok) {
      this.parseErrors.set(path, integer ? `'${text}' is not a whole number` : `'${text}' is not a number`);
    } else {
      this.parseErrors.delete(path);
      this.set(path, x, false);
    }
    this.changed(field);
  }

  set(path, value, notify = true) {
    const keys = path.split('.');
    let o = this.setup;
    for (const k of keys.slice(0, -1)) o = o[k];
    o[keys.at(-1)] = value;
    if (notify) this.changed(keys.slice(0, 2).join('.'));
  }

  changed() {
    this.refreshDefaults();
    this.onChange(structuredClone(this.setup), new Map(this.parseErrors));
  }

  /** Shows "default: …" beside every value that differs from the default. */
  refreshDefaults() {
    for (const row of this.form.querySelectorAll('.field')) {
      const now = at(this.setup, row.dataset.field);
      const def = at(this.defaults, row.dataset.field);
      const same = JSON.stringify(now) === JSON.stringify(def);
      row.classList.toggle('changed', !same);
      const text = same || def === undefined ? '' : `default: ${isRange(def) ? `${def.min} : ${def.max} : ${def.count}` : def}`;
      row.querySelector('.default').textContent = text;
    }
  }

  /** Marks `field` (a setup key such as `validation.mass_kg` or `grid.v`) with `message`. */
  showErrors(errors) {
    for (const row of this.form.querySelectorAll('.field')) {
      const msg = errors.get(row.dataset.field) ?? '';
      row.classList.toggle('invalid', msg !== '');
      row.querySelector('.error').textContent = msg;
    }
  }
}
