// ESLint (flat config): the recommended rules over the page's modules (browser ES modules, the
// worker with worker globals), the end-to-end tests and the tools (Node ES modules whose
// page.evaluate callbacks run in the page, so browser globals too). Built and vendored files
// are not ours to lint. `./build.sh test` runs `npx eslint www tests tools` first.
import js from '@eslint/js';
import globals from 'globals';

export default [
  { ignores: ['www/pkg/**', 'www/vendor/**', 'node_modules/**', 'target/**', 'fuzz/**', 'screenshots/**'] },
  js.configs.recommended,
  {
    files: ['**/*.js', '**/*.mjs'],
    languageOptions: { ecmaVersion: 'latest', sourceType: 'module' },
  },
  {
    files: ['www/**/*.js'],
    languageOptions: { globals: { ...globals.browser } },
  },
  {
    files: ['www/worker.js', 'www/ensemble/worker.js'],
    languageOptions: { globals: { ...globals.worker } },
  },
  {
    files: ['tests/**/*.mjs', 'tools/**/*.mjs', 'eslint.config.js'],
    languageOptions: { globals: { ...globals.node, ...globals.browser } },
  },
];
