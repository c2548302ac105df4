// Inside the engine: static pressure, Mach number and temperature along the duct at one
// instant for every model, with the isolator, the injection stations, each model's shock
// train and thermal throat marked. The instant is the time plots' cursor or the slider; the
// profiles are rebuilt by the core on request (worker.js keeps the simulation), those at a new
// result's instant come with it.
import uPlot from './vendor/uPlot.esm.js';
import { replaceChildren } from './helpers.js';
import { formatNumber, modelDash, modelStyle } from './models.js';
import { canvasPlugin, keyboardLegend, styledLegend, updateChart } from './plot-helpers.js';

const PROFILE_CHARTS = [
  { key: 'pressure', title: 'Static pressure', unit: 'kPa', lines: [{ column: 'p_Pa', label: 'p', factor: 1e-3 }] },
  { key: 'mach', title: 'Mach number', unit: '–', lines: [{ column: 'mach', label: 'M' }] },
  {
    key: 'temperature', title: 'Static and total temperature', unit: 'K',
    lines: [{ column: 'T_K', label: 'T' }, { column: 'Tt_K', label: 'Tt', variant: 1 }],
  },
];

const CHART_HEIGHT = 210;
/** The shock-train bars' spacing along the bottom (CSS px): a line of their 10.5 px labels. */
const SHOCK_TRAIN_ROW = 14;
const STATION_COLOUR = '#4b5563';
const ISOLATOR_FILL = 'rgba(107, 114, 128, 0.10)';
const REGION_SHORT_NAMES = { isolator: 'iso.', combustor: 'comb.', nozzle: 'nozzle' };

/** Rows of the table under the profiles: label and how to read it off one run's answer. */
const REPORT_ROWS = [
  ['t (s)', (a) => formatNumber(a.t_s, 4)],
  ['engine mode', (a) => a.report.duct.mode],
  ['safety margin', (a) => formatNumber(a.report.duct.margin, 4)],
  ['margin: length / pressure part', (a) => marginPartsText(a.report.duct.shock_train)],
  ['margin moved by 1 % of (largest three)', (a) => closureEffectsText(a.largest_closure_effects)],
  ['inlet exit Mach M2', (a) => formatNumber(a.report.inlet.m2, 4)],
  ['inlet total-pressure recovery σ', (a) => formatNumber(a.report.inlet.sigma, 4)],
  ['inside the inlet table', (a) => (a.report.inlet.in_table ? 'yes' : 'no')],
  ['shock train (m)', (a) => shockTrainText(a.report.duct.shock_train)],
  ['shock-train pressure ratio / limit', (a) => `${formatNumber(a.report.duct.shock_train.pressure_ratio, 4)} / ${formatNumber(a.report.duct.shock_train.pressure_ratio_limit, 4)}`],
  ['thermal throat x (m)', (a) => formatNumber(a.report.duct.stations.thermal_throat_m, 4)],
  ['combustor exit total temperature (K)', (a) => formatNumber(a.report.duct.combustor?.tt4_k, 5)],
  ['thrust (kN/m)', (a) => formatNumber(a.report.propulsion.thrust_n_per_m / 1e3, 5)],
  ['air mass flow (kg/(s·m))', (a) => formatNumber(a.report.propulsion.mdot_air_kg_s_per_m, 5)],
];

/** The margin's two parts, unclipped, the governing one named (docs/engine.md). */
function marginPartsText(train) {
  const parts = `${formatNumber(train.margin_length, 4)} / ${formatNumber(train.margin_pressure, 4)}`;
  return `${parts} (${train.margin_limit} governs)`;
}

/**
 * The engine parameters whose 1 % moves the margin most: how far to trust a small margin
 * (docs/engine.md, "How far to trust the margin").
 */
function closureEffectsText(effects) {
  if (!effects?.length) return '–';
  const signed = (v) => `${v >= 0 ? '+' : ''}${formatNumber(v, 2)}`;
  return effects.map((e) => `${e.name.replace('engine_params.', '')} ${signed(e.d_margin_per_percent)}`).join(', ');
}

function shockTrainText(train) {
  const extent = `${formatNumber(train.start_m, 3)} – ${formatNumber(train.end_m, 3)}`;
  // A train longer than the isolator has been expelled: the inlet is unstarted.
  return train.holds ? extent : `${extent}, expelled (length ${formatNumber(train.length_m, 3)})`;
}

export class EngineView {
  /**
   * `requestProfiles(sample)` resolves to the worker's answer for that sample:
   * { ok: [per run { sample, report, profile } | { sample, error }] } | { superseded } | { stale } | { error }.
   * `onInstantShown(sample)` follows every change of the instant, whatever moved it (the
   * cursor, the slider, a new result), so that other views can mark the same instant.
   */
  constructor(section, {
    requestProfiles, requestClosureEffects = async () => ({ stale: true }), onInstantChosen, onInstantShown = () => {}, onTimeChosen = () => {},
  }) {
    this.requestProfiles = requestProfiles;
    this.requestClosureEffects = requestClosureEffects;
    this.onInstantChosen = onInstantChosen;
    this.onInstantShown = onInstantShown;
    this.onTimeChosen = onTimeChosen;
    this.slider = section.querySelector('#instant');
    this.output = section.querySelector('#instant-output');
    this.message = section.querySelector('#engine-message');
    this.note = section.querySelector('#engine-note');
    this.chartsHost = section.querySelector('#engine-charts');
    this.table = section.querySelector('#engine-table');
    this.runs = [];
    this.shownSample = null;
    this.charts = PROFILE_CHARTS.map((spec) => this.createCard(spec));
    this.drawnMarkers = [];
    this.shown = null; // the answers drawn, per model
    this.slider.addEventListener('input', () => {
      const sample = Number(this.slider.value);
      this.showSample(sample);
      this.onInstantChosen(sample);
    });
    new ResizeObserver(() => this.resize()).observe(this.chartsHost);
  }

  /**
   * A new result, shown at `sample` (the core's choice: nearest to the instant chosen before,
   * else two thirds into the run; worker.js) with `profiles`, the worker's profiles there (as
   * `requestProfiles` answers them in `ok`).
   */
  update(result, sample, profiles) {
    this.runs = result.runs;
    const times = this.longestTimes();
    this.slider.max = String(Math.max(0, times.length - 1));
    this.shownSample = null;
    this.showSample(sample, { keepChoice: true, profiles });
  }

  /** Shows the profiles at a sample of the longest run; an error says so in the panel. */
  async showSample(sample, options = {}) {
    try {
      await this.showSampleNow(sample, options);
    } catch (error) {
      console.error(error);
      this.shownSample = null; // so that asking again tries again
      this.showMessage(`The engine profiles could not be drawn: ${error}.`);
    }
  }

  /** The profiles drawn last, per model: { model, t_s, sample, report, profile }. */
  profiles() {
    return structuredClone(this.shown ?? []);
  }

  /** Markers drawn at the last redraw, for tests: [{ kind, model?, x_m | start_m, end_m }]. */
  markers() {
    return structuredClone(this.drawnMarkers);
  }

  /** A message in place of the profiles (an engine that could not be evaluated, an error). */
  showMessage(text) {
    this.message.textContent = text;
    this.message.hidden = false;
    this.chartsHost.hidden = true;
    this.table.hidden = true;
    this.note.hidden = true;
    this.drawnMarkers = [];
    this.shown = null;
  }

  // --- internals ---

  async showSampleNow(sample, { keepChoice = false, profiles = null }) {
    const times = this.longestTimes();
    if (!times.length || sample === this.shownSample) return;
    this.shownSample = sample;
    if (!keepChoice) this.onTimeChosen(times[sample]);
    this.slider.value = String(sample);
    this.output.textContent = `t = ${times[sample].toFixed(2)} s`;
    this.onInstantShown(sample);
    const answer = profiles ? { ok: profiles } : await this.requestProfiles(sample);
    if (answer.superseded || answer.stale) return; // a newer instant or result is on its way
    if (answer.error) return this.showMessage(answer.error);
    const failed = answer.ok.find((a) => a.error);
    if (failed) return this.showMessage(sentence(failed.reason ?? failed.error));
    const answers = answer.ok.map((a, i) => ({ ...a, model: this.runs[i].model, t_s: this.runs[i].columns.t_s[a.sample] }));
    this.draw(answers);
    await this.addClosureEffects(sample, answers);
  }

  /**
   * The closure effects' row, filled once they arrive: they cost some seventy engine
   * evaluations a run, so they follow the profiles rather than hold them up, and an instant
   * moved on before they come leaves them unasked for.
   */
  async addClosureEffects(sample, answers) {
    const effects = await this.requestClosureEffects(sample);
    if (!effects.ok || sample !== this.shownSample || this.shown !== answers) return;
    answers.forEach((a, i) => { a.largest_closure_effects = effects.ok[i]?.effects; });
    this.fillTable(answers);
  }

  longestTimes() {
    return this.runs.reduce((a, run) => (run.columns.t_s.length > a.length ? run.columns.t_s : a), []);
  }

  draw(answers) {
    this.message.hidden = true;
    this.chartsHost.hidden = false;
    this.table.hidden = false;
    this.shown = answers;
    this.drawnMarkers = stationMarkers(answers);
    const signature = answers.map((a) => a.model).join('+');
    for (const chart of this.charts) {
      const tables = answers.map((a) => [a.profile.x_m,
        ...chart.spec.lines.map((line) => a.profile[line.column].map((v) => (Number.isFinite(v) ? v * (line.factor ?? 1) : null)))]);
      const data = uPlot.join(tables);
      updateChart(chart, signature, data, () => this.createChart(chart, answers, data));
    }
    this.fillTable(answers);
    const unstarted = answers.filter((a) => a.report.duct.mode === 'unstarted').map((a) => a.model);
    this.note.hidden = unstarted.length === 0;
    this.note.textContent = unstarted.length === 0 ? '' : `The ${unstarted.join(' and ')} inlet is unstarted at this `
      + 'instant. A quasi-one-dimensional model cannot resolve that flow: the core represents it by its '
      + 'consequences (the engine keeps the fractions unstart_capture_fraction of the air and '
      + 'unstart_thrust_fraction of the thrust), so the profile drawn is the started duct\'s at the same condition.';
  }

  createCard(spec) {
    const card = document.createElement('figure');
    card.className = 'chart-card';
    card.dataset.chart = `engine-${spec.key}`;
    const caption = document.createElement('figcaption');
    caption.innerHTML = '<span class="chart-title"></span> <span class="unit"></span>';
    caption.querySelector('.chart-title').textContent = spec.title;
    caption.querySelector('.unit').textContent = spec.unit === '–' ? '' : `(${spec.unit})`;
    const host = document.createElement('div');
    host.className = 'chart-host';
    card.append(caption, host);
    this.chartsHost.append(card);
    return { spec, host, uplot: null, signature: null };
  }

  createChart(chart, answers, data) {
    const series = answers.flatMap((a) => chart.spec.lines.map((line) => ({
      label: `${line.label} ${modelStyle(a.model).label}`,
      stroke: modelStyle(a.model).colour,
      dash: modelDash(a.model, line.variant ?? 0),
      width: modelStyle(a.model).width,
      points: { show: false },
      value: (u, v) => formatNumber(v, 5),
    })));
    const u = new uPlot({
      width: Math.max(200, chart.host.clientWidth),
      height: CHART_HEIGHT,
      scales: { x: { time: false } },
      axes: [{ label: 'x along the duct (m)', labelSize: 16, size: 34 }, { size: 58 }],
      series: [{ label: 'x (m)', value: (u, v) => (v == null ? '–' : v.toFixed(3)) }, ...series],
      cursor: { y: false, points: { size: 5 } },
      legend: { live: true },
      plugins: [stationPlugin(() => this.drawnMarkers)],
    }, data, chart.host);
    keyboardLegend(u); // Enter or Space on a legend entry hides or shows its line
    styledLegend(u);
    return u;
  }

  fillTable(answers) {
    const head = document.createElement('tr');
    head.innerHTML = '<th scope="col">at the instant</th>';
    for (const a of answers) {
      const th = document.createElement('th');
      th.scope = 'col';
      th.textContent = modelStyle(a.model).label;
      th.style.color = modelStyle(a.model).colour;
      head.append(th);
    }
    this.table.tHead.replaceChildren(head);
    replaceChildren(this.table.tBodies[0], REPORT_ROWS.map(([label, read]) => {
      const row = document.createElement('tr');
      const th = document.createElement('th');
      th.scope = 'row';
      th.textContent = label;
      row.append(th);
      for (const a of answers) {
        const td = document.createElement('td');
        td.textContent = read(a);
        row.append(td);
      }
      return row;
    }));
  }

  resize() {
    if (this.chartsHost.clientWidth === 0) return; // hidden: the charts keep their size until shown
    for (const chart of this.charts) {
      const width = Math.max(200, chart.host.clientWidth);
      if (chart.uplot && Math.abs(chart.uplot.width - width) > 1) chart.uplot.setSize({ width, height: CHART_HEIGHT });
    }
  }
}

/** The marks along the duct: geometry once, shock train and thermal throat per model. */
function stationMarkers(answers) {
  const stations = answers[0].report.duct.stations;
  const marks = [
    { kind: 'isolator', start_m: stations.isolator_start_m, end_m: stations.isolator_end_m, label: 'isolator' },
    { kind: 'combustor', start_m: stations.isolator_end_m, end_m: stations.combustor_end_m, label: 'combustor' },
    { kind: 'nozzle', start_m: stations.combustor_end_m, end_m: stations.nozzle_exit_m, label: 'nozzle' },
    ...stations.injectors_m.map((x, index) => ({ kind: 'injector', x_m: x, index })),
  ];
  answers.forEach((a, row) => {
    const train = a.report.duct.shock_train;
    marks.push({
      kind: 'shock-train', model: a.model, row, start_m: train.start_m, end_m: train.end_m,
      holds: train.holds, unstarted: a.report.duct.mode === 'unstarted',
    });
    const throat = a.report.duct.stations.thermal_throat_m;
    if (throat !== null && throat !== undefined) marks.push({ kind: 'thermal-throat', model: a.model, row, x_m: throat });
  });
  return marks;
}

function stationPlugin(getMarkers) {
  return canvasPlugin({
    under: (u, ctx, bbox) => {
      for (const mark of getMarkers()) {
        if (mark.kind !== 'isolator' && mark.kind !== 'shock-train') continue;
        const x0 = u.valToPos(mark.start_m, 'x', true);
        const x1 = u.valToPos(mark.end_m, 'x', true);
        ctx.fillStyle = mark.kind === 'isolator' ? ISOLATOR_FILL : modelStyle(mark.model).band;
        ctx.fillRect(x0, bbox.top, Math.max(1, x1 - x0), bbox.height);
      }
    },
    over: (u, ctx, bbox, ratio) => {
      const top = bbox.top;
      const bottom = bbox.top + bbox.height;
      ctx.font = `${10.5 * ratio}px system-ui, sans-serif`;
      ctx.textBaseline = 'top';
      for (const mark of getMarkers()) {
        if (mark.kind === 'isolator' || mark.kind === 'combustor' || mark.kind === 'nozzle') {
          // Region names centred at the top of their region, shortened or left out when the
          // region is too narrow on screen for them.
          const x0 = u.valToPos(mark.start_m, 'x', true);
          const x1 = u.valToPos(mark.end_m, 'x', true);
          const name = [mark.label, REGION_SHORT_NAMES[mark.kind]]
            .find((text) => ctx.measureText(text).width + 4 * ratio < x1 - x0);
          ctx.fillStyle = STATION_COLOUR;
          ctx.textAlign = 'center';
          if (name) ctx.fillText(name, (x0 + x1) / 2, top + 3 * ratio);
          if (mark.kind !== 'isolator') verticalLine(ctx, x0, top, bottom, STATION_COLOUR, [], ratio);
        } else if (mark.kind === 'injector') {
          const x = u.valToPos(mark.x_m, 'x', true);
          verticalLine(ctx, x, top, bottom, STATION_COLOUR, [3 * ratio, 3 * ratio], ratio);
          ctx.fillStyle = STATION_COLOUR;
          ctx.textAlign = 'left';
          ctx.fillText(`inj ${mark.index + 1}`, x + 3 * ratio, top + (16 + 11 * mark.index) * ratio);
        } else if (mark.kind === 'shock-train') {
          // A bar along the bottom per model: the train's extent, hatched when expelled; a
          // row per model, each a text line apart, its label naming the model.
          const x0 = u.valToPos(mark.start_m, 'x', true);
          const x1 = u.valToPos(mark.end_m, 'x', true);
          const y = bottom - (7 + SHOCK_TRAIN_ROW * mark.row) * ratio;
          ctx.fillStyle = modelStyle(mark.model).colour;
          ctx.fillRect(x0, y, Math.max(2 * ratio, x1 - x0), 5 * ratio);
          ctx.textAlign = 'left';
          ctx.textBaseline = 'bottom';
          const what = !mark.holds ? 'shock train expelled'
            : mark.unstarted ? 'shock train (inlet unstarted)' : 'shock train';
          const label = `${what}, ${modelStyle(mark.model).label}`;
          const width = ctx.measureText(label).width;
          // Beside the bar, or inside the plot's right edge when the bar reaches it.
          const textX = Math.min(x1 + 4 * ratio, bbox.left + bbox.width - width - 2 * ratio);
          ctx.fillText(label, Math.max(bbox.left + 2 * ratio, textX), y + 6 * ratio);
          ctx.textBaseline = 'top';
        } else if (mark.kind === 'thermal-throat') {
          const x = u.valToPos(mark.x_m, 'x', true);
          const colour = modelStyle(mark.model).colour;
          verticalLine(ctx, x, top, bottom, colour, [1.5 * ratio, 2.5 * ratio], ratio);
          ctx.fillStyle = colour;
          ctx.textAlign = 'left';
          const label = `thermal throat, ${modelStyle(mark.model).label}`;
          const width = ctx.measureText(label).width;
          const textX = x + 3 * ratio + width > bbox.left + bbox.width ? x - 3 * ratio - width : x + 3 * ratio;
          ctx.fillText(label, textX, top + (40 + 14 * mark.row) * ratio);
        }
      }
    },
  });
}

function sentence(text) {
  return `${text.charAt(0).toUpperCase()}${text.slice(1)}.`;
}

function verticalLine(ctx, x, top, bottom, colour, dash, ratio) {
  ctx.strokeStyle = colour;
  ctx.lineWidth = 1.3 * ratio;
  ctx.setLineDash(dash);
  ctx.beginPath();
  ctx.moveTo(x, top);
  ctx.lineTo(x, bottom);
  ctx.stroke();
}
