// The run at a glance, above the plots: per model, what decides whether the engine survived
// and what it cost the airframe, computed from the run's columns and events as the core sends
// them (the same definitions as the ensemble's outcomes, crate/src/ensemble/outcomes.rs, so
// that the page's summary and `aeroprop ensemble` agree): the lowest safety margin, when, and
// which limit governed it there (the `margin_limit` column); the first unstart; the final Mach
// number; the largest angle-of-attack and elevator excursions from the first sample; the time
// the elevator spent saturated (from each saturation event to its release or the run's end);
// and whether the engine protection acted (its `protection` column not `none`).
import { replaceChildren } from './helpers.js';
import { formatNumber, modelStyle } from './models.js';
import { lineKey } from './plot-helpers.js';

/** One model's summary: plain numbers (null where there is none) for the table and for tests. */
export function summariseRun(run) {
  const c = run.columns;
  const t = Array.from(c.t_s);
  const lowest = lowestMargin(c.margin, t, c.margin_limit);
  const alpha = largestExcursion(c.alpha_deg, t);
  const elevator = largestExcursion(c.delta_e_deg, t);
  const unstart = run.events.find((e) => e.kind === 'unstart');
  const protection = protectionActed(c.protection, t);
  return {
    model: run.model,
    min_margin: lowest?.value ?? null,
    min_margin_t_s: lowest?.t_s ?? null,
    margin_limit: lowest?.limit ?? null,
    first_unstart_s: unstart ? unstart.t_s : null,
    final_mach: lastFinite(c.mach),
    max_alpha_excursion_deg: alpha.value,
    max_alpha_excursion_t_s: alpha.t_s,
    max_elevator_excursion_deg: elevator.value,
    max_elevator_excursion_t_s: elevator.t_s,
    saturation_s: saturationTime(run.events, t[t.length - 1] ?? 0),
    protection_limits: protection.limits,
    protection_s: protection.seconds,
    protection_first_s: protection.first_s,
    stopped: run.stopped ?? null,
  };
}

/** The summaries of every run of a result, in the result's order. */
export function summariseResult(result) {
  return result.runs.map(summariseRun);
}

function lowestMargin(margin, t, limits) {
  let best = null;
  for (let i = 0; i < (margin?.length ?? 0); i++) {
    const m = margin[i];
    if (Number.isFinite(m) && (best === null || m < margin[best])) best = i;
  }
  if (best === null) return null;
  return { value: margin[best], t_s: t[best], limit: limits?.[best] ?? null };
}

/** The largest |v - v(first sample)| and the first time it is reached (as the ensemble's outcome). */
function largestExcursion(values, t) {
  if (!values?.length) return { value: null, t_s: null };
  const v0 = values[0];
  let value = 0;
  let at = t[0];
  for (let i = 0; i < values.length; i++) {
    const d = Math.abs(values[i] - v0);
    if (d > value) {
      value = d;
      at = t[i];
    }
  }
  return { value, t_s: at };
}

function lastFinite(values) {
  for (let i = (values?.length ?? 0) - 1; i >= 0; i--) if (Number.isFinite(values[i])) return values[i];
  return null;
}

/** The time between each elevator-saturated event and the next release (or the run's end). */
function saturationTime(events, endS) {
  let total = 0;
  let since = null;
  for (const event of events) {
    if (event.kind === 'elevator-saturated' && since === null) since = event.t_s;
    else if (event.kind === 'elevator-released' && since !== null) {
      total += event.t_s - since;
      since = null;
    }
  }
  return total + (since === null ? 0 : endS - since);
}

/** Which limits the protection held the fuel on, for how long (sample intervals) and from when. */
function protectionActed(protection, t) {
  const limits = [];
  let seconds = 0;
  let first = null;
  for (let i = 0; i < (protection?.length ?? 0); i++) {
    const limit = protection[i];
    if (limit === 'none' || limit === undefined || limit === null) continue;
    if (!limits.includes(limit)) limits.push(limit);
    if (first === null) first = t[i];
    if (i + 1 < t.length) seconds += t[i + 1] - t[i];
  }
  return { limits, seconds, first_s: first };
}

/** The table's rows: a label, and each model's cell text from its summary. */
const ROWS = [
  {
    key: 'min_margin', label: 'lowest margin',
    text: (s) => (s.min_margin === null ? 'not computed'
      : `${formatNumber(s.min_margin, 3)} at ${s.min_margin_t_s.toFixed(2)} s${s.margin_limit ? ` (${s.margin_limit} limit)` : ''}`),
  },
  { key: 'first_unstart_s', label: 'first unstart', text: (s) => (s.first_unstart_s === null ? 'none' : `at ${s.first_unstart_s.toFixed(2)} s`) },
  { key: 'final_mach', label: 'final Mach', text: (s) => formatNumber(s.final_mach, 4) },
  {
    key: 'max_alpha_excursion_deg', label: 'largest |Δα|',
    text: (s) => `${formatNumber(s.max_alpha_excursion_deg, 3)}° at ${s.max_alpha_excursion_t_s.toFixed(2)} s`,
  },
  {
    key: 'max_elevator_excursion_deg', label: 'largest |Δδe|',
    text: (s) => `${formatNumber(s.max_elevator_excursion_deg, 3)}° at ${s.max_elevator_excursion_t_s.toFixed(2)} s`,
  },
  { key: 'saturation_s', label: 'δe saturated', text: (s) => (s.saturation_s > 0 ? `${s.saturation_s.toFixed(2)} s` : 'never') },
  {
    key: 'protection_s', label: 'protection',
    text: (s, on) => {
      if (!on) return 'off';
      if (!s.protection_limits.length) return 'on, did not act';
      return `acted from ${s.protection_first_s.toFixed(2)} s for ${s.protection_s.toFixed(2)} s (${s.protection_limits.join(', ')} limit)`;
    },
  },
];

/**
 * Shows `summaries` in `table` (a <table> with a thead and a tbody): a column per model, its
 * header keyed with the model's line style. `protectionOn`: whether the scenario has the
 * engine protection (so that "did not act" and "off" are told apart).
 */
export function showSummary(table, summaries, { protectionOn }) {
  const head = document.createElement('tr');
  const corner = document.createElement('td');
  head.append(corner);
  for (const s of summaries) {
    const th = document.createElement('th');
    th.scope = 'col';
    th.className = 'summary-model';
    const style = modelStyle(s.model);
    th.style.color = style.colour;
    th.append(lineKey({ stroke: style.colour, width: style.width, dash: style.dashes[0] }), ` ${style.label}`);
    head.append(th);
  }
  replaceChildren(table.tHead, [head]);
  replaceChildren(table.tBodies[0], ROWS.map((row) => {
    const tr = document.createElement('tr');
    const th = document.createElement('th');
    th.scope = 'row';
    th.textContent = row.label;
    tr.append(th);
    for (const s of summaries) {
      const td = document.createElement('td');
      td.dataset.key = row.key;
      td.dataset.model = s.model;
      td.textContent = row.text(s, protectionOn);
      if (row.key === 'first_unstart_s' && s.first_unstart_s !== null) td.classList.add('alert');
      tr.append(td);
    }
    return tr;
  }));
}

/** One line for the phone's switch bar: each model's lowest margin and unstart. */
export function summaryDigest(summaries) {
  return summaries.map((s) => {
    const margin = s.min_margin === null ? 'margin –' : `margin ≥ ${formatNumber(s.min_margin, 3)}`;
    const unstart = s.first_unstart_s === null ? '' : `, unstart ${s.first_unstart_s.toFixed(1)} s`;
    return `${modelStyle(s.model).label}: ${margin}${unstart}`;
  }).join(' · ');
}
