// The page at the largest run the core allows: duration_s / dt_s at most 200 000 steps, so
// 200 001 samples per model when sampling every step. Every view shows it (no spread of a
// column into function arguments, which overflows the call stack at this size: www/helpers.js)
// without a console error or an uncaught exception.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { BASE_URL, usePage } from './support/page.mjs';
import { cli, linkFragment, presetWith } from './support/scenario.mjs';

const SAMPLES = 200_001;
const LARGEST = presetWith('fuel-step', { duration_s: 600, dt_s: 0.003, sample_s: 0.003 });

const session = usePage(`${BASE_URL}${linkFragment(LARGEST)}`);

test('200 001 samples per model: plots, engine view and operability map', async (t) => {
  t.diagnostic(`simulated in ${Math.round(await session.page.evaluate(() => window.aeroprop.runMs))} ms in wasm`);
  assert.match(await session.page.textContent('#status'), /coupled and uncoupled simulated in \d+ ms \(200001 \/ 200001 samples\)/);
  const plotted = await session.page.evaluate(() => ['mach', 'fuel', 'margin', 'mode']
    .map((key) => window.aeroprop.plotted(key).data.map((column) => column.length)));
  for (const lengths of plotted) assert.ok(lengths.every((n) => n === SAMPLES), `plotted lengths ${lengths}`);

  // The engine view, two thirds into the run and at the very end.
  await session.page.waitForFunction(() => window.aeroprop.engineProfiles().length === 2);
  await session.page.fill('#instant', String(SAMPLES - 1));
  await session.page.waitForFunction((last) => {
    const shown = window.aeroprop.engineProfiles();
    return shown.length === 2 && shown.every((p) => p.sample === last && Math.abs(p.t_s - 600) < 1e-6);
  }, SAMPLES - 1);

  // The map: both paths whole, the instant marked on each.
  await session.page.waitForFunction((last) => {
    const map = window.aeroprop.operability();
    return map.state === 'shown' && map.drawn.instant.length === 2 && map.drawn.instant.every((m) => m.sample === last);
  }, SAMPLES - 1);
  const drawn = await session.page.evaluate(() => {
    const map = window.aeroprop.operability();
    return { view: map.drawn.view, paths: map.drawn.paths.map((p) => [p.x.length, p.phi1.length]) };
  });
  assert.deepEqual(drawn.paths, [[SAMPLES, SAMPLES], [SAMPLES, SAMPLES]]);
  assert.equal(drawn.view.kind, 'around');
  assert.ok(drawn.view.x.every(Number.isFinite) && drawn.view.phi1.every(Number.isFinite));
  // And the map at a run's flight condition at the instant.
  await session.page.selectOption('#operability-at', 'coupled');
  await session.page.waitForFunction(() => {
    const map = window.aeroprop.operability();
    return map.state === 'shown' && map.at?.kind === 'instant' && map.at.model === 'coupled';
  });
  assert.deepEqual(session.errors, []);
});

test('its CSV export has every sample of both runs', async (t) => {
  const started = Date.now();
  const [download] = await Promise.all([session.page.waitForEvent('download', { timeout: 120_000 }), session.page.click('#export-csv')]);
  const csv = readFileSync(await download.path(), 'utf8');
  t.diagnostic(`${(csv.length / 1e6).toFixed(0)} MB exported in ${Date.now() - started} ms`);
  const header = cli(['run', '{scenario}', '--format', 'csv'], JSON.stringify(presetWith('fuel-step'))).split('\n', 1)[0];
  assert.equal(csv.slice(0, csv.indexOf('\n')), header);
  let rows = 0;
  for (let i = csv.indexOf('\n'); i !== -1 && i < csv.length - 1; i = csv.indexOf('\n', i + 1)) rows += 1;
  assert.equal(rows, 2 * SAMPLES);
  assert.deepEqual(session.errors, []);
});
