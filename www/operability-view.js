// The engine's operability map: the safety margin of the one-dimensional engine over a plane,
// at one flight Mach and altitude, with the unstart boundary the core bisects, the trim point,
// and each run's path through the plane in the model's colour, the instant of the shared cursor
// marked on each path. Two planes: angle of attack (as the intake sees it) x stage-1 fuel at
// the instant's phi2, paths (intake_alpha_deg, phi1_effective); or stage-2 x stage-1 fuel at
// the intake's alpha, paths (phi2_effective, phi1_effective), where the engine protection
// moves the engine as it shifts fuel from stage 1 to stage 2 (docs/model.md section 11).
//
// By default the map is at the scenario's initial condition and is recomputed only when that
// condition (Mach, altitude, phi2, atmosphere and its departures, engine parameters) changes. The runs accelerate,
// though, and a faster flight moves the boundary up (docs/engine.md), so a path may rise
// above the initial map's boundary without the inlet unstarting; the map can therefore also be
// drawn at one run's flight condition at the instant, recomputed as the instant moves.
//
// The map is computed by the core in the worker (worker.js), and so are the runs' paths against
// its boundary (the boundary at each sample's point on the x axis, the first sample above it,
// the boundary at the trim point): with a new result, for the map this panel's choice wants
// (`choice`), or on request (`operability`) when the choice or the instant asks for another.
// operability/query.js says which map is wanted; this file keeps the one it has and asks for
// another; operability/painter.js draws them on the canvas, operability/summary.js says them in
// words, operability/geometry.js lays them out (views, marks, the cell under the pointer).
import { instantMarks, pathOf, planeOf, viewAround, wholeView } from './operability/geometry.js';
import { OperabilityPainter } from './operability/painter.js';
import { mapKey, mapWanted } from './operability/query.js';
import { atText, OperabilitySummary } from './operability/summary.js';

export class OperabilityView {
  /**
   * `requestMap(query)` resolves to the worker's answer about the result shown: { ok: the map
   * and the paths (worker.js `mapWithPaths`) } | { error } | { superseded } (a newer query
   * replaced it before it was sent) | { stale } (another result is shown). `instant` is the
   * page's SelectedInstant (instant.js): the map marks it, or is drawn at it.
   */
  constructor(section, { requestMap, instant }) {
    this.requestMap = requestMap;
    this.instant = instant;
    this.section = section;
    const $ = (selector) => section.querySelector(selector);
    this.atPicker = $('#operability-at');
    this.planePicker = $('#operability-plane');
    this.viewPicker = $('#operability-view');
    this.message = $('#operability-message');
    this.figure = $('#operability-figure');
    this.host = $('#operability-host');
    this.canvas = $('#operability-canvas');
    this.painter = new OperabilityPainter(this.canvas, this.host);
    this.text = new OperabilitySummary(section);
    this.result = null;
    this.scenario = null;
    this.generation = 0;
    this.scale = null; // the painter's scales at the last redraw, for the readout
    this.shown = null; // { key, query, at, map, mapMs } of the map drawn, or { key, query, at, error }
    this.state = 'waiting'; // 'waiting' | 'computing' | 'shown' | 'message'
    this.messageText = '';
    this.computations = 0;
    this.timings = [];
    this.drawn = null; // what the last redraw put on the canvas, for window.aeroprop
    this.pendingKey = null; // the "key#generation" asked for and not yet answered
    this.paths = null; // { key, generation, report } or { key, generation, error }: the core's paths for a map and a result
    this.atPicker.addEventListener('change', () => this.refresh());
    this.planePicker.addEventListener('change', () => this.refresh());
    this.viewPicker.addEventListener('change', () => this.redraw());
    this.pointer = null; // where the pointer is on the canvas (CSS px), so that the readout follows a redraw
    this.canvas.addEventListener('pointermove', (event) => this.showReadout(event));
    this.canvas.addEventListener('pointerleave', () => this.showReadout(null));
    instant.subscribe(() => this.instantMoved());
    // Hidden (the phone's switch), the host has no width: the map is redrawn when shown.
    new ResizeObserver(() => { if (this.host.clientWidth > 0) this.redraw(); }).observe(this.host);
  }

  /** What the panel asks to be mapped, for the worker to map it with a new result (query.js). */
  choice() {
    return { at: this.atPicker.value, plane: this.planePicker.value };
  }

  /**
   * A new result (and the scenario it came from); `generation` counts results shown; `map`
   * the map and paths the worker made with it for `choice()` (null: none asked, or no map), at
   * the result's instant `sample`.
   */
  update(result, scenario, generation, { sample, map }) {
    this.result = result;
    this.scenario = scenario;
    this.generation = generation;
    this.syncAtPicker();
    if (map) this.keep(map);
    this.refresh(sample);
  }

  /** The instant moved: mark it, or remap when mapping at it. */
  instantMoved() {
    if (this.atPicker.value === 'initial') this.redraw();
    else this.refresh();
  }

  /** What is drawn, for tests and the curious (a copy). */
  exposed() {
    return structuredClone({
      state: this.state,
      message: this.state === 'message' ? this.messageText : null,
      note: this.text.noteText(),
      forGeneration: this.drawn?.generation ?? null,
      pending: this.state === 'computing',
      computations: this.computations,
      timingsMs: this.timings,
      mapMs: this.shown?.mapMs ?? null,
      query: this.shown?.query ?? null,
      at: this.shown?.at ?? null,
      map: this.shown?.map ?? null,
      drawn: this.drawn,
      summary: this.text.summaryText(),
    });
  }
  // --- what to map ---

  /** One option per model run, besides the initial condition. */
  syncAtPicker() {
    const models = this.result.runs.map((run) => run.model);
    const wanted = ['initial', ...models];
    const have = [...this.atPicker.options].map((o) => o.value);
    if (wanted.join() === have.join()) return;
    const chosen = this.atPicker.value;
    this.atPicker.replaceChildren(new Option('the initial condition', 'initial'),
      ...models.map((model) => new Option(`the ${model} run at the instant`, model)));
    this.atPicker.value = wanted.includes(chosen) ? chosen : 'initial';
  }

  /** The map wanted at the instant `sample`, { at, query, key }: null when there is nothing to map. */
  wanted(sample = this.instant.sample) {
    if (!this.result) return null;
    const wanted = mapWanted(this.scenario, this.result, this.choice(), sample);
    return wanted && { ...wanted, key: mapKey(wanted.query) };
  }

  /**
   * Keeps a map and paths from the worker (for the result shown): { query, at, map, mapMs,
   * computed, paths | pathsError } or { query, at, error }.
   */
  keep({ query, at, map, mapMs, computed, paths, pathsError, error }) {
    const key = mapKey(query);
    if (computed) {
      this.computations += 1;
      this.timings = [...this.timings, mapMs].slice(-50);
    }
    this.shown = error ? { key, query, at, error } : { key, query, at, map, mapMs };
    this.paths = error ? null : { key, generation: this.generation, report: paths ?? null, error: pathsError ?? null };
  }

  /**
   * Shows the map wanted at the instant `sample` (by default the instant shown), asking the
   * core for it when it is not the one drawn.
   */
  async refresh(sample) {
    try {
      await this.refreshMap(sample);
    } catch (error) {
      this.failed(error);
    }
  }

  /** Redraws the map shown (a new instant, a resize, another view of it). */
  redraw(sample) {
    try {
      this.draw(sample);
    } catch (error) {
      this.failed(error);
    }
  }

  /** An error in this view is said in its panel (and on the console), never a panel left "Computing…". */
  failed(error) {
    console.error(error);
    this.pendingKey = null;
    this.showMessage(`The operability map could not be drawn: ${error}.`);
  }

  async refreshMap(sample) {
    if (!this.result) return;
    if (this.scenario.engine !== 'one-d') {
      this.showMessage('The Parker thrust fit has no inlet or duct, so it has no unstart boundary: the '
        + 'operability map is drawn for the one-dimensional engine only (choose it under "Models and time").');
      return;
    }
    const wanted = this.wanted(sample);
    if (!wanted) return;
    const { key } = wanted;
    if (this.shown?.key === key && (this.shown.error || this.paths?.generation === this.generation)) {
      this.shown.at = wanted.at; // the same map, reached from another instant
      this.redraw(sample);
      return;
    }
    this.state = 'computing';
    this.text.computing(wanted.at, this.result);
    this.text.showReadout(null, null);
    const asked = `${key}#${this.generation}`;
    if (this.pendingKey === asked) return; // asked already: that answer draws it
    this.pendingKey = asked;
    const answer = await this.requestMap(wanted.query);
    if (this.pendingKey === asked) this.pendingKey = null;
    if (answer.superseded || answer.stale) return; // a newer query or result asks again
    // A newer query may be waiting behind this one: only the map still wanted is drawn.
    const now = this.scenario.engine === 'one-d' ? this.wanted() : null;
    if (!now || now.key !== key) return;
    if (answer.error) {
      this.shown = null;
      this.showMessage(`The operability map could not be computed at ${atText(now.at)}: ${answer.error}.`);
      return;
    }
    this.keep({ ...answer.ok, at: now.at });
    this.redraw();
  }

  showMessage(text) {
    this.state = 'message';
    this.messageText = text;
    this.message.textContent = text;
    this.message.hidden = false;
    this.figure.hidden = true;
    this.text.clear();
    this.drawn = { generation: this.generation, message: text };
  }

  // --- drawing ---

  draw(sample = this.instant.sample) {
    if (!this.shown || !this.result || this.scenario.engine !== 'one-d') return;
    const wanted = this.wanted(sample);
    if (!wanted || wanted.key !== this.shown.key) return; // its map is on its way
    const { at, mapMs, error } = this.shown;
    if (error) {
      this.showMessage(`The operability map could not be computed at ${atText(at)}: ${error}.`);
      return;
    }
    const report = this.paths?.key === wanted.key && this.paths.generation === this.generation ? this.paths : null;
    if (!report) return; // asked for: their answer draws the map
    if (report.error) {
      this.showMessage(`The runs' paths on the operability map could not be computed: ${report.error}.`);
      return;
    }
    this.state = 'shown';
    this.message.hidden = true;
    this.figure.hidden = false;
    const map = planeOf(this.shown.map);
    const { trim: t } = this.result;
    const trim = { x: map.kind === 'alpha' ? t.alpha_deg : t.phi2, phi1: t.phi1 };
    const paths = this.result.runs.map((run, k) => pathOf(run, report.report.paths[k], map.plane));
    const instant = instantMarks(this.result.runs, sample, paths, map.plane);
    const view = this.viewPicker.value === 'whole' ? wholeView(map) : viewAround(map, paths, trim);
    const { geometry, scale } = this.painter.paint({ map, view, trim, paths, instant });
    this.scale = scale;
    const first = this.text.fill({ map, at, mapMs, trim, trimBoundary: report.report.trim, paths, instant, result: this.result });
    const over = map.kind === 'alpha' ? 'angle of attack' : 'stage-2 fuel';
    this.painter.describe(`Operability map: safety margin over ${over} and stage-1 fuel. ${first}`);
    // The readout says the map now drawn (another plane, view or map), not the one before.
    this.text.showReadout(this.scale, this.pointer);
    this.drawn = {
      generation: this.generation, plane: map.kind, view, trim, geometry,
      paths: paths.map(({ model, x, phi1, firstAbove }) => ({ model, x, phi1, firstAbove })),
      instant,
    };
  }

  /** The margin and mode of the cell under the pointer, and the boundary at its x. */
  showReadout(event) {
    const rect = this.canvas.getBoundingClientRect();
    this.pointer = event ? { x: event.clientX - rect.left, y: event.clientY - rect.top } : null;
    this.text.showReadout(this.state === 'shown' ? this.scale : null, this.pointer);
  }
}
