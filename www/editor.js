// The parameter editor: every setting of the setup in labelled groups with units, the default
// beside each changed value, errors shown at the field.

/** Label and unit of every setting, by its key in the setup. */
export const FIELDS = {
  'validation.mass_kg': ['Mass m', 'kg'],
  'validation.lf_m': ['CoG to front axle l_f', 'm'],
  'validation.lr_m': ['CoG to rear axle l_r', 'm'],
  'validation.wheel_radius_m': ['Rolling radius r', 'm'],
  'validation.a_max_mps2': ['Force-circle radius a_max', 'm/s²'],
  'validation.drag_mps2': ['Drag as deceleration d', 'm/s²'],
  'grid.gz': ['Vertical acceleration g̃ (9.81 = flat)', 'm/s²'],
  'grid.v': ['Speed v', 'm/s'],
  'grid.ax': ['Longitudinal acceleration a_x', 'm/s²'],
  'grid.insert_zero_ax': ['Insert a_x = 0 when missing', ''],
  'grid.mu': ['Friction scale μ (several are overlaid)', '–'],
  'grid.mu_axles': ['μ applies to', ''],
  'grid.ax_adaptive_tol_mps2': ['Adaptive a_x refinement, tolerance', 'm/s²'],
  'drive.rear_drive_share': ['Rear share of drive torque (cDiff)', '0–1'],
  'drive.brake_front_share': ['Front share of brake torque (brake balance)', '0–1'],
  'maneuver.procedure': ['Preset', ''],
  'maneuver.dt_s': ['Integration step t_s', 's'],
  'maneuver.wait_pid_s': ['PID starts after', 's'],
  'maneuver.wait_ext_force_s': ['External force starts after', 's'],
  'maneuver.ext_force_ramp_s': ['External force ramp, longest', 's'],
  'maneuver.ext_force_ramp_rate_mps3': ['External force ramp rate (0 = fixed time)', 'm/s³'],
  'maneuver.pid_kp': ['Speed PID k_p', 'N·m per m/s'],
  'maneuver.pid_ki': ['Speed PID k_i', 'N·m per m'],
  'maneuver.pid_kd': ['Speed PID k_d', 'N·m per m/s²'],
  'maneuver.torque_min_nm': ['Torque limit, braking', 'N·m'],
  'maneuver.torque_max_nm': ['Torque limit, drive', 'N·m'],
  'maneuver.pid_feedforward': ['Feedforward of drag and external force', ''],
  'maneuver.settle_v_tol_mps': ['Settled: |v − v_set| below', 'm/s'],
  'maneuver.settle_ax_tol_mps2': ['Settled: |mean a_x| below', 'm/s²'],
  'maneuver.settle_signal': ['Settle test measures a_x from', ''],
  'maneuver.step_test_v_tol_mps': ['Gain test goes on while |v − v_set| below', 'm/s'],
  'maneuver.step_test_ax_tol_mps2': ['Gain test goes on while |mean a_x| below', 'm/s²'],
  'maneuver.mean_window_s': ['Moving-mean window', 's'],
  'maneuver.step_delta_rad': ['Gain-test steering step Δδ', 'rad'],
  'maneuver.step_rise_s': ['Gain-test rise time', 's'],
  'maneuver.step_read_s': ['κ read after', 's'],
  'maneuver.step_steady_ay_rate_mps3': ['κ read once a_y changes slower than', 'm/s³'],
  'maneuver.step_hold_max_s': ['Longest wait for a steady a_y', 's'],
  'maneuver.ramp_from_step': ['Ramp continues from the step angle', ''],
  'maneuver.step_return_s': ['Reference: step test lasts at least', 's'],
  'maneuver.step_return_ay_mps2': ['Reference: straight again below', 'm/s²'],
  'maneuver.target_ay_rate_mps3': ['Target a_y ramp rate', 'm/s³'],
  'maneuver.ramp_start_yaw_err_rate': ['Ramp starts when ė below', 'rad/s²'],
  'maneuver.yaw_err_rate_detect': ['Instability: ė above', 'rad/s²'],
  'maneuver.yaw_err_max': ['Instability: e above', 'rad/s'],
  'maneuver.yaw_err_rate_stable': ['Stable sample: ė below', 'rad/s²'],
  'maneuver.no_increase_s': ['Understeer peak: no rise for', 's'],
  'maneuver.delta_max_rad': ['Steering limit', 'rad'],
  'maneuver.speed_loss_mps': ['Speed lost: |v − v_set| above', 'm/s'],
  'maneuver.t_max_s': ['Time limit per run', 's'],
  'maneuver.diverged_accel_mps2': ['Diverged: |a_x| or |a_y| above', 'm/s²'],
};

const GROUPS = [
  ['validation', 'Vehicle: force-constrained validation model'],
  ['grid', 'Grid'],
  ['drive', 'Torque split'],
  ['maneuver', 'Advanced: manoeuvre'],
];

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
      for (const [key, value] of Object.entries(setup[group])) {
        if (group === 'grid' && key === 'mu_axles' && setup.model === 'validation') continue; // one force circle
        box.append(this.field(`${group}.${key}`, value, defaults[group]?.[key]));
      }
      this.form.append(box);
    }
    this.refreshDefaults();
  }

  field(path, value, def) {
    const [label, unit] = FIELDS[path] ?? [path, ''];
    const row = el('div', { class: 'field', 'data-field': path });
    const id = `f-${path}`;
    row.append(el('label', { for: isRange(value) ? `${id}.min` : id }, label, unit ? el('span', { class: 'unit' }, ` [${unit}]`) : null));
    const inputs = el('div', { class: 'inputs' });
    if (path === 'maneuver.settle_signal') {
      const sel = el('select', { id });
      for (const [v, t] of [['speed', 'the speed (Δv/Δt)'], ['model-ax', 'the model\u2019s a_x output']]) sel.append(el('option', { value: v }, t));
      sel.value = value;
      sel.addEventListener('change', () => this.set(path, sel.value));
      inputs.append(sel);
    } else if (path === 'grid.mu_axles') {
      const sel = el('select', { id });
      for (const [v, t] of [['both', 'all four tires'], ['front', 'the front tires'], ['rear', 'the rear tires']]) sel.append(el('option', { value: v }, t));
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
      const sel = el('select', { id });
      for (const p of ['gggv', 'reference']) sel.append(el('option', { value: p }, p === 'gggv' ? 'gggv (accurate, fast)' : 'reference (paper\u2019s constants)'));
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
      const [group, key] = row.dataset.field.split('.');
      const now = this.setup[group]?.[key];
      const def = this.defaults[group]?.[key];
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
