// The ensemble panel: the spec editor (spec-editor.js), Run / Cancel over a pool of Web Workers
// (pool.js) with a progress bar, then the core's aggregates and bands drawn (plots.js, map.js,
// tables.js). A run clicked in a plot or the runs table opens in the main view as a scenario;
// the CSV export is the core's (`aeroprop ensemble --format csv`). The spec travels in share
// links (../app.js, ../share.js); a link restores the spec and never starts the runs by itself:
// even a small ensemble would compete with the main view's first run, and the panel says how
// many runs pressing Run costs.
//
// After each ensemble, `window.__aeropropEnsembleStats` holds { runs, workers, wallMs,
// runMsSum, overheadMs, firstProgressMs } (the benchmark reads it): wallMs from Run to the
// last plot drawn, runMsSum the time inside the core's runs summed over workers, overheadMs
// what the wall time has beyond the runs' share per worker (spec, module instances, transfer,
// aggregation, bands, drawing, and workers idle at the end).
import { EnsemblePool, defaultWorkerCount, MAX_WORKERS } from './pool.js';
import { EnsembleSpecEditor, MAIN_BASE } from './spec-editor.js';
import { drawCdf, drawFans, drawVersus } from './plots.js';
import { drawMap } from './map.js';
import { aggregatesTable, correlationsTable, runsTable } from './tables.js';
import { fieldLabel, numericFields } from './fields.js';
import { replaceChildren } from '../helpers.js';

/** Runs whose traces enter the fan charts: the first 2000 (26 MB of traces), plenty for 5 % tails. */
const MAX_TRACED_RUNS = 2000;
const LINK_DEBOUNCE_MS = 300;

export class EnsembleView {
  /**
   * `mainScenario()` the main editor's scenario object (null while invalid); `presets`
   * {name: JSON}; `columns` the core's result columns; `openScenario(json, note)` loads a
   * normalised scenario into the main view; `onSpecChange(specText)` keeps the share link;
   * `download(name, text, type)` saves a file.
   */
  constructor(section, { mainScenario, presets, columns, openScenario, onSpecChange, download }) {
    this.section = section;
    this.columns = columns;
    this.openScenario = openScenario;
    this.onSpecChange = onSpecChange;
    this.download = download;
    this.mainScenario = mainScenario;
    this.presets = presets;
    this.$ = (id) => section.querySelector(`#${id}`);
    this.pool = new EnsemblePool();
    this.editor = new EnsembleSpecEditor(section, { mainScenario, presets, onChange: (text) => this.specEdited(text) });
    this.state = 'idle'; // 'idle' | 'running' | 'done' | 'cancelled' | 'error'
    this.generation = 0;
    this.result = null;
    this.drawn = {};
    this.stats = null;
    this.linkTimer = null;
    this.wire();
  }

  useSchema(schema) {
    this.schema = schema;
    this.editor.useSchema(schema);
  }

  /** The main view shows a new scenario: a spec based on it lists that scenario's fields. */
  mainScenarioChanged() {
    if (this.editor.state.base === MAIN_BASE && this.state !== 'running') this.editor.render();
  }

  /** Restores a spec from a share link (checked by the core first); never runs it. */
  async restore(specJson) {
    const checked = await this.pool.request('prepare', { spec: specJson });
    if (checked.error) {
      this.showMessage(`The ensemble spec in this link could not be opened: ${checked.error}.`, checked.field);
      return false;
    }
    this.editor.load(JSON.parse(specJson));
    this.section.querySelector('details.ensemble-editor')?.setAttribute('open', '');
    this.setStatus(`Spec restored from the link: ${checked.ok.totalRuns} runs. Press Run to run them.`);
    return true;
  }

  wire() {
    const workers = this.$('ens-workers');
    workers.max = String(MAX_WORKERS);
    workers.value = String(defaultWorkerCount());
    this.$('ens-run').addEventListener('click', () => this.run());
    this.$('ens-cancel').addEventListener('click', () => this.cancel());
    this.$('ens-export-csv').addEventListener('click', () => this.exportCsv());
    this.$('ens-apply-json').addEventListener('click', () => this.applyJson());
    this.$('ens-open-index').addEventListener('click', () => this.open(Number(this.$('ens-index').value)));
    for (const id of ['ens-outcome', 'ens-input', 'ens-map-model']) this.$(id).addEventListener('change', () => this.drawChoices());
    // The workers load their module while the user is still editing the spec, not after Run.
    this.section.addEventListener('focusin', () => this.warm(), { once: true });
    this.section.addEventListener('pointerenter', () => this.warm(), { once: true });
  }

  warm() {
    if (this.state !== 'running' && this.pool.workers.length === 0) this.pool.warm(this.workerCount());
  }

  workerCount() {
    const n = Math.round(Number(this.$('ens-workers').value));
    return Number.isFinite(n) ? Math.max(1, Math.min(MAX_WORKERS, n)) : defaultWorkerCount();
  }

  specEdited(text) {
    this.hideMessage();
    clearTimeout(this.linkTimer);
    this.linkTimer = setTimeout(() => this.onSpecChange(text), LINK_DEBOUNCE_MS);
  }

  /** The JSON box's spec, checked by the core, then shown in the form (which runs it). */
  async applyJson() {
    await this.checkAndApply(this.$('ens-json').value);
    this.applications = (this.applications ?? 0) + 1; // for tests: an apply is answered
  }

  async checkAndApply(text) {
    try {
      JSON.parse(text);
    } catch (e) {
      this.showMessage(`The spec is not JSON: ${e.message}.`);
      return;
    }
    const checked = await this.pool.request('prepare', { spec: text });
    if (checked.error) {
      this.showMessage(`The spec is not valid: ${checked.error}.`, checked.field);
      return;
    }
    this.editor.load(JSON.parse(text));
    this.specEdited(this.editor.specText());
    this.setStatus(`Spec applied: ${checked.ok.totalRuns} runs.`);
  }

  async run() {
    const specText = this.editor.specText();
    if (!specText) {
      this.showMessage('The scenario in the main editor is not valid: fix it there, or pick a preset as the base.');
      return;
    }
    this.hideMessage();
    const generation = ++this.generation;
    const started = performance.now();
    this.setRunning(true);
    this.setProgress(0, 0, 0);
    this.noteResults(this.result ? 'These are the previous ensemble\'s results, shown until this one is done.' : '');
    const count = this.workerCount();
    const ran = await this.pool.run(specText, {
      count, maxTracedRuns: MAX_TRACED_RUNS, onProgress: ({ done, total, elapsedMs }) => this.setProgress(done, total, elapsedMs),
    });
    if (generation !== this.generation) return; // cancelled, or a newer run started
    if (ran.cancelled || ran.error) {
      this.setRunning(false);
      this.state = ran.error ? 'error' : 'cancelled';
      if (ran.error) this.showMessage(`The ensemble could not run: ${ran.error}.`, ran.field);
      if (ran.error && this.result) this.noteResults('The results below are the previous ensemble\'s, not of the spec above (which could not run).');
      return;
    }
    await this.finish(specText, ran, started, generation);
  }

  /** The aggregates and bands from the core, then every plot and table, then the stats. */
  async finish(specText, ran, started, generation) {
    const { records, traces, tracedRuns, plan, stats } = ran;
    const [aggregates, bands] = await Promise.all([
      this.pool.request('aggregates', { records }),
      tracedRuns ? this.pool.request('bands', { traces, runs: tracedRuns }, [traces.buffer]) : { ok: null },
    ]);
    if (generation !== this.generation) return;
    this.setRunning(false);
    const failed = aggregates.error ? aggregates : bands.error ? bands : null;
    if (failed) {
      this.state = 'error';
      this.showMessage(`The ensemble's results could not be computed: ${failed.error}.`);
      return;
    }
    const spec = JSON.parse(specText);
    this.result = { specText, spec, records, aggregates: aggregates.ok, bands: bands.ok, plan, tracedRuns };
    try {
      this.drawAll();
    } catch (error) {
      console.error(error);
      this.state = 'error';
      this.showMessage(`The ensemble ran, but its results could not be drawn: ${error}.`);
      return;
    }
    const wallMs = performance.now() - started;
    this.stats = {
      runs: stats.runs, workers: stats.workers, wallMs, runMsSum: stats.runMsSum,
      overheadMs: wallMs - stats.runMsSum / stats.workers, firstProgressMs: stats.firstProgressMs,
    };
    window.__aeropropEnsembleStats = { ...this.stats };
    this.state = 'done';
    this.$('ens-export-csv').disabled = false;
    const rate = stats.runs / (wallMs / 1000);
    this.setStatus(`${stats.runs} runs in ${(wallMs / 1000).toFixed(1)} s on ${stats.workers} worker${stats.workers > 1 ? 's' : ''}, ${rate.toFixed(0)} runs/s.`);
  }

  cancel() {
    if (this.state !== 'running') return;
    const started = performance.now();
    this.generation += 1;
    this.pool.cancel();
    this.setRunning(false);
    this.state = 'cancelled';
    this.cancelMs = performance.now() - started;
    const runs = `${this.progress?.done ?? 0} of ${this.progress?.total ?? '?'} runs`;
    this.$('ens-progress-text').textContent = `cancelled after ${runs}`;
    this.setStatus(`Cancelled after ${runs}; the workers were stopped (new ones start on the next Run).`);
    if (this.result) {
      this.noteResults(`Cancelled: the results below are the previous ensemble's (${this.result.records.length} runs of the spec it ran), not of the spec above.`);
    }
  }

  /** A note over the results shown (empty: none), saying when they are not the spec's. */
  noteResults(text) {
    const note = this.$('ens-results-note');
    note.textContent = text;
    note.hidden = !text;
  }

  /** Opens run `index` of the ensemble shown in the main view. */
  async open(index) {
    if (!this.result) return;
    const answer = await this.pool.request('scenario', { spec: this.result.specText, index });
    if (answer.error) {
      this.showMessage(`Run ${index} could not be opened: ${answer.error}.`, answer.field);
      return;
    }
    this.opened = index;
    this.openScenario(answer.ok, `run ${index} of the ensemble`);
  }

  async exportCsv() {
    if (!this.result) return;
    const answer = await this.pool.request('csv', { records: this.result.records });
    if (answer.error) {
      this.showMessage(`Could not export the CSV: ${answer.error}.`);
      return;
    }
    this.download('aeroprop-ensemble.csv', `${answer.ok}\n`, 'text/csv');
  }

  // --- drawing ---

  drawAll() {
    const { aggregates, bands, plan, records, spec } = this.result;
    this.$('ens-results').hidden = false;
    this.noteResults('');
    aggregatesTable(this.$('ens-aggregates'), aggregates, plan.outcomes);
    const correlated = spec.monte_carlo ? correlationsTable(this.$('ens-correlations'), aggregates, plan.outcomes) : 0;
    this.$('ens-correlations-block').hidden = correlated === 0;
    this.$('ens-runs-note').textContent = runsTable(this.$('ens-runs-table'), records, (i) => this.open(i));
    this.$('ens-index').max = String(records.length - 1);
    this.drawn = {};
    if (bands) this.drawn.fans = drawFans(this.$('ens-fans'), bands, this.columns, this.result.tracedRuns);
    this.fillChoices();
    this.drawChoices();
  }

  /** The outcome and input pickers for the ensemble shown. */
  fillChoices() {
    const { plan, spec } = this.result;
    const outcome = this.$('ens-outcome');
    const keep = outcome.value || 'min_margin';
    replaceChildren(outcome, plan.outcomes.map((o) => new Option(`${o.symbol} — ${o.description}`, o.name)));
    outcome.value = plan.outcomes.some((o) => o.name === keep) ? keep : plan.outcomes[0].name;
    const paths = spec.sweep ? spec.sweep.map((a) => a.path) : spec.monte_carlo.dispersions.map((d) => d.path);
    const fields = new Map(numericFields(this.schema, this.baseOf(spec) ?? {}).map((f) => [f.path, f]));
    replaceChildren(this.$('ens-input'), paths.map((p) => new Option(fields.has(p) ? fieldLabel(fields.get(p)) : p, p)));
    this.$('ens-input-label').hidden = paths.length < 2 || spec.sweep?.length === 2;
    this.$('ens-map-model-label').hidden = spec.sweep?.length !== 2;
  }

  /** The spec's base scenario (a preset's, by name), for the fields' schema titles. */
  baseOf(spec) {
    if (!spec.base.preset) return spec.base;
    const json = this.presets?.[spec.base.preset];
    return json ? JSON.parse(json) : null;
  }

  /** An input path's axis label: the schema's title and unit, the path in brackets. */
  inputLabel(path) {
    const field = numericFields(this.schema, this.baseOf(this.result.spec) ?? {}).find((f) => f.path === path);
    if (!field) return path;
    return `${field.title}${field.unit ? ` (${field.unit})` : ''} [${path}]`;
  }

  drawChoices() {
    if (!this.result) return;
    const { plan, records, spec } = this.result;
    const outcome = plan.outcomes.find((o) => o.name === this.$('ens-outcome').value) ?? plan.outcomes[0];
    this.drawn.cdf = drawCdf(this.$('ens-cdf'), records, outcome);
    const twoD = spec.sweep?.length === 2;
    this.$('ens-map-figure').hidden = !twoD;
    this.$('ens-versus').hidden = twoD;
    const onPick = (i) => this.open(i);
    if (twoD) {
      const labels = spec.sweep.map((axis) => this.inputLabel(axis.path));
      this.drawn.map = drawMap(this.$('ens-map'), records, { axes: spec.sweep, labels, model: this.$('ens-map-model').value, outcome, onPick });
      this.drawn.versus = null;
    } else {
      const input = { path: this.$('ens-input').value, unit: '' };
      const inputLabel = this.inputLabel(input.path);
      this.drawn.versus = drawVersus(this.$('ens-versus'), records, { input, inputLabel, outcome, line: Boolean(spec.sweep), onPick });
      this.drawn.map = null;
    }
  }

  // --- status ---

  setRunning(running) {
    this.state = running ? 'running' : this.state;
    this.$('ens-run').disabled = running;
    this.$('ens-cancel').disabled = !running;
    this.$('ens-export-csv').disabled = running || !this.result;
    this.$('ens-progress-row').hidden = !running && !this.progress;
    if (running) this.setStatus('starting the workers…', 'busy');
  }

  setProgress(done, total, elapsedMs) {
    this.progress = { done, total, elapsedMs };
    const bar = this.$('ens-progress');
    bar.max = Math.max(1, total);
    bar.value = done;
    const rate = elapsedMs > 0 ? done / (elapsedMs / 1000) : 0;
    const left = rate > 0 ? (total - done) / rate : NaN;
    this.$('ens-progress-text').textContent = total
      ? `${done} of ${total} runs, ${rate.toFixed(1)} runs/s, ${Number.isFinite(left) ? `${left.toFixed(1)} s left` : '…'}`
      : 'preparing the spec in each worker…';
    if (total) this.setStatus(`running: ${done} of ${total}`, 'busy');
  }

  setStatus(text, kind = '') {
    const status = this.$('ens-status');
    status.textContent = text;
    status.className = `status ${kind}`;
  }

  showMessage(text, field) {
    const message = this.$('ens-message');
    message.textContent = text;
    message.hidden = false;
    this.editor.markField(field);
    this.setStatus('');
  }

  hideMessage() {
    this.$('ens-message').hidden = true;
    this.editor.markField(null);
  }

  /** What the panel shows, for tests and the benchmark (plain data, copies). */
  exposed() {
    return structuredClone({
      state: this.state, generation: this.generation, message: this.$('ens-message').hidden ? null : this.$('ens-message').textContent,
      status: this.$('ens-status').textContent, progress: this.progress ?? null, stats: this.stats, cancelMs: this.cancelMs ?? null,
      specText: this.editor.specText(), opened: this.opened ?? null, applications: this.applications ?? 0,
      records: this.result?.records ?? null, aggregates: this.result?.aggregates ?? null,
      drawn: this.drawn, workers: this.pool.workers.length,
    });
  }
}
