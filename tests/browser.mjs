// The end-to-end tests' helpers moved to tests/support/ (page.mjs: the browser and the page;
// scenario.mjs: the command line and presets); this re-export keeps tools/screenshots.mjs working.
export * from './support/page.mjs';
export * from './support/scenario.mjs';
