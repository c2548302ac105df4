// The flight corridor panel: where the vehicle trims over (flight Mach, dynamic pressure), as
// `aeroprop corridor` maps it (docs/corridor.md), with each run's trajectory (Mach, q) through
// it and the shared instant (instant.js) marked on each.
//
// Where it is computed. The default corridor costs about 1.4 s of CPU natively and several
// seconds in wasm, so it is computed in a Web Worker of its own: an ensemble pool
// (ensemble/pool.js) of one worker (ensemble/worker.js, its `corridor` request), not the
// simulation worker, which would hold every re-run of an edit behind it, nor the ensemble
// panel's pool, whose Cancel terminates its workers and whose runs would queue behind it.
// A corridor no longer wanted (the scenario's engine or atmosphere changed while it was being
// computed) is given up by terminating that worker, as the ensemble's Cancel does.
//
// The panel is a disclosure, closed by default: the corridor is computed when it is opened and
// again when the scenario's engine, atmosphere or their parameters change (its query is made
// of those alone: level flight, the default axes). The trajectories follow each result: the
// core's `corridorPaths` of the simulation held by the simulation worker (worker.js).
import { EnsemblePool } from './ensemble/pool.js';
import { boundarySegments, cellAt, instantMarks, isoLines, planeOf, trajectoryOf, viewOf } from './corridor/geometry.js';
import { CorridorPainter, cellValue } from './corridor/painter.js';
import { cellText, fillLegend, READOUT_HINT, summarySentences } from './corridor/text.js';

/** How often the "computing" line counts the seconds. */
const TICK_MS = 250;
const ARROWS = { ArrowLeft: [0, -1], ArrowRight: [0, 1], ArrowUp: [1, 0], ArrowDown: [-1, 0] };

/** The corridor query of a scenario: its engine and atmosphere (api::CorridorQuery). */
export function corridorQuery(scenario) {
  const query = {};
  for (const field of ['engine', 'engine_params', 'atmosphere', 'atmosphere_params']) {
    if (scenario[field] !== undefined) query[field] = scenario[field];
  }
  return query;
}

export class CorridorView {
  /**
   * `requestPaths()` resolves to the simulation worker's answer about the result shown
   * ({ ok: paths } | { error } | { stale }); `instant` the page's SelectedInstant;
   * `download(name, text, type)` saves a file.
   */
  constructor(section, { requestPaths, instant, download }) {
    const $ = (selector) => section.querySelector(selector);
    this.requestPaths = requestPaths;
    this.instant = instant;
    this.download = download;
    this.details = $('#corridor-details');
    this.valuePicker = $('#corridor-value');
    this.exportButton = $('#corridor-export-csv');
    this.status = $('#corridor-status');
    this.message = $('#corridor-message');
    this.figure = $('#corridor-figure');
    this.host = $('#corridor-host');
    this.canvas = $('#corridor-canvas');
    this.legend = $('#corridor-legend');
    this.readout = $('#corridor-readout');
    this.summary = $('#corridor-summary');
    this.painter = new CorridorPainter(this.canvas, this.host);
    this.pool = new EnsemblePool();
    this.scenario = null;
    this.result = null;
    this.generation = 0;
    this.state = 'closed'; // 'closed' | 'computing' | 'shown' | 'message'
    this.shown = null; // { key, query, report, corridorMs, wallMs } of the corridor drawn
    this.computing = null; // { key, startedAt, timer }
    this.computations = 0;
    this.paths = null; // { generation, paths } | { generation, error }
    this.pathsAsked = null; // the generation whose paths are asked for
    this.scale = null;
    this.pointer = null;
    this.selected = null; // the cell the keyboard chose, { i, j }
    this.drawn = null;
    this.wire();
  }

  wire() {
    this.details.addEventListener('toggle', () => { if (this.details.open) this.refresh(); });
    this.valuePicker.addEventListener('change', () => this.redraw());
    this.exportButton.addEventListener('click', () => this.exportCsv());
    this.canvas.addEventListener('pointermove', (event) => this.pointAt(event));
    this.canvas.addEventListener('pointerleave', () => this.pointAt(null));
    this.canvas.addEventListener('keydown', (event) => this.key(event));
    this.canvas.addEventListener('focus', () => {
      if (!this.selected && this.shown) this.select({ i: 0, j: 0 });
    });
    this.instant.subscribe(() => this.redraw());
    new ResizeObserver(() => { if (this.host.clientWidth > 0) this.redraw(); }).observe(this.host);
  }

  /** A new result and its scenario (`generation` counts results shown). */
  update(result, scenario, generation) {
    this.result = result;
    this.scenario = scenario;
    this.generation = generation;
    if (this.details.open) this.refresh();
  }

  /** What the panel shows, for tests and the curious (a copy). */
  exposed() {
    return structuredClone({
      open: this.details.open,
      state: this.state,
      message: this.state === 'message' ? this.message.textContent : null,
      status: this.status.textContent,
      computations: this.computations,
      query: this.shown?.query ?? null,
      corridorMs: this.shown?.corridorMs ?? null,
      wallMs: this.shown?.wallMs ?? null,
      report: this.shown?.report ?? null,
      paths: this.paths?.generation === this.generation ? this.paths.paths ?? null : null,
      drawn: this.drawn,
      readout: this.readout.textContent,
      summary: this.summary.textContent,
    });
  }

  showMessage(text) {
    this.state = 'message';
    this.message.textContent = text;
    this.message.hidden = false;
    this.figure.hidden = true;
    this.drawn = { generation: this.generation, message: text };
  }

  // --- computing ---

  /** Computes the corridor wanted (if it is not the one shown) and asks for the runs' trajectories. */
  refresh() {
    if (!this.scenario || !this.details.open) return;
    const query = corridorQuery(this.scenario);
    const key = JSON.stringify(query);
    if (this.shown?.key !== key && this.computing?.key !== key) this.compute(query, key);
    if (this.pathsAsked !== this.generation) this.askPaths();
    this.redraw();
  }

  async compute(query, key) {
    if (this.computing) {
      clearInterval(this.computing.timer);
      this.pool.cancel(); // the corridor in flight is no longer wanted
    }
    const startedAt = performance.now();
    const timer = setInterval(() => this.sayComputing(), TICK_MS);
    this.computing = { key, startedAt, timer };
    this.state = 'computing';
    this.sayComputing();
    const answer = await this.pool.request('corridor', { query: key });
    if (this.computing?.key !== key) return; // replaced by a newer one
    clearInterval(timer);
    this.computing = null;
    if (answer.cancelled) return;
    if (answer.error) {
      this.shown = null;
      this.exportButton.disabled = true;
      this.status.textContent = '';
      this.showMessage(`The flight corridor could not be computed: ${answer.error}.`);
      return;
    }
    this.computations += 1;
    const wallMs = performance.now() - startedAt;
    this.shown = { key, query, report: answer.ok.report, corridorMs: answer.ok.corridorMs, wallMs };
    this.exportButton.disabled = false;
    this.status.textContent = `Computed in a worker in ${(wallMs / 1000).toFixed(1)} s (${(answer.ok.corridorMs / 1000).toFixed(1)} s in the core).`;
    this.redraw();
  }

  sayComputing() {
    if (!this.computing) return;
    const s = (performance.now() - this.computing.startedAt) / 1000;
    this.status.textContent = `Computing the corridor in a worker… ${s.toFixed(1)} s (a few seconds: each cell is a trim and some seventeen more; the rest of the page stays usable).`;
  }

  async askPaths() {
    const generation = this.generation;
    this.pathsAsked = generation;
    const answer = await this.requestPaths();
    if (answer.stale || answer.superseded || generation !== this.generation) return;
    this.paths = answer.error ? { generation, error: answer.error } : { generation, paths: answer.ok };
    this.redraw();
  }

  async exportCsv() {
    if (!this.shown) return;
    const answer = await this.pool.request('corridorCsv', { query: this.shown.key });
    if (answer.error) {
      this.showMessage(`The corridor's CSV could not be made: ${answer.error}.`);
      return;
    }
    if (answer.ok !== undefined) this.download('aeroprop-corridor.csv', answer.ok, 'text/csv');
  }

  // --- drawing ---

  redraw() {
    try {
      this.draw();
    } catch (error) {
      console.error(error);
      this.showMessage(`The flight corridor could not be drawn: ${error}.`);
    }
  }

  draw() {
    if (!this.details.open || !this.shown) return;
    this.figure.hidden = false; // before measuring the host: hidden, it has no width
    if (this.host.clientWidth === 0) return; // the phone's other pane: drawn when shown
    const plane = planeOf(this.shown.report);
    const choice = this.valuePicker.value;
    const values = plane.report.cells.flat().filter((c) => c.trimmable).map((c) => cellValue(c, choice)).filter((v) => v !== null);
    const range = values.length ? [Math.min(...values), Math.max(...values)] : [0, 1];
    const current = this.paths?.generation === this.generation ? this.paths : null;
    const paths = current?.paths ?? [];
    const trajectories = paths.map((path) => trajectoryOf(path, plane));
    const instant = instantMarks(paths, trajectories, this.instant.sample);
    if (!this.computing) this.state = 'shown';
    this.message.hidden = !current?.error;
    if (current?.error) this.message.textContent = `The runs' trajectories could not be computed: ${current.error}.`;
    const segments = boundarySegments(plane);
    const iso = isoLines(plane);
    const { geometry, scale } = this.painter.paint({
      plane, view: viewOf(plane), choice, range, segments, iso, trajectories, instant, selected: this.selected,
    });
    this.scale = scale;
    fillLegend(this.legend, { plane, choice, runs: paths.map((p) => p.model), instant });
    const sentences = summarySentences(plane, this.shown.corridorMs, instant);
    this.summary.textContent = sentences.join(' ');
    this.painter.describe(sentences[0]);
    this.showReadout();
    this.drawn = {
      generation: current ? this.generation : null, choice, geometry, segments, iso: iso.map((l) => l.label),
      trajectories: trajectories.map(({ model, x, y }) => ({ model, points: x.length, first: [x[0], y[0]], last: [x[x.length - 1], y[y.length - 1]] })),
      instant,
    };
  }

  // --- the readout ---

  pointAt(event) {
    const rect = this.canvas.getBoundingClientRect();
    this.pointer = event ? { x: event.clientX - rect.left, y: event.clientY - rect.top } : null;
    this.showReadout();
  }

  key(event) {
    const move = ARROWS[event.key];
    if (!move || !this.shown) return;
    event.preventDefault();
    const { cells } = this.shown.report;
    const { i, j } = this.selected ?? { i: 0, j: 0 };
    this.select({
      i: Math.max(0, Math.min(cells.length - 1, i + move[0])),
      j: Math.max(0, Math.min(cells[0].length - 1, j + move[1])),
    });
  }

  select(cell) {
    this.selected = cell;
    this.redraw();
  }

  /** The cell under the pointer, else the one the keyboard chose, in words. */
  showReadout() {
    const report = this.shown?.report;
    const under = this.pointer && this.scale ? cellAt(this.scale, this.pointer.x, this.pointer.y) : null;
    const cell = under ?? this.selected;
    this.readout.textContent = report && cell ? cellText(report.cells[cell.i][cell.j], report.margin_min) : READOUT_HINT;
  }
}
