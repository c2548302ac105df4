// The scenario editor. Its inputs are made here, each carrying a `data-path` named as its field
// in the scenario JSON (crate/src/sim/scenario.rs), so that an error the core reports for
// "fuel_steps[1].t_s" lands next to that very input: the fixed fields from the table of
// editor-fields.js, into the groups of index.html; the rows of fuel steps and elevator
// disturbances from the same file's columns; the six controller weights and the engine
// parameters from the schema and the keys of the loaded scenario (so new core parameters appear
// without touching the page).
//
// The engine protection's settings are generated from the schema's `engine_protection` object
// (its properties, titles, ranges and defaults); a checkbox puts the object in the scenario or
// leaves it out (off).
//
// Every field's label, unit, range and choices come from the core's scenario schema
// (`aeroprop schema`, crate/src/sim/schema.rs), given once by `useSchema` before the first
// `load`: the page keeps no copy of them. The editor checks only what HTML can (a number, the
// schema's fixed ranges) and leaves the rest (ranges that depend on other fields, the work
// budget, whether the vehicle trims) to the core's checks, whose messages it then shows.
import { FIXED_FIELDS, LIST_FIELDS } from './editor-fields.js';
import { attachHelp, describedBy, followFocus } from './field-help.js';
import { getPath, pathParts, replaceChildren } from './helpers.js';
import { attachSliders, numberOf, sliderMoved, sliderOf, syncSliders } from './slider.js';

const LIST_ROW_NAMES = { fuel_steps: 'fuel step', elevator_disturbances: 'elevator disturbance' };

/** What a new row starts with: a small change in the middle of the run. */
const NEW_ROW = {
  fuel_steps: (duration) => ({ t_s: half(duration), stage: 1, delta_phi: 0.05, ramp_s: 0 }),
  elevator_disturbances: (duration) => ({
    start_s: half(duration), end_s: Math.min(duration, half(duration) + 5), delta_deg: 0.2,
  }),
};

/** Parameters a command kind starts with when the user switches to it. */
const COMMAND_DEFAULTS = {
  hold: {},
  step: { t_s: 5, delta_m: 200 },
  ramp: { start_s: 5, end_s: 15, rate_m_s: 10 },
  'constant-q-climb': { start_s: 0, end_s: 20 },
};

function half(duration) {
  return Math.round(duration / 2);
}

export class ScenarioEditor {
  /**
   * `onChange(immediate, { live })` runs after every edit; `immediate` when it needs no
   * debouncing, `live` for a slider's move (one of many in a drag).
   */
  constructor(form, { onChange }) {
    this.form = form;
    this.onChange = onChange;
    this.base = null;
    /** The core's scenario schema (`useSchema`). */
    this.schema = null;
    /**
     * Counts the user's gestures: focusing a field (typing in it is one gesture), pressing on
     * a slider (a drag), choosing in a select or a checkbox, adding or removing a row. The
     * page's undo history (history.js) makes the edits of one gesture one step.
     */
    this.gesture = 0;
    for (const [group, rows] of Object.entries(FIXED_FIELDS)) {
      const host = form.querySelector(`[data-fields="${group}"]`);
      for (const [id, path, step, options] of rows) host.append(fieldElement({ id: `f-${id}`, path, step, ...options }));
    }
    attachSliders(form);
    followFocus(form);
    form.addEventListener('focusin', () => { this.gesture += 1; });
    form.addEventListener('pointerdown', (event) => { if (numberOf(event.target)) this.gesture += 1; });
    form.addEventListener('input', (event) => this.handleInput(event));
    form.addEventListener('click', (event) => this.handleClick(event));
    form.addEventListener('submit', (event) => event.preventDefault());
  }

  /**
   * Takes the core's scenario schema: the fixed fields' labels, units, ranges and choices, and
   * those of the rows and fields generated later.
   */
  useSchema(schema) {
    this.schema = schema;
    for (const input of this.form.querySelectorAll('[data-path]')) {
      const path = input.dataset.path;
      if (path === 'altitude_command.kind') {
        const branches = schemaAt(schema, 'altitude_command')?.oneOf ?? [];
        setOptions(input, branches.map((b) => [b.properties.kind.const, b.title ?? b.properties.kind.const]));
        continue;
      }
      describe(input, schemaAt(schema, path, input.closest('.command-params')?.dataset.kind));
    }
    const protection = schemaAt(schema, 'engine_protection');
    this.form.querySelector('#engine-protection-hint').textContent = protection?.description ?? '';
  }

  /** The schema's node of a field (see `schemaAt`), or null. */
  fieldSchema(path, kind) {
    return this.schema ? schemaAt(this.schema, path, kind) : null;
  }

  /** Shows `scenario` (a parsed, normalised scenario) in the form. */
  load(scenario) {
    this.base = structuredClone(scenario);
    this.renderControllerWeights();
    this.renderObjectFields('engine_params', scenario.engine_params ?? {}, '#engine-param-fields');
    this.renderObjectFields('vehicle_params', scenario.vehicle_params ?? {}, '#vehicle-param-fields');
    this.renderObjectFields('atmosphere_params', scenario.atmosphere_params ?? {}, '#atmosphere-param-fields');
    for (const name of Object.keys(LIST_FIELDS)) this.renderList(name, scenario[name] ?? []);
    for (const input of this.form.querySelectorAll('[data-path]')) {
      if (input.closest('.command-params') || input.closest('[data-row]')) continue;
      const value = getPath(scenario, input.dataset.path);
      input.value = value === undefined || value === null ? '' : String(value);
    }
    const command = scenario.altitude_command ?? { kind: 'hold' };
    for (const group of this.form.querySelectorAll('.command-params')) {
      const values = group.dataset.kind === command.kind ? command : COMMAND_DEFAULTS[group.dataset.kind];
      for (const input of group.querySelectorAll('[data-path]')) {
        const value = values[input.dataset.path.split('.').pop()];
        input.value = value === undefined || value === null ? '' : String(value);
      }
    }
    this.renderProtection(scenario.engine_protection);
    this.syncDependentFields();
    this.clearErrors();
  }

  /** The sliders (made where missing) at their fields' values, their spans made again. */
  syncSliders() {
    attachSliders(this.form);
    syncSliders(this.form, { durationS: Number(this.inputFor('duration_s')?.value) });
  }

  /**
   * The scenario in the form: { scenario } or, when some input is not even a number in range,
   * { problems: [{ input, message }] } (the messages already shown next to their inputs).
   */
  read() {
    const scenario = structuredClone(this.base);
    scenario.fuel_steps = [];
    scenario.elevator_disturbances = [];
    scenario.altitude_command = {};
    // Off: no object; on: the inputs (enabled only then) fill it.
    delete scenario.engine_protection;
    const problems = [];
    for (const input of this.form.querySelectorAll('[data-path]')) {
      if (input.matches(':disabled')) continue;
      const { value, problem } = inputValue(input);
      if (problem) problems.push({ input, message: problem });
      else if (value !== undefined) setPath(scenario, input.dataset.path, value);
    }
    this.clearErrors();
    for (const { input, message } of problems) this.showErrorAt(input, message);
    return problems.length ? { problems } : { scenario };
  }

  /**
   * Puts a core error next to the input of its field ("initial.mach", "fuel_steps[0].t_s";
   * engine parameters are named without their "engine_params." prefix). Returns false when
   * no input has that field, so the caller shows the message elsewhere.
   */
  showFieldError(field, message) {
    const input = this.inputFor(field) ?? this.inputFor(`engine_params.${field}`);
    if (!input) return false;
    // `message` is the core's reason (its `reason`), without the field's name.
    this.showErrorAt(input, message);
    return true;
  }

  /** The label of a field's input, as a message names it ("Mach", "fuel step 1: t"). */
  labelOf(input) {
    const row = input.closest('[data-row]');
    const label = labelText(input);
    return row ? `${row.getAttribute('aria-label')}: ${label}` : label;
  }

  /** As `labelOf`, for the field at `path` (the core's name when the form has no input for it). */
  labelFor(path) {
    const input = this.inputFor(path) ?? this.inputFor(`engine_params.${path}`);
    return input ? this.labelOf(input) : path;
  }

  /** Shows a message that belongs to no single field above the form. */
  showFormError(message) {
    const box = this.form.querySelector('#form-error');
    box.textContent = message;
    box.hidden = false;
  }

  clearErrors() {
    if (!this.form.querySelector('.field-error, [aria-invalid]') && this.form.querySelector('#form-error').hidden) return;
    for (const slot of this.form.querySelectorAll('.field-error')) slot.remove();
    for (const input of this.form.querySelectorAll('[aria-invalid]')) {
      input.removeAttribute('aria-invalid');
      describedBy(input);
    }
    const box = this.form.querySelector('#form-error');
    box.hidden = true;
    box.textContent = '';
  }

  // --- internals ---

  inputFor(path) {
    return [...this.form.querySelectorAll('[data-path]')]
      .find((input) => input.dataset.path === path && !input.matches(':disabled')) ?? null;
  }

  showErrorAt(input, message) {
    // A message in a closed section opens it.
    const section = input.closest('details');
    if (section) section.open = true;
    // In a row of a list the message spans the row and says which column it is about.
    const row = input.closest('[data-row]');
    const container = row ?? input.closest('.field');
    const prefix = row ? `${labelText(input)}: ` : '';
    const slot = document.createElement('p');
    slot.className = 'field-error';
    slot.id = `${input.id}-error`;
    slot.textContent = prefix + message;
    container.append(slot);
    input.setAttribute('aria-invalid', 'true');
    describedBy(input, slot.id);
  }

  handleInput(event) {
    // A slider moved: its number input takes the value and the run starts at once.
    if (numberOf(event.target)) {
      sliderMoved(event.target);
      this.onChange(true, { live: true });
      return;
    }
    if (event.target.matches('select, [type="checkbox"]')) this.gesture += 1;
    const path = event.target.dataset?.path;
    // A time's slider ends at the duration: a new duration moves them all.
    if (path === 'duration_s') this.syncSliders();
    else if (sliderOf(event.target)) syncSliders(this.form, { durationS: Number(this.inputFor('duration_s')?.value), only: event.target });
    if (path === 'altitude_command.kind' || path === 'engine') this.syncDependentFields();
    if (event.target.dataset?.toggle === 'engine_protection') {
      this.syncDependentFields();
      this.onChange(true);
      return;
    }
    this.onChange(false);
  }

  handleClick(event) {
    const button = event.target.closest('button');
    if (!button) return;
    if (button.dataset.add || button.hasAttribute('data-remove')) this.gesture += 1;
    if (button.dataset.add) {
      const name = button.dataset.add;
      const rows = this.rawRows(name);
      const duration = Number(this.inputFor('duration_s')?.value) || 30;
      rows.push(NEW_ROW[name](duration));
      this.renderList(name, rows);
      this.listContainer(name).lastElementChild.querySelector('input, select').focus();
      this.onChange(true);
    } else if (button.hasAttribute('data-remove')) {
      const row = button.closest('[data-row]');
      const name = row.parentElement.dataset.list;
      const index = Number(row.dataset.index);
      const rows = this.rawRows(name);
      rows.splice(index, 1);
      this.renderList(name, rows);
      // Keep the keyboard where it was: on the next row's remove button, else on "add".
      const rowsLeft = this.listContainer(name).children;
      const focusTarget = rowsLeft[Math.min(index, rowsLeft.length - 1)]?.querySelector('[data-remove]')
        ?? this.form.querySelector(`[data-add="${name}"]`);
      focusTarget.focus();
      this.onChange(true);
    }
  }

  /**
   * Shows the parameters of the chosen altitude command, the Mach range of the engine, and the
   * protection's settings enabled only while it is on.
   */
  syncDependentFields() {
    const protectionOn = this.form.querySelector('[data-toggle="engine_protection"]').checked;
    this.form.querySelector('#engine-protection-fields').disabled = !protectionOn;
    const kind = this.form.querySelector('[data-path="altitude_command.kind"]').value;
    for (const group of this.form.querySelectorAll('.command-params')) {
      const active = group.dataset.kind === kind;
      group.hidden = !active;
      group.disabled = !active;
    }
    // The Mach range depends on the engine (the schema's `x-range-by`).
    const mach = this.form.querySelector('[data-path="initial.mach"]');
    const by = this.fieldSchema('initial.mach')?.['x-range-by'];
    const range = by && by.ranges[this.form.querySelector(`[data-path="${by.field}"]`)?.value];
    if (range) [mach.min, mach.max] = range.map(String);
    this.syncSliders();
  }

  listContainer(name) {
    return this.form.querySelector(`[data-list="${name}"]`);
  }

  /** A list's rows as typed text, so that unfinished entries survive adding or removing a row. */
  rawRows(name) {
    return [...this.listContainer(name).children].map((row) => Object.fromEntries(
      [...row.querySelectorAll('[data-field]')].map((input) => [input.dataset.field, input.value])));
  }

  renderList(name, rows) {
    const label = LIST_ROW_NAMES[name];
    replaceChildren(this.listContainer(name), rows.map((values, index) => {
      const row = document.createElement('div');
      row.className = 'list-row';
      row.dataset.row = '';
      row.dataset.index = String(index);
      row.setAttribute('role', 'group');
      row.setAttribute('aria-label', `${label} ${index + 1}`);
      for (const [field, step, options] of LIST_FIELDS[name]) {
        const path = `${name}[${index}].${field}`;
        const element = fieldElement({ id: idFor(path), path, step, ...options });
        const input = element.querySelector('[data-path]');
        input.dataset.field = field;
        describe(input, this.fieldSchema(`${name}[].${field}`));
        input.value = values[field] === undefined ? '' : String(values[field]);
        row.append(element);
      }
      const remove = document.createElement('button');
      remove.type = 'button';
      remove.className = 'remove';
      remove.dataset.remove = '';
      remove.textContent = 'Remove';
      remove.setAttribute('aria-label', `Remove ${label} ${index + 1}`);
      row.append(remove);
      return row;
    }));
    this.syncSliders();
  }

  renderControllerWeights() {
    const container = this.form.querySelector('#q-diag-fields');
    if (container.children.length) return;
    const count = this.fieldSchema('controller.q_diag')?.prefixItems?.length ?? 0;
    replaceChildren(container, Array.from({ length: count }, (_, i) => {
      const path = `controller.q_diag[${i}]`;
      return numberField({ path, schema: this.fieldSchema(path), step: 0.1 });
    }));
  }

  /** The protection's settings: the scenario's, or the schema's defaults when it is off. */
  renderProtection(settings) {
    this.form.querySelector('[data-toggle="engine_protection"]').checked = Boolean(settings);
    const properties = this.fieldSchema('engine_protection')?.properties ?? {};
    replaceChildren(this.form.querySelector('#engine-protection-fields'), Object.entries(properties).map(([key, node]) => {
      const path = `engine_protection.${key}`;
      const field = numberField({ path, schema: node });
      const value = settings?.[key] ?? node.default;
      field.querySelector('input').value = value === undefined ? '' : String(value);
      return field;
    }));
  }

  /** One input per field of the object at `prefix` (engine_params, vehicle_params, ...), from the schema. */
  renderObjectFields(prefix, params, containerSelector) {
    const fields = [];
    for (const [key, value] of Object.entries(params)) {
      const path = `${prefix}.${key}`;
      if (typeof value === 'string') {
        const options = choicesOf(this.fieldSchema(path)) ?? [[value, value]];
        fields.push(choiceField({ path, label: this.fieldSchema(path)?.title ?? key, options }));
        continue;
      }
      if (!Array.isArray(value)) {
        fields.push(numberField({ path, schema: this.fieldSchema(path) }));
        continue;
      }
      const title = this.fieldSchema(path)?.title ?? key;
      value.forEach((_, i) => fields.push(numberField({
        path: `${path}[${i}]`, schema: this.fieldSchema(`${path}[${i}]`), label: `${title} ${i + 1}`,
      })));
    }
    replaceChildren(this.form.querySelector(containerSelector), fields);
  }
}

/**
 * The schema node of a field: "initial.mach", "fuel_steps[2].t_s" (any element: the list's
 * `items`), "controller.q_diag[1]" (`prefixItems`); an altitude command's parameter in the
 * branch of `kind`. Null when the schema has no such field.
 */
export function schemaAt(schema, path, kind) {
  let nodes = [schema];
  for (const part of path.split('.')) {
    const [, name, index] = /^([^[]+)(?:\[(\d*)\])?$/.exec(part);
    nodes = nodes
      .flatMap((node) => [node, ...(node.oneOf ?? []).filter((b) => !kind || b.properties?.kind?.const === kind)])
      .map((node) => node.properties?.[name])
      .filter(Boolean);
    if (index !== undefined) {
      nodes = nodes.map((node) => node.prefixItems?.[Number(index)]
        ?? (typeof node.items === 'object' ? node.items : null)).filter(Boolean);
    }
  }
  return nodes[0] ?? null;
}

/** [[value, text]] of a field's choices (`oneOf` of consts with titles, or `enum`), or null. */
export function choicesOf(node) {
  if (node?.oneOf?.length && node.oneOf.every((b) => 'const' in b)) {
    return node.oneOf.map((b) => [String(b.const), b.title ?? String(b.const)]);
  }
  return node?.enum ? node.enum.map((v) => [String(v), String(v)]) : null;
}

/**
 * Gives an input what the schema says of its field: a select its choices, a number its range
 * (an integer its step), its label the field's title and unit, its tooltip the description.
 */
function describe(input, node) {
  if (!node) return;
  const choices = choicesOf(node);
  if (input.tagName === 'SELECT' && choices) setOptions(input, choices);
  if (input.tagName === 'INPUT' && input.type === 'number') {
    if (node.minimum !== undefined) input.min = String(node.minimum);
    if (node.maximum !== undefined) input.max = String(node.maximum);
    if (node.type === 'integer') input.step = '1';
  }
  if (node.description) {
    input.title = node.description;
    attachHelp(input, node.description);
  }
  const labelElement = input.closest('.field')?.querySelector('label');
  if (labelElement && node.title) fillLabel(labelElement, node.title, unitOf(node));
}

function unitOf(node) {
  return node?.['x-unit'] ?? '';
}

function fillLabel(labelElement, text, unit) {
  labelElement.textContent = `${text} `;
  if (unit) {
    const unitElement = document.createElement('span');
    unitElement.className = 'unit';
    unitElement.textContent = unit;
    labelElement.append(unitElement);
  }
}

function setOptions(select, choices) {
  const value = select.value;
  replaceChildren(select, choices.map(([v, text]) => new Option(text, v)));
  if (choices.some(([v]) => v === value)) select.value = value;
}

/** { value } of an input in the scenario's type, { problem } when it has none, {} to omit it. */
function inputValue(input) {
  const type = input.dataset.type;
  if (type === 'text' || type === 'choice') return { value: input.value };
  if (input.value.trim() === '') {
    return input.dataset.optional ? {} : { problem: 'enter a number' };
  }
  if (input.validity.badInput || !Number.isFinite(Number(input.value))) return { problem: 'not a number' };
  const value = Number(input.value);
  if (type === 'integer' && !Number.isInteger(value)) return { problem: 'must be a whole number' };
  const min = input.getAttribute('min');
  const max = input.getAttribute('max');
  if (min !== null && value < Number(min)) return { problem: `must be at least ${min}` };
  if (max !== null && value > Number(max)) return { problem: `must be at most ${max}` };
  return { value };
}

/**
 * A field of the form, `<div class="field">` with its label and its input for `path`: a number
 * input moving by `step`, a select when there is no step (of whole numbers with `integer`), a
 * text input with `text`; see editor-fields.js for `wide` and `optional`.
 */
function fieldElement({ id, path, step = null, text = false, wide = false, optional = null, integer = false }) {
  const field = document.createElement('div');
  field.className = wide ? 'field wide' : 'field';
  const labelElement = document.createElement('label');
  labelElement.htmlFor = id;
  const input = document.createElement(step === null && !text ? 'select' : 'input');
  input.id = id;
  input.dataset.path = path;
  if (text) {
    input.dataset.type = 'text';
    input.type = 'text';
    input.autocomplete = 'off';
  } else if (step === null) {
    input.dataset.type = integer ? 'integer' : 'choice';
  } else {
    input.dataset.type = integer ? 'integer' : 'number';
    input.type = 'number';
    input.step = String(step);
    if (optional) {
      input.dataset.optional = 'true';
      input.placeholder = optional;
    } else {
      input.required = true;
    }
  }
  field.append(labelElement, input);
  return field;
}

function choiceField({ path, label, options }) {
  const field = fieldElement({ id: idFor(path), path });
  setOptions(field.querySelector('select'), options);
  field.querySelector('label').textContent = `${label} `;
  return field;
}

/** A number input for `path`, described by its schema node; `label` overrides its title. */
function numberField({ path, schema, label, step = 'any' }) {
  const field = fieldElement({ id: idFor(path), path, step, integer: schema?.type === 'integer' });
  describe(field.querySelector('input'), schema);
  if (label || !schema?.title) fillLabel(field.querySelector('label'), label ?? path.split('.').pop(), unitOf(schema));
  return field;
}

function labelText(input) {
  const label = input.id ? input.closest('.field')?.querySelector(`label[for="${input.id}"]`) : null;
  return (label?.textContent ?? input.dataset.path).replace(/\s+/g, ' ').trim();
}

function idFor(path) {
  return `f-${path.replace(/[^A-Za-z0-9]+/g, '-').replace(/-$/, '')}`;
}

function setPath(object, path, value) {
  const parts = pathParts(path);
  let target = object;
  parts.slice(0, -1).forEach((part, i) => {
    if (target[part] == null) target[part] = typeof parts[i + 1] === 'number' ? [] : {};
    target = target[part];
  });
  target[parts.at(-1)] = value;
}
