// A narrow window: one column, nothing wider than the window, every chart drawn within it.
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
    }));
    assert.ok(layout.scrollWidth <= layout.innerWidth, `page ${layout.scrollWidth} px in a ${layout.innerWidth} px window`);
    assert.ok(layout.widest <= layout.innerWidth, `a chart reaches ${layout.widest} px`);
    if (width < 900) assert.ok(layout.plotsTop > layout.editorBottom, 'the plots come below the editor');
    else assert.ok(layout.plotsTop < layout.editorBottom, 'the plots are beside the editor');
    await page.screenshot({ path: `screenshots/width-${width}.png`, fullPage: false });
    assert.deepEqual(errors, []);
  });
}
