// The ensemble's tables, from the core's aggregates (the numbers `aeroprop ensemble` prints):
// p(unstart) with its 95 % Wilson interval and each outcome's percentiles 5/50/95, coupled
// beside uncoupled; Spearman's rank correlation of each dispersed input with each outcome (a
// Monte Carlo); and the runs, each with a button that opens it in the main view.
import { dataRow } from '../dom.js';
import { replaceChildren } from '../helpers.js';
import { formatNumber } from '../models.js';
import { MODELS } from './plots.js';

/** Rows the runs table shows at most (the CSV has them all). */
const MAX_RUN_ROWS = 200;

function headRow(texts) {
  const row = document.createElement('tr');
  for (const text of texts) {
    // An empty corner or a column of buttons has no header to announce: a plain cell.
    const cell = document.createElement(text ? 'th' : 'td');
    if (text) cell.scope = 'col';
    cell.textContent = text;
    row.append(cell);
  }
  return row;
}

/** A 95 % interval; null (no run with outcomes for the model) is shown as a dash. */
const interval = (ci) => (ci ? `[${formatNumber(ci[0], 3)}, ${formatNumber(ci[1], 3)}]` : formatNumber(null));

/** The aggregates table: one row per figure, a column per model. */
export function aggregatesTable(table, aggregates, outcomes) {
  const models = MODELS.filter((m) => aggregates[m]);
  const rows = [];
  const row = (label, cell, name) => {
    const r = dataRow([label, ...models.map((m) => cell(aggregates[m]))]);
    if (name) r.dataset.row = name;
    rows.push(r);
  };
  row('runs (failed)', (a) => `${a.runs} (${a.failed_runs})`, 'runs');
  row('unstarted', (a) => String(a.unstarted), 'unstarted');
  row('p(unstart) [95 % Wilson]', (a) => `${formatNumber(a.p_unstart, 3)} ${interval(a.p_unstart_ci95)}`, 'p_unstart');
  for (const o of outcomes) {
    const unit = o.unit && o.unit !== '1' ? ` (${o.unit})` : '';
    row(`${o.symbol}${unit}: p5 / p50 / p95`, (a) => {
      const p = a.percentiles[o.name];
      return p ? ['5', '50', '95'].map((k) => formatNumber(p[k], 4)).join(' / ') : '–';
    }, o.name);
  }
  replaceChildren(table.tHead ?? table.createTHead(), [headRow(['', ...models])]);
  replaceChildren(table.tBodies[0] ?? table.createTBody(), rows);
}

/** Rank correlations: a row per input and model, a column per outcome (and unstarted). */
export function correlationsTable(table, aggregates, outcomes) {
  const names = [...outcomes.map((o) => o.name), 'unstarted'];
  const rows = [];
  for (const model of MODELS.filter((m) => aggregates[m])) {
    for (const [input, rhos] of Object.entries(aggregates[model].rank_correlations)) {
      const r = dataRow([input, model, ...names.map((n) => formatNumber(rhos[n], 3))]);
      r.dataset.input = input;
      r.dataset.model = model;
      rows.push(r);
    }
  }
  replaceChildren(table.tHead ?? table.createTHead(), [headRow(['input', 'model', ...outcomes.map((o) => o.symbol), 'unstarted'])]);
  replaceChildren(table.tBodies[0] ?? table.createTBody(), rows);
  return rows.length;
}

/** The first MAX_RUN_ROWS runs: index, inputs, each model's unstart and least margin, Open. */
export function runsTable(table, records, onPick) {
  const inputs = Object.keys(records[0]?.inputs ?? {});
  const models = MODELS.filter((m) => records.some((r) => r.outcomes?.[m]));
  const rows = records.slice(0, MAX_RUN_ROWS).map((r) => {
    const cells = [String(r.index), ...inputs.map((p) => formatNumber(r.inputs[p], 6))];
    for (const m of models) {
      const o = r.outcomes?.[m];
      cells.push(o ? (o.unstarted ? 'unstarted' : 'started') : (r.error ?? '–'), formatNumber(o?.min_margin, 4));
    }
    const row = dataRow(cells);
    row.dataset.index = String(r.index);
    const open = document.createElement('button');
    open.type = 'button';
    open.textContent = 'Open';
    open.setAttribute('aria-label', `Open run ${r.index} in the main view`);
    open.addEventListener('click', () => onPick(r.index));
    const td = document.createElement('td');
    td.append(open);
    row.append(td);
    return row;
  });
  const heads = ['run', ...inputs, ...models.flatMap((m) => [`${m}`, `${m} min margin`]), ''];
  replaceChildren(table.tHead ?? table.createTHead(), [headRow(heads)]);
  replaceChildren(table.tBodies[0] ?? table.createTBody(), rows);
  return records.length > MAX_RUN_ROWS ? `the first ${MAX_RUN_ROWS} of ${records.length} runs (the CSV has them all)` : `${records.length} runs`;
}
