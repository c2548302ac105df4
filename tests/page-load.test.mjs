// The page loads the core in its worker, plots the default scenario and says how long the run
// took, with nothing on the console.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { useBrowser } from './support/page.mjs';

const { open } = useBrowser();

test('the page loads, plots the default scenario and logs no console error', async () => {
  const { page, errors } = await open();
  const status = await page.textContent('#status');
  assert.match(status, /simulated in \d+ ms/);
  assert.match(status, /WebAssembly/);
  const thrust = await page.evaluate(() => window.aeroprop.plotted('thrust'));
  assert.ok(thrust.data[0].length > 100, 'the thrust plot has samples');
  assert.equal(await page.locator('#link-message').isVisible(), false, 'no broken-link message');
  // The address bar already carries the scenario shown.
  assert.match(page.url(), /#s=1\./);
  assert.deepEqual(errors, []);
});
