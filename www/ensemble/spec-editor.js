// The ensemble spec editor: a form for the spec of `aeroprop ensemble` (base, sweep axes or
// Monte Carlo dispersions, fields picked from the scenario schema) and the spec's JSON beside
// it, which can be edited and applied. The form is the source of the spec; JSON applied is
// checked by the core first (the caller's `check`) and then fills the form, so that what runs
// is always what the form shows. The spec's field names are the core's (spec.rs): version,
// base, sweep [{path, from, to, steps}], monte_carlo {runs, seed, dispersions [{path, normal
// {mean, sd} | uniform {low, high} | log_normal {median, sigma}}]}.
import { fieldLabel, numericFields } from './fields.js';
import { getPath, replaceChildren } from '../helpers.js';

/** The base select's value for the scenario in the main editor, and for a spec's own base. */
export const MAIN_BASE = '';
const SPEC_BASE = '(spec)';

/** Each distribution's two parameters, as the spec names them, and the form's defaults. */
const DISTRIBUTIONS = {
  normal: { params: ['mean', 'sd'], label: 'normal (mean, sd)' },
  uniform: { params: ['low', 'high'], label: 'uniform (low, high)' },
  log_normal: { params: ['median', 'sigma'], label: 'log-normal (median, sigma)' },
};
const MAX_AXES = 2;
/** The fields the form starts with, the first the base has: a disturbance, a fuel step, phi1. */
const DEFAULT_PATHS = ['elevator_disturbances[0].delta_deg', 'fuel_steps[0].delta_phi', 'initial.phi1'];

export class EnsembleSpecEditor {
  /**
   * `root` holds the form (ids below); `mainScenario()` is the main editor's scenario (an
   * object, or null while it is invalid); `presets` {name: JSON text}; `onChange(specText)`
   * follows each edit.
   */
  constructor(root, { mainScenario, presets, onChange }) {
    this.root = root;
    this.mainScenario = mainScenario;
    this.presets = presets;
    this.onChange = onChange;
    this.schema = null;
    this.specBase = null; // the base scenario object of a spec applied from JSON or a link
    this.state = {
      base: MAIN_BASE, kind: 'sweep',
      axes: [{ path: DEFAULT_PATHS[0], from: -1, to: 1, steps: 9 }],
      runs: 200, seed: 1,
      dispersions: [{ path: 'initial.phi1', distribution: 'normal', a: 0.56, b: 0.02 }],
      // Until the user edits the form, its axis and dispersion follow the base shown (a base
      // without a disturbance is swept in another field rather than refused at Run).
      defaults: true,
    };
    this.$ = (id) => root.querySelector(`#${id}`);
    this.wire();
  }

  useSchema(schema) {
    this.schema = schema;
    const names = Object.keys(this.presets);
    replaceChildren(this.$('ens-base'), [new Option('the scenario in the editor', MAIN_BASE), ...names.map((n) => new Option(`preset ${n}`, n))]);
    this.render();
  }

  /** The spec as the core reads it (an object); null while the main scenario is invalid. */
  spec() {
    const { state } = this;
    const base = this.baseValue();
    if (!base) return null;
    const spec = { version: 1, base };
    if (state.kind === 'sweep') {
      spec.sweep = state.axes.map(({ path, from, to, steps }) => ({ path, from, to, steps }));
    } else {
      spec.monte_carlo = {
        runs: state.runs, seed: state.seed,
        dispersions: state.dispersions.map(({ path, distribution, a, b }) => {
          const [p, q] = DISTRIBUTIONS[distribution].params;
          return { path, [distribution]: { [p]: a, [q]: b } };
        }),
      };
    }
    return spec;
  }

  specText() {
    const spec = this.spec();
    return spec ? JSON.stringify(spec) : null;
  }

  /** Fills the form from a spec the core has accepted (from JSON or a share link). */
  load(spec) {
    const preset = spec.base && Object.keys(spec.base).length === 1 ? spec.base.preset : undefined;
    this.specBase = preset === undefined ? spec.base : null;
    const state = { ...this.state, base: preset ?? SPEC_BASE };
    if (spec.sweep) {
      state.kind = 'sweep';
      state.axes = spec.sweep.map((a) => ({ ...a }));
    } else {
      const mc = spec.monte_carlo;
      state.kind = 'monte_carlo';
      state.runs = mc.runs;
      state.seed = mc.seed;
      state.dispersions = mc.dispersions.map((d) => {
        const distribution = Object.keys(DISTRIBUTIONS).find((k) => d[k]);
        const [p, q] = DISTRIBUTIONS[distribution].params;
        return { path: d.path, distribution, a: d[distribution][p], b: d[distribution][q] };
      });
    }
    this.state = { ...state, defaults: false };
    this.render();
  }

  /** Marks the control of the spec field `field` (the core's error field), if the form has it. */
  markField(field) {
    for (const el of this.root.querySelectorAll('[aria-invalid="true"]')) el.removeAttribute('aria-invalid');
    if (!field) return;
    const control = [...this.root.querySelectorAll('[data-spec-field]')]
      .filter((el) => field === el.dataset.specField || field.startsWith(`${el.dataset.specField}.`))
      .sort((a, b) => b.dataset.specField.length - a.dataset.specField.length)[0];
    control?.setAttribute('aria-invalid', 'true');
  }

  // --- internals ---

  baseValue() {
    const { base } = this.state;
    if (base === MAIN_BASE) return this.mainScenario();
    if (base === SPEC_BASE) return this.specBase;
    return { preset: base };
  }

  /** The base scenario as an object, to list its fields. */
  baseScenario() {
    const { base } = this.state;
    if (base === MAIN_BASE) return this.mainScenario();
    if (base === SPEC_BASE) return this.specBase;
    return this.presets[base] ? JSON.parse(this.presets[base]) : null;
  }

  wire() {
    const choosesBase = { choosesBase: true };
    this.$('ens-base').addEventListener('change', (e) => this.edit(() => { this.state.base = e.target.value; }, true, choosesBase));
    for (const radio of this.root.querySelectorAll('input[name="ens-kind"]')) {
      radio.addEventListener('change', (e) => this.edit(() => { this.state.kind = e.target.value; }, true, choosesBase));
    }
    this.$('ens-runs').addEventListener('input', (e) => this.edit(() => { this.state.runs = integer(e.target.value); }));
    this.$('ens-seed').addEventListener('input', (e) => this.edit(() => { this.state.seed = integer(e.target.value); }));
    // A new axis or dispersion is on a field of its own, over that field's own range around
    // the base's value (within the schema's limits), never the first one's numbers.
    this.$('ens-add-axis').addEventListener('click', () => this.edit(() => {
      const axis = { path: this.otherPath(this.state.axes[0].path), from: 0, to: 1, steps: 5 };
      this.picked(axis, axis.path, this.fields());
      this.state.axes.push(axis);
    }, true));
    this.$('ens-add-dispersion').addEventListener('click', () => this.edit(() => {
      const used = this.state.dispersions.map((d) => d.path);
      const dispersion = { path: this.otherPath(...used), distribution: 'uniform', a: 0.9, b: 1.1 };
      this.picked(dispersion, dispersion.path, this.fields(), dispersion.distribution);
      this.state.dispersions.push(dispersion);
    }, true));
  }

  /** Applies `change` to the state, redraws the rows when `rerender`, refreshes the JSON. */
  edit(change, rerender = false, { choosesBase = false } = {}) {
    change();
    // A change of base or kind keeps an untouched form following the base; any other edit is
    // the user's.
    if (!choosesBase) this.state.defaults = false;
    if (rerender) this.render();
    else this.showJson();
    this.onChange(this.specText());
  }

  /** A numeric field of the base not among `used` (a field for a new axis or dispersion). */
  otherPath(...used) {
    const fields = this.fields();
    return (fields.find((f) => f.path.startsWith('vehicle_params') && !used.includes(f.path))
      ?? fields.find((f) => !used.includes(f.path)) ?? fields[0]).path;
  }

  fields() {
    const base = this.baseScenario();
    return this.schema && base ? numericFields(this.schema, base) : [];
  }

  /** The form's first axis and dispersion on a field the base has, around its value there. */
  followBase(fields) {
    const base = this.baseScenario();
    const path = DEFAULT_PATHS.find((p) => fields.some((f) => f.path === p));
    if (!base || !path) return;
    const field = fields.find((f) => f.path === path);
    const value = valueAt(base, path);
    this.state.axes = [{ path, ...sweepAround(field, value), steps: 9 }];
    const phi1 = fields.find((f) => f.path === 'initial.phi1');
    if (phi1) this.state.dispersions = [{ path: phi1.path, ...dispersionAround('normal', valueAt(base, phi1.path)) }];
  }

  /** A picked field's axis range or distribution parameters around the base's value. */
  picked(target, path, fields, distribution = null) {
    const field = fields.find((f) => f.path === path);
    const value = valueAt(this.baseScenario(), path);
    target.path = path;
    if (!field || !Number.isFinite(value)) return;
    Object.assign(target, distribution ? dispersionAround(distribution, value) : sweepAround(field, value));
  }

  render() {
    const { state } = this;
    if (state.defaults) this.followBase(this.fields());
    this.$('ens-base').value = state.base;
    if (state.base === SPEC_BASE && ![...this.$('ens-base').options].some((o) => o.value === SPEC_BASE)) {
      this.$('ens-base').append(new Option('the spec\'s own base scenario', SPEC_BASE));
      this.$('ens-base').value = SPEC_BASE;
    }
    for (const radio of this.root.querySelectorAll('input[name="ens-kind"]')) radio.checked = radio.value === state.kind;
    this.$('ens-sweep').hidden = state.kind !== 'sweep';
    this.$('ens-mc').hidden = state.kind !== 'monte_carlo';
    this.$('ens-runs').value = state.runs;
    this.$('ens-seed').value = state.seed;
    const fields = this.fields();
    replaceChildren(this.$('ens-axes'), state.axes.map((axis, i) => this.axisRow(axis, i, fields)));
    this.$('ens-add-axis').hidden = state.axes.length >= MAX_AXES;
    replaceChildren(this.$('ens-dispersions'), state.dispersions.map((d, i) => this.dispersionRow(d, i, fields)));
    this.showJson();
  }

  showJson() {
    const spec = this.spec();
    this.$('ens-json').value = spec ? JSON.stringify(spec, null, 2) : '';
  }

  axisRow(axis, i, fields) {
    const row = listRow(`sweep[${i}]`);
    row.append(
      fieldPicker(fields, axis.path, `sweep[${i}].path`, (path) => this.edit(() => this.picked(axis, path, fields), true)),
      numberInput('from', axis.from, `sweep[${i}].from`, (v) => this.edit(() => { axis.from = v; })),
      numberInput('to', axis.to, `sweep[${i}].to`, (v) => this.edit(() => { axis.to = v; })),
      numberInput('steps', axis.steps, `sweep[${i}].steps`, (v) => this.edit(() => { axis.steps = integer(v); }), '1'),
    );
    if (i > 0) row.append(removeButton(() => this.edit(() => { this.state.axes.splice(i, 1); }, true)));
    return row;
  }

  dispersionRow(d, i, fields) {
    const field = `monte_carlo.dispersions[${i}]`;
    const row = listRow(field);
    const kind = document.createElement('select');
    kind.setAttribute('aria-label', 'distribution');
    for (const [value, { label }] of Object.entries(DISTRIBUTIONS)) kind.append(new Option(label, value));
    kind.value = d.distribution;
    kind.addEventListener('change', () => this.edit(() => { d.distribution = kind.value; }, true));
    const [p, q] = DISTRIBUTIONS[d.distribution].params;
    row.append(
      fieldPicker(fields, d.path, `${field}.path`, (path) => this.edit(() => this.picked(d, path, fields, d.distribution), true)),
      labelled('distribution', kind),
      numberInput(p, d.a, `${field}.${d.distribution}`, (v) => this.edit(() => { d.a = v; })),
      numberInput(q, d.b, `${field}.${d.distribution}`, (v) => this.edit(() => { d.b = v; })),
      removeButton(() => this.edit(() => { this.state.dispersions.splice(i, 1); }, true)),
    );
    return row;
  }
}

/** The number at `path` ("a.b[0].c") in `scenario`, or undefined. */
function valueAt(scenario, path) {
  const value = getPath(scenario, path);
  return typeof value === 'number' ? value : undefined;
}

/** From 10 % below to 10 % above `value` (-1 to 1 about 0), within the field's range. */
function sweepAround(field, value) {
  const half = value === 0 ? 1 : Math.abs(value) * 0.1;
  const clamp = (v) => Math.min(field.maximum ?? Infinity, Math.max(field.minimum ?? -Infinity, v));
  return { from: rounded(clamp(value - half)), to: rounded(clamp(value + half)) };
}

/** A distribution centred on `value`: 5 % of it wide (0.1 about 0). */
function dispersionAround(distribution, value) {
  const spread = value === 0 ? 0.1 : Math.abs(value) * 0.05;
  const a = { normal: value, uniform: value - spread, log_normal: value > 0 ? value : 1 }[distribution];
  const b = { normal: spread, uniform: value + spread, log_normal: 0.05 }[distribution];
  return { distribution, a: rounded(a), b: rounded(b) };
}

/** Six significant digits: what a form shows, not a float's noise. */
const rounded = (v) => Number(v.toPrecision(6));

/** A whole number from an input's text (NaN stays NaN: the core then names the field). */
function integer(text) {
  const v = Number(text);
  return Number.isFinite(v) ? Math.round(v) : v;
}

function listRow(field) {
  const row = document.createElement('div');
  row.className = 'ens-row';
  row.dataset.specRow = field;
  return row;
}

function labelled(text, control) {
  const label = document.createElement('label');
  label.className = 'field';
  const span = document.createElement('span');
  span.textContent = text;
  label.append(span, control);
  return label;
}

function fieldPicker(fields, path, specField, onPick) {
  const select = document.createElement('select');
  select.dataset.specField = specField;
  for (const f of fields) select.append(new Option(fieldLabel(f), f.path));
  if (!fields.some((f) => f.path === path)) select.append(new Option(path, path));
  select.value = path;
  select.addEventListener('change', () => onPick(select.value));
  return labelled('field', select);
}

function numberInput(name, value, specField, onValue, step = 'any') {
  const input = document.createElement('input');
  input.type = 'number';
  input.step = step;
  input.value = String(value);
  input.dataset.specField = specField;
  input.dataset.param = name;
  // An empty or malformed entry crosses as NaN... which JSON writes as null: the core names
  // the field that is not a number.
  input.addEventListener('input', () => onValue(input.value.trim() === '' ? NaN : Number(input.value)));
  return labelled(name, input);
}

function removeButton(onRemove) {
  const button = document.createElement('button');
  button.type = 'button';
  button.className = 'remove';
  button.textContent = 'Remove';
  button.addEventListener('click', onRemove);
  return button;
}
