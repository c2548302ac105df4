// On a touch screen a tap on a time plot moves its cursor, and so the page's instant (the
// engine view and the operability map follow it), as the mouse does; a horizontal drag moves
// it on (www/touch-cursor.js).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { BASE_URL, useBrowser } from './support/page.mjs';

const session = useBrowser();

test('a tap and a drag on a plot move the cursor and the instant', async () => {
  const context = await session.browser.newContext({ hasTouch: true, isMobile: true, viewport: { width: 390, height: 844 } });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (err) => errors.push(String(err)));
  page.on('console', (msg) => { if (msg.type() === 'error') errors.push(msg.text()); });
  await page.goto(BASE_URL);
  await page.waitForFunction(() => window.aeroprop?.generation > 0 && !window.aeroprop.busy, null, { timeout: 30_000 });
  const over = page.locator('[data-chart="altitude"] .u-over');
  await over.scrollIntoViewIfNeeded();
  const box = await over.boundingBox();
  const instant = () => page.evaluate(() => window.aeroprop.instant);
  const before = await instant();
  // The time of the sample under a point of the plot: the plot spans the 30 s run.
  await page.touchscreen.tap(box.x + box.width * 0.25, box.y + box.height / 2);
  await page.waitForFunction((b) => window.aeroprop.instant !== b, before);
  const tapped = await instant();
  const t = await page.evaluate((i) => window.aeroprop.result().runs[0].columns.t_s[i], tapped);
  assert.ok(Math.abs(t - 7.5) < 1, `the tap at a quarter of the plot is at ${t} s`);
  assert.equal(await page.evaluate(() => document.getElementById('instant').value), String(tapped), 'the engine view follows');
  // A horizontal drag moves it on.
  const client = await context.newCDPSession(page);
  const y = box.y + box.height / 2;
  const point = (x) => [{ x, y }];
  await client.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: point(box.x + box.width * 0.25) });
  for (let i = 1; i <= 5; i++) {
    await client.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: point(box.x + box.width * (0.25 + i * 0.1)) });
  }
  await client.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await page.waitForFunction((b) => window.aeroprop.instant !== b, tapped);
  const dragged = await page.evaluate(() => window.aeroprop.result().runs[0].columns.t_s[window.aeroprop.instant]);
  assert.ok(Math.abs(dragged - 22.5) < 1, `the drag to three quarters of the plot ends at ${dragged} s`);
  assert.deepEqual(errors, []);
  await context.close();
});
