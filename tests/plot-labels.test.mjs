// The time plots' legend symbols and axis units are the core's result columns (`columns()` of
// the page's wasm module, the CLI's CSV header order): the page declares only which columns a
// chart groups, its title and a display scale.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { usePage } from './support/page.mjs';

const core = await import('../www/pkg/aeroprop.js');
core.initSync({ module: readFileSync(new URL('../www/pkg/aeroprop_bg.wasm', import.meta.url)) });
const columns = new Map(core.columns().ok.map((c) => [c.name, c]));

const session = usePage();

/** Each chart's caption unit and legend labels, as drawn. */
function drawnCharts() {
  return session.page.evaluate(() => [...document.querySelectorAll('#time-charts [data-chart]')].map((card) => ({
    key: card.dataset.chart,
    unit: card.querySelector('figcaption .unit').textContent,
    labels: window.aeroprop.plotted(card.dataset.chart).labels,
  })));
}

test('every legend symbol and axis unit is the core\'s', async () => {
  const charts = new Map((await drawnCharts()).map((c) => [c.key, c]));
  // One chart per kind of unit the core declares: a ratio has none, kilo-scaled forces say so.
  const expect = {
    mach: { columns: ['mach'], unit: '' },
    altitude: { columns: ['altitude_m', 'altitude_ref_m'], unit: `(${columns.get('altitude_m').unit})` },
    'pitch-rate': { columns: ['q_deg_s'], unit: `(${columns.get('q_deg_s').unit})` },
    thrust: { columns: ['thrust_N_per_m'], unit: `(k${columns.get('thrust_N_per_m').unit})` },
    moment: { columns: ['thrust_moment_Nm_per_m', 'pitch_moment_Nm_per_m'], unit: `(k${columns.get('thrust_moment_Nm_per_m').unit})` },
    'mass-flow': { columns: ['mdot_air_kg_s_per_m'], unit: `(${columns.get('mdot_air_kg_s_per_m').unit})` },
  };
  for (const [key, { columns: names, unit }] of Object.entries(expect)) {
    const chart = charts.get(key);
    assert.ok(chart, `a chart '${key}'`);
    assert.equal(chart.unit, unit, `${key}: unit`);
    // The default scenario runs both models: "<symbol> <model>" per model, a shared line once.
    for (const name of names) {
      const symbol = columns.get(name).symbol;
      assert.ok(symbol, `${name} has a symbol in the core`);
      assert.ok(chart.labels.some((l) => l === symbol || l.startsWith(`${symbol} `)), `${key}: a line labelled '${symbol}' (${chart.labels.join(' | ')})`);
    }
  }
});
