// The static site (`./build.sh site`, tools/site.mjs) as a host serves it (tools/serve.mjs):
// built from this checkout's page into a temporary directory, every asset under a
// content-hashed name with its references rewritten, precompressed copies that decompress to
// the file, every module and the wasm preloaded from index.html; served with the encoding the
// browser accepts, the right types and cache headers; and the page, opened cold through that
// server, runs a preset with nothing on the console, its wasm brotli-compressed and fetched
// once, within the first load's budget of 600 KB.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdtempSync, readFileSync, readdirSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { brotliDecompressSync, gunzipSync } from 'node:zlib';
import { jsReferences } from '../tools/module-references.mjs';
import { buildSite } from '../tools/site.mjs';
import { launch, selectPreset, waitForIdleResult } from './support/page.mjs';
import { coldLoad, loadTotals, serveSite } from './support/site.mjs';

const FIRST_LOAD_BUDGET_BYTES = 600_000;
const HASHED = /\.[0-9a-f]{10}\.[a-z0-9]+$/;

let dir;
let written;
let server;
let browser;

before(async () => {
  dir = mkdtempSync(join(tmpdir(), 'aeroprop-site-'));
  written = buildSite(dir);
  server = await serveSite(dir);
  browser = await launch();
});

after(async () => {
  await browser?.close();
  server?.stop();
  if (dir) rmSync(dir, { recursive: true, force: true });
});

function filesUnder(root, prefix = '') {
  return readdirSync(join(root, prefix), { withFileTypes: true }).flatMap((entry) =>
    entry.isDirectory() ? filesUnder(root, join(prefix, entry.name)) : [join(prefix, entry.name).split('\\').join('/')]);
}

test('every asset has a content-hashed name, and index.html names only those', () => {
  const html = readFileSync(join(dir, 'index.html'), 'utf8');
  const assets = written.filter((w) => w.firstLoad && w.file !== 'index.html').map((w) => w.file);
  assert.ok(assets.some((f) => f.endsWith('.wasm')), 'the wasm module is part of the site');
  assert.ok(assets.some((f) => /worker\.[0-9a-f]{10}\.js$/.test(f)), 'the workers are part of the site');
  for (const file of assets) assert.match(file, HASHED, `${file} has a hashed name`);
  const referenced = [...html.matchAll(/\s(?:href|src)="(www\/[^"]+)"/g)].map((m) => m[1]);
  for (const ref of referenced) assert.ok(assets.includes(ref), `index.html's ${ref} is a hashed asset of the site`);
  // Every import and `new URL(..., import.meta.url)` of every module names a hashed file of the site.
  for (const file of assets.filter((f) => f.endsWith('.js'))) {
    for (const { specifier } of jsReferences(readFileSync(join(dir, file), 'utf8'))) {
      assert.match(specifier, HASHED, `${file} refers to ${specifier}`);
      assert.ok(existsSync(join(dir, dirname(file), specifier)), `${file} refers to ${specifier}, which is in the site`);
    }
  }
});

test('index.html preloads every module and the wasm module, before its scripts', () => {
  const html = readFileSync(join(dir, 'index.html'), 'utf8');
  const modules = written.filter((w) => w.file.endsWith('.js')).map((w) => w.file);
  const preloaded = [...html.matchAll(/<link rel="modulepreload" href="([^"]+)">/g)].map((m) => m[1]);
  assert.deepEqual([...preloaded].sort(), [...modules].sort());
  const wasm = written.find((w) => w.file.endsWith('.wasm')).file;
  const wasmPreload = html.indexOf(`<link rel="preload" href="${wasm}" as="fetch" type="application/wasm" crossorigin>`);
  assert.ok(wasmPreload > 0, 'the wasm module is preloaded as a CORS fetch (what the glue\'s fetch() asks for)');
  assert.ok(wasmPreload < html.indexOf('<script'), 'the preload comes before the first script');
});

test('the .gz and .br copies decompress to the file', () => {
  const files = filesUnder(dir);
  for (const file of files.filter((f) => /\.(js|css|wasm|html)$/.test(f))) {
    const raw = readFileSync(join(dir, file));
    assert.ok(existsSync(join(dir, `${file}.br`)) && existsSync(join(dir, `${file}.gz`)), `${file} has both copies`);
    assert.ok(brotliDecompressSync(readFileSync(join(dir, `${file}.br`))).equals(raw), `${file}.br`);
    assert.ok(gunzipSync(readFileSync(join(dir, `${file}.gz`))).equals(raw), `${file}.gz`);
  }
});

test('the server sends the precompressed copy the request accepts, with its type and cache policy', async () => {
  const wasm = written.find((w) => w.file.endsWith('.wasm')).file;
  const get = (path, encoding) => fetch(new URL(path, server.url), { headers: { 'accept-encoding': encoding } });
  const br = await get(wasm, 'gzip, deflate, br');
  assert.equal(br.headers.get('content-encoding'), 'br');
  assert.equal(br.headers.get('content-type'), 'application/wasm');
  assert.equal(br.headers.get('cache-control'), 'public, max-age=31536000, immutable');
  assert.equal(br.headers.get('vary'), 'Accept-Encoding');
  // fetch() decodes the body: it is the module itself.
  assert.ok(Buffer.from(await br.arrayBuffer()).equals(readFileSync(join(dir, wasm))));
  const gz = await get(wasm, 'gzip');
  assert.equal(gz.headers.get('content-encoding'), 'gzip');
  await gz.arrayBuffer();
  const identity = await get(wasm, 'identity');
  assert.equal(identity.headers.get('content-encoding'), null);
  assert.equal(Number(identity.headers.get('content-length')), readFileSync(join(dir, wasm)).length);
  await identity.arrayBuffer();

  const index = await get('', 'br');
  assert.equal(index.headers.get('content-type'), 'text/html; charset=utf-8');
  assert.equal(index.headers.get('cache-control'), 'no-cache');
  assert.equal(await index.text(), readFileSync(join(dir, 'index.html'), 'utf8'));
  const again = await fetch(server.url, { headers: { 'if-none-match': index.headers.get('etag'), 'accept-encoding': 'br' } });
  assert.equal(again.status, 304, 'index.html revalidates by ETag');

  const js = await get(written.find((w) => w.file.endsWith('.js')).file, 'br');
  assert.equal(js.headers.get('content-type'), 'text/javascript; charset=utf-8');
  await js.arrayBuffer();
  for (const path of ['no-such-file.js', '../package.json', '%2e%2e/package.json']) {
    const missing = await get(path, 'br');
    assert.equal(missing.status, 404, path);
    await missing.arrayBuffer();
  }
});

test('opened cold through the server, the page runs a preset with no console error, its wasm brotli-compressed, within 600 KB', async () => {
  const mark = server.responses.length;
  const { context, page, errors } = await coldLoad(browser, server.url);
  try {
    await waitForIdleResult(page, 0);
    await selectPreset(page, 'critical-engine');
    assert.match(await page.textContent('#status'), /simulated in \d+ ms/);
    const thrust = await page.evaluate(() => window.aeroprop.plotted('thrust'));
    assert.ok(thrust.data[0].length > 100, 'the thrust plot has samples');
    const { wasm, wireBytes } = loadTotals(server.responses.slice(mark));
    assert.equal(wasm.length, 1, 'the wasm module is downloaded once (the preload; the worker finds it in the HTTP cache)');
    assert.equal(wasm[0].encoding, 'br');
    const paths = server.responses.slice(mark).map((r) => r.path);
    assert.equal(new Set(paths).size, paths.length, `no file is downloaded twice: ${paths.join(' ')}`);
    assert.ok(wireBytes <= FIRST_LOAD_BUDGET_BYTES, `first load ${wireBytes} bytes`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('the module graph is read as JavaScript: comments, strings, templates and regular expressions are not imports', () => {
  const source = [
    "// import { no } from './comment.js';",
    "/* new URL('./block-comment.js', import.meta.url) */",
    "import a, { b as c } from './a.js';",
    "import * as ns from \"../ns.js\";",
    "import './side-effect.js';",
    "export { d } from './re-export.js';",
    "export * from './star.js';",
    "export { local };",
    "const text = 'import x from \"./in-string.js\"';",
    "const tpl = `import y from './in-template.js' ${value / 2} /`;",
    "const re = /import z from '.\\/in-regex.js'/g;",
    "const ratio = a / b / c;",
    "const lazy = import('./lazy.js');",
    "const worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });",
  ].join('\n');
  const refs = jsReferences(source).map((r) => `${r.kind} ${r.specifier}`);
  assert.deepEqual(refs, ['import ./a.js', 'import ../ns.js', 'import ./side-effect.js', 'import ./re-export.js',
    'import ./star.js', 'import ./lazy.js', 'url ./worker.js']);
  assert.throws(() => jsReferences('const m = import(name);'), /computed specifier/);
  assert.throws(() => jsReferences('const u = new URL(name, import.meta.url);'), /import\.meta\.url/);
});
