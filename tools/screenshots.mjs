// Regenerates the README's page figures from the running site (./build.sh serve, or any static
// server of the repository): docs/screenshot.png (fuel-step, cursor at 15.6 s) and
// docs/operability.png (critical-engine in a gentle climb, mapped at the coupled run's
// condition at its unstart) and docs/ensemble.png (200 runs of that climb, its rate and phi1
// dispersed: the ensemble panel's fan charts and the unstarts against the climb rate).
// Usage: AEROPROP_URL=http://127.0.0.1:8080/ node tools/screenshots.mjs
import { afterResult, applyEnsembleSpec, launch, openPage, runEnsemble, selectPreset } from '../tests/browser.mjs';

const browser = await launch();
const { page } = await openPage(browser, undefined, { width: 1280, height: 900 });

async function moveInstantTo(sample) {
  await page.evaluate((v) => {
    const slider = document.querySelector('#instant');
    slider.value = String(v);
    slider.dispatchEvent(new Event('input', { bubbles: true }));
  }, sample);
  await page.waitForTimeout(300);
}

async function mapShown() {
  await page.waitForFunction(() => {
    const o = window.aeroprop.operability();
    return o.forGeneration === window.aeroprop.generation && !o.pending && o.state === 'shown';
  });
  await page.waitForTimeout(300);
}

await selectPreset(page, 'fuel-step');
const fuelStep = await page.evaluate(() => window.aeroprop.result());
await moveInstantTo(fuelStep.runs[0].columns.t_s.findIndex((t) => t >= 15.6));
await page.screenshot({ path: 'docs/screenshot.png' });

await selectPreset(page, 'critical-engine');
await afterResult(page, () => page.selectOption('#f-altitude-kind', 'ramp'));
await afterResult(page, () => page.fill('#f-ramp-start', '2'));
await afterResult(page, () => page.fill('#f-ramp-end', '12'));
await afterResult(page, () => page.fill('#f-ramp-rate', '5'));
const climb = await page.evaluate(() => window.aeroprop.result());
const coupled = climb.runs.find((run) => run.model === 'coupled');
const unstart = coupled.events.find((e) => e.kind === 'unstart').t_s;
await moveInstantTo(coupled.columns.t_s.findIndex((t) => t >= unstart));
await page.selectOption('#operability-at', 'coupled');
// The results pane scrolls inside the window (at most its height): a tall window holds a whole
// panel for the element screenshots below.
await page.setViewportSize({ width: 1280, height: 4000 });
await mapShown();
await page.locator('#operability').screenshot({ path: 'docs/operability.png' });
console.log(`coupled unstart at ${unstart} s`);

// The same climb as an ensemble: 200 runs, the climb rate uniform in 0..10 m/s and phi1
// normal about 0.54; the coupled inlet unstarts in some, the uncoupled in none.
const base = JSON.parse(await page.evaluate(() => window.aeroprop.scenarioText));
const spec = {
  version: 1, base,
  monte_carlo: {
    runs: 200, seed: 1, dispersions: [
      { path: 'altitude_command.rate_m_s', uniform: { low: 0, high: 10 } },
      { path: 'initial.phi1', normal: { mean: 0.54, sd: 0.01 } }],
  },
};
const refused = await applyEnsembleSpec(page, spec);
if (refused) throw new Error(refused);
await page.evaluate(() => { document.querySelector('#ensemble details.ens-json').open = false; });
const done = await runEnsemble(page);
if (done.state !== 'done') throw new Error(`the ensemble ended ${done.state}`);
await page.selectOption('#ens-input', 'altitude_command.rate_m_s');
await page.selectOption('#ens-outcome', 'min_margin');
await page.waitForTimeout(500);
await page.locator('#ensemble').screenshot({ path: 'docs/ensemble.png' });
const { aggregates } = await page.evaluate(() => window.aeroprop.ensemble());
console.log(`ensemble p(unstart): coupled ${aggregates.coupled.p_unstart}, uncoupled ${aggregates.uncoupled.p_unstart}`);
await browser.close();
