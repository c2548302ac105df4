// A narrow window: one column (one pane at a time, a switch between them), nothing wider than
// the window, every chart drawn within it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { useBrowser } from './support/page.mjs';

const { open } = useBrowser();

for (const width of [390, 1280]) {
  test(`at ${width} px wide nothing overflows the window`, async () => {
    const { page, errors } = await open(undefined, { width, height: 850 });
    await page.waitForTimeout(300); // let the resize observers settle
    const layout = await page.evaluate(() => ({
      scrollWidth: document.documentElement.scrollWidth,
      innerWidth: window.innerWidth,
      widest: Math.max(...[...document.querySelectorAll('canvas')].map((c) => c.getBoundingClientRect().right)),
      editorBottom: document.querySelector('#editor').getBoundingClientRect().bottom + window.scrollY,
      plotsTop: document.querySelector('#time-plots').getBoundingClientRect().top + window.scrollY,
      columns: getComputedStyle(document.querySelector('#layout')).gridTemplateColumns.split(' ').length,
      editorShown: document.querySelector('#editor').getClientRects().length > 0,
      switchShown: document.querySelector('#view-switch').getClientRects().length > 0,
    }));
    assert.ok(layout.scrollWidth <= layout.innerWidth, `page ${layout.scrollWidth} px in a ${layout.innerWidth} px window`);
    assert.ok(layout.widest <= layout.innerWidth, `a chart reaches ${layout.widest} px`);
    if (width < 900) {
      // One column, one pane at a time: the results first, the switch bar to the scenario.
      assert.equal(layout.columns, 1, 'one column');
      assert.ok(!layout.editorShown && layout.switchShown, 'the results shown, the editor behind the switch');
    } else {
      assert.ok(layout.plotsTop < layout.editorBottom, 'the plots are beside the editor');
      assert.ok(!layout.switchShown, 'no switch beside both panes');
    }
    await page.screenshot({ path: `screenshots/width-${width}.png`, fullPage: false });
    assert.deepEqual(errors, []);
  });
}
