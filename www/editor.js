// The parameter editor: every setting of the setup in labelled groups with units, the default
// beside each changed value, errors shown at the field.

/** Label, unit, help and options of every setting by its key in the setup, and the groups: the
 *  core's table (`editorFields()` of the wasm API), set once the module is loaded. */
export const FIELDS = {};
const GROUPS = [];

/** Takes the core's table (the JSON of `editorFields()`). */
export function setFields(json) {
  const t = JSON.parse(json);
  Object.assign(FIELDS, t.fields);
  GROUPS.splice(0, GROUPS.length, ...t.groups);
}

const RANGE_PARTS = ['min', 'max', 'count'];

const isRange = (v) => v && typeof v === 'object' && 'min' in v && 'max' in v && 'count' in v;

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
      if (!(group in setup)) continue;
      if (group === 'validation' && setup.model !== 'validation') continue;
      const box = group === 'maneuver' ? el('details', { class: 'group advanced' }, el('summary', {}, title)) : el('fieldset', { class: 'group' }, el('legend', {}, title));
      const add = (prefix, table) => {
        for (const [key, value] of Object.entries(table)) {
          const path = `${prefix}.${key}`;
          if (path === 'grid.mu_axles' && setup.model === 'validation') continue; // one force circle
          // A nested table (maneuver.hold): its settings one by one.
          if (value && typeof value === 'object' && !isRange(value)) add(path, value);
          else box.append(this.field(path, value));
        }
      };
      add(group, setup[group]);
      this.form.append(box);
    }
    this.refreshDefaults();
  }

  field(path, value) {
    const { label, unit, options, help } = FIELDS[path] ?? { label: path, unit: '', options: [], help: '' };
    const row = el('div', { class: 'field', 'data-field': path });
    const id = `f-${path}`;
    // The setting's doc comment (the core's words) as the label's tooltip.
    const labelAttrs = help ? { for: isRange(value) ? `${id}.min` : id, title: help } : { for: isRange(value) ? `${id}.min` : id };
    row.append(el('label', labelAttrs, label, unit ? el('span', { class: 'unit' }, ` [${unit}]`) : null));
    const inputs = el('div', { class: 'inputs' });
    if (path === 'maneuver.procedure') {
      // Another preset replaces every manoeuvre setting (onProcedure).
      const sel = el('select', { id });
      for (const [v, t] of options) sel.append(el('option', { value: v }, t));
      sel.value = value;
      sel.addEventListener('change', () => this.onProcedure(sel.value));
      inputs.append(sel);
    } else if (options.length) {
      const sel = el('select', { id });
      for (const [v, t] of options) sel.append(el('option', { value: v }, t));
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
    const field = this.rowOf(path);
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
    if (notify) this.changed(this.rowOf(path));
  }

  /** The setting a path belongs to: itself, or the range it is a part of (`grid.v.min`). */
  rowOf(path) {
    return FIELDS[path] ? path : path.split('.').slice(0, -1).join('.');
  }

  changed() {
    this.refreshDefaults();
    this.onChange(structuredClone(this.setup), new Map(this.parseErrors));
  }

  /** Shows "default: …" beside every value that differs from the default. */
  refreshDefaults() {
    const at = (o, path) => path.split('.').reduce((x, k) => x?.[k], o);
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
