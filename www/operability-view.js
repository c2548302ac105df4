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
// though, and a faster flight moves the boundary up (README "The engine"), so a path may rise
// above the initial map's boundary without the inlet unstarting; the map can therefore also be
// drawn at one run's flight condition at the instant, recomputed as the instant moves.
//
// The map is computed by the core in the worker (worker.js, `operability`), and so are the runs'
// paths against its boundary (`paths`: the boundary at each sample's point on the x axis, the
// first sample above it, the boundary at the trim point). This file decides which map to show and asks for
// it and the paths; operability/painter.js draws them on the canvas, operability/summary.js
// says them in words, operability/geometry.js lays them out (views, marks, the cell under the
// pointer).
import { instantMarks, pathOf, planeOf, viewAround, wholeView } from './operability/geometry.js';
import { OperabilityPainter } from './operability/painter.js';
import { atText, OperabilitySummary } from './operability/summary.js';

/** The phi2 map's stage-1 axis: the alpha map's default (api::MapQuery). */
const PHI1_AXIS = [0, 1, 41];

export class OperabilityView {
  /**
   * `requestMap(query)` resolves to the worker's answer: { ok: { map, mapMs } } | { error } |
   * { superseded } (a newer query replaced it before it was sent); `requestPaths(boundary)` to
   * { ok: { trim, paths } } about the result shown | { error } | { superseded } | { stale }.
   * `instant` is the page's SelectedInstant (instant.js): the map marks it, or is drawn at it.
   */
  constructor(section, { requestMap, requestPaths, instant }) {
    this.requestMap = requestMap;
    this.requestPaths = requestPaths;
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
    this.shown = null; // { key, query, at, map, mapMs } of the map drawn
    this.state = 'waiting'; // 'waiting' | 'computing' | 'shown' | 'message'
    this.messageText = '';
    this.computations = 0;
    this.timings = [];
    this.drawn = null; // what the last redraw put on the canvas, for window.aeroprop
    this.pendingKey = null; // the query asked for and not yet answered
    this.paths = null; // { key, generation, report } the core's paths for a map and a result
    this.pendingPaths = null; // the "key#generation" asked for and not yet answered
    this.atPicker.addEventListener('change', () => this.refresh());
    this.planePicker.addEventListener('change', () => this.refresh());
    this.viewPicker.addEventListener('change', () => this.redraw());
    this.canvas.addEventListener('pointermove', (event) => this.showReadout(event));
    this.canvas.addEventListener('pointerleave', () => this.showReadout(null));
    instant.subscribe(() => this.instantMoved());
    new ResizeObserver(() => this.redraw()).observe(this.host);
  }

  /** A new result (and the scenario text it came from); `generation` counts results shown. */
  update(result, scenario, generation) {
    this.result = result;
    this.scenario = scenario;
    this.generation = generation;
    this.syncAtPicker();
    this.refresh();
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

  /** The query for the map wanted now, and where it is: null when there is nothing to map. */
  wanted() {
    const at = this.wantedAt();
    if (!at) return null;
    const s = this.scenario;
    const common = {
      mach: at.mach, altitude_m: at.altitude_m, atmosphere: s.atmosphere, atmosphere_params: s.atmosphere_params, engine_params: s.engine_params,
    };
    if (at.plane === 'alpha') return { at, query: { ...common, phi2: at.phi2 } };
    return { at, query: { ...common, x_axis: 'phi2', alpha_at_deg: at.alpha_deg, phi2_axis: this.phi2Axis(), phi1: PHI1_AXIS } };
  }

  /**
   * Where the map is: the initial condition (the trim alpha, the scenario's phi2) or one run's
   * flight condition, intake alpha and phi2 at the instant; on which plane.
   */
  wantedAt() {
    if (!this.result) return null;
    const s = this.scenario;
    const plane = this.planePicker.value;
    const choice = this.atPicker.value;
    if (choice === 'initial') {
      return { kind: 'initial', plane, mach: s.initial.mach, altitude_m: s.initial.altitude_m, phi2: s.initial.phi2, alpha_deg: this.result.trim.alpha_deg };
    }
    const run = this.result.runs.find((r) => r.model === choice);
    if (!run || this.instant.sample === null) return null;
    const c = run.columns;
    const sample = Math.min(this.instant.sample, c.t_s.length - 1);
    const phi2 = Number.isFinite(c.phi2_effective?.[sample]) ? c.phi2_effective[sample] : s.initial.phi2;
    const alpha = c.intake_alpha_deg?.[sample];
    return {
      kind: 'instant', plane, model: run.model, sample, t_s: c.t_s[sample], mach: c.mach[sample], altitude_m: c.altitude_m[sample],
      phi2, alpha_deg: Number.isFinite(alpha) ? alpha : this.result.trim.alpha_deg,
    };
  }

  /**
   * The phi2 axis: 0 to 1, or to the largest phi2 the runs burn (and the trim's) with a fifth
   * more, rounded up to 0.25, within the core's 0 to 2; 41 points.
   */
  phi2Axis() {
    let top = this.result.trim.phi2;
    for (const run of this.result.runs) {
      for (const v of run.columns.phi2_effective ?? []) if (v > top) top = v;
    }
    const end = Math.min(2, Math.max(1, Math.ceil((top * 1.2) / 0.25) * 0.25));
    return [0, end, 41];
  }

  /** Shows the map wanted now, asking the core for it when it is not the one drawn. */
  async refresh() {
    try {
      await this.refreshMap();
    } catch (error) {
      this.failed(error);
    }
  }

  /** Redraws the map shown (a new instant, a resize, another view of it). */
  redraw() {
    try {
      this.draw();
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

  async refreshMap() {
    if (!this.result) return;
    if (this.scenario.engine !== 'one-d') {
      this.showMessage('The Parker thrust fit has no inlet or duct, so it has no unstart boundary: the '
        + 'operability map is drawn for the one-dimensional engine only (choose it under "Models and time").');
      return;
    }
    const wanted = this.wanted();
    if (!wanted) return;
    const key = JSON.stringify(wanted.query);
    if (this.shown?.key === key) {
      this.shown.at = wanted.at; // the same map, reached from another instant
      this.redraw();
      return;
    }
    this.state = 'computing';
    this.text.computing(wanted.at, this.result);
    if (this.pendingKey === key) return; // asked already: that answer draws it
    this.pendingKey = key;
    const answer = await this.requestMap(wanted.query);
    if (this.pendingKey === key) this.pendingKey = null;
    if (answer.superseded) return;
    // A newer query may be waiting behind this one: only the map still wanted is drawn.
    const now = this.scenario.engine === 'one-d' ? this.wanted() : null;
    if (!now || JSON.stringify(now.query) !== key) return;
    if (answer.error) {
      this.shown = null;
      this.showMessage(`The operability map could not be computed at ${atText(now.at)}: ${answer.error}.`);
      return;
    }
    this.computations += 1;
    this.timings = [...this.timings, answer.ok.mapMs].slice(-50);
    this.shown = { key, query: wanted.query, at: now.at, map: answer.ok.map, mapMs: answer.ok.mapMs };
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

  draw() {
    if (!this.shown || !this.result || this.scenario.engine !== 'one-d') return;
    const wanted = this.wanted();
    if (!wanted || JSON.stringify(wanted.query) !== this.shown.key) return; // its map is on its way
    const report = this.pathsReport();
    if (!report) return; // asked for: their answer draws the map
    this.state = 'shown';
    this.message.hidden = true;
    this.figure.hidden = false;
    const { at, mapMs } = this.shown;
    const map = planeOf(this.shown.map);
    const { trim: t } = this.result;
    const trim = { x: map.kind === 'alpha' ? t.alpha_deg : t.phi2, phi1: t.phi1 };
    const paths = this.result.runs.map((run, k) => pathOf(run, report.paths[k], map.plane));
    const instant = instantMarks(this.result.runs, this.instant.sample, paths, map.plane);
    const view = this.viewPicker.value === 'whole' ? wholeView(map) : viewAround(map, paths, trim);
    const { geometry, scale } = this.painter.paint({ map, view, trim, paths, instant });
    this.scale = scale;
    const first = this.text.fill({ map, at, mapMs, trim, trimBoundary: report.trim, paths, instant, result: this.result });
    const over = map.kind === 'alpha' ? 'angle of attack' : 'stage-2 fuel';
    this.painter.describe(`Operability map: safety margin over ${over} and stage-1 fuel. ${first}`);
    this.drawn = {
      generation: this.generation, plane: map.kind, view, trim, geometry,
      paths: paths.map(({ model, x, phi1, firstAbove }) => ({ model, x, phi1, firstAbove })),
      instant,
    };
  }

  /**
   * The core's paths of the result shown against the map shown, or null after asking for them
   * (the answer redraws).
   */
  pathsReport() {
    const { key } = this.shown;
    const generation = this.generation;
    if (this.paths?.key === key && this.paths.generation === generation) return this.paths.report;
    const asked = `${key}#${generation}`;
    if (this.pendingPaths !== asked) {
      this.pendingPaths = asked;
      this.state = 'computing';
      this.askPaths(key, generation, asked).catch((error) => this.failed(error));
    }
    return null;
  }

  async askPaths(key, generation, asked) {
    const answer = await this.requestPaths(this.shown.map.boundary);
    if (this.pendingPaths === asked) this.pendingPaths = null;
    if (answer.superseded || answer.stale) return; // a newer map or result asks again
    if (this.shown?.key !== key || this.generation !== generation) return;
    if (answer.error) {
      this.showMessage(`The runs' paths on the operability map could not be computed: ${answer.error}.`);
      return;
    }
    this.paths = { key, generation, report: answer.ok };
    this.redraw();
  }

  /** The margin and mode of the cell under the pointer, and the boundary at its x. */
  showReadout(event) {
    if (!event || this.state !== 'shown') {
      this.text.showReadout(null, null);
      return;
    }
    const rect = this.canvas.getBoundingClientRect();
    this.text.showReadout(this.scale, { x: event.clientX - rect.left, y: event.clientY - rect.top });
  }
}
