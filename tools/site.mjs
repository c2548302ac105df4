// Builds the static site (`./build.sh site`): the page as any static host can serve it, in
// dist/ (or the directory given).
//
//   node tools/site.mjs [OUT_DIR]
//
// - Every asset the page loads (its module graph from index.html's module scripts through
//   static and dynamic imports and the workers' `new URL(..., import.meta.url)`, the wasm
//   module the glue fetches, style sheets and what they import, the icon) is copied under its
//   own path with a content hash in its name, `app.3f9c2a1b7e.js`, and every reference to it
//   rewritten; the hash covers the file and everything it reaches, so a changed module renames
//   the ones that import it too. A host can then cache them for ever (tools/serve.mjs does).
// - index.html keeps its name (it is what a visitor opens; served no-cache) and gains, in its
//   head, a `modulepreload` for each module of the graph, the workers' included, and a
//   `preload` of the wasm module, so that the browser requests all of them while it parses
//   the page instead of one round of imports after another: the wasm download starts in the
//   first round, before the worker that compiles it exists (the worker's fetch then finds it
//   in the HTTP cache).
// - Files the page links to (`<a href>` in index.html, and paths from the page in the
//   modules' strings, such as `docs/model.md`) are copied under their own names when they are
//   files of the repository. When the build knows where the repository is hosted (in GitHub
//   Actions, or SITE_SOURCE_URL and SITE_SOURCE_REF), index.html's links to the repository's
//   files and directories point there instead, at the commit built (rendered, and a
//   directory such as crate/src/ browsable).
// - Each text or wasm file gets precompressed .gz and .br siblings (Node's zlib; gzip level 9,
//   brotli quality 11) for a server that picks one by Accept-Encoding.
//
// Prints one line per file (raw, gzip, brotli bytes) and the first load's total.
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { dirname, extname, join, posix, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { brotliCompressSync, constants as zlibConstants, gzipSync } from 'node:zlib';
import { cssReferences, jsReferences } from './module-references.mjs';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const HASH_LENGTH = 10;
const COMPRESSIBLE = new Set(['.html', '.js', '.mjs', '.css', '.wasm', '.svg', '.json', '.md', '.txt']);
const TEXT = new Set(['.html', '.js', '.mjs', '.css', '.svg', '.json', '.md', '.txt']);

/** A local relative reference (not a URL with a scheme, protocol-relative, absolute or a fragment). */
function isLocal(specifier) {
  return !/^([a-z][a-z0-9+.-]*:|\/\/|\/|#|\?)/i.test(specifier) && specifier !== '';
}

/** Splits `a/b.js?x#y` into the path and what follows it. */
function splitSuffix(specifier) {
  const cut = specifier.search(/[?#]/);
  return cut < 0 ? [specifier, ''] : [specifier.slice(0, cut), specifier.slice(cut)];
}

/** The references of the file at repository path `file`, resolved to repository paths. */
function referencesOf(file, text) {
  const ext = extname(file);
  const found = ext === '.css' ? cssReferences(text) : ['.js', '.mjs'].includes(ext) ? jsReferences(text) : [];
  return found.filter((r) => isLocal(r.specifier)).map((r) => {
    if (!r.specifier.startsWith('.') && r.kind === 'import') {
      throw new Error(`bare module specifier '${r.specifier}' (the page has no bundler: use a relative path)`);
    }
    const [path] = splitSuffix(r.specifier);
    return { ...r, target: posix.normalize(posix.join(posix.dirname(file), path)) };
  });
}

/**
 * Reads every asset reachable from the entry paths: Map(path -> { bytes, text, refs }),
 * in the order they were found (entries first, then breadth-first).
 */
function readGraph(entries) {
  const graph = new Map();
  const queue = [...entries];
  while (queue.length) {
    const file = queue.shift();
    if (graph.has(file)) continue;
    const absolute = join(ROOT, file);
    if (!existsSync(absolute)) throw new Error(`${file} is referenced but does not exist (run ./build.sh build first?)`);
    const bytes = readFileSync(absolute);
    const text = TEXT.has(extname(file)) ? bytes.toString('utf8') : null;
    let refs;
    try {
      refs = text === null ? [] : referencesOf(file, text);
    } catch (error) {
      throw new Error(`${file}: ${error.message}`, { cause: error });
    }
    graph.set(file, { bytes, text, refs });
    for (const r of refs) queue.push(r.target);
  }
  return graph;
}

const sha256 = (data) => createHash('sha256').update(data).digest('hex');

/** Everything `file` reaches, itself included. */
function reachable(graph, file, seen = new Set()) {
  if (seen.has(file)) return seen;
  seen.add(file);
  for (const r of graph.get(file).refs) reachable(graph, r.target, seen);
  return seen;
}

/**
 * The hashed name of each asset: Map(path -> hashed path). The hash is over the file's own
 * bytes and those of everything it reaches (by path), so that it changes whenever the text
 * written for it (its rewritten references) would, cycles between modules included.
 */
function hashedNames(graph) {
  const own = new Map([...graph].map(([file, { bytes }]) => [file, sha256(bytes)]));
  const names = new Map();
  for (const file of graph.keys()) {
    const parts = [...reachable(graph, file)].sort().map((f) => `${f}\0${own.get(f)}\n`);
    const hash = sha256(parts.join('')).slice(0, HASH_LENGTH);
    const ext = extname(file);
    names.set(file, `${file.slice(0, -ext.length)}.${hash}${ext}`);
  }
  return names;
}

/** `text` with each reference's specifier replaced by the hashed name of its target. */
function rewrite(text, refs, names) {
  let out = '';
  let last = 0;
  for (const r of [...refs].sort((a, b) => a.start - b.start)) {
    const [path, suffix] = splitSuffix(r.specifier);
    const hashedBase = posix.basename(names.get(r.target));
    out += text.slice(last, r.start) + path.replace(/[^/]*$/, hashedBase) + suffix;
    last = r.end;
  }
  return out + text.slice(last);
}

const TAG = /<(link|script|a|img|source)\b[^>]*>/gi;
const ATTRIBUTE = /\s(href|src)\s*=\s*("([^"]*)"|'([^']*)')/i;
const INLINE_MODULE = /<script\b[^>]*\btype\s*=\s*["']?module["']?[^>]*>([\s\S]*?)<\/script>/gi;

/**
 * The local references of index.html: [{ tag, specifier, start, end }], from its tags'
 * href and src and from the imports of its inline module scripts (tag 'inline').
 */
function htmlReferences(html) {
  const refs = [];
  for (const m of html.matchAll(TAG)) {
    const a = m[0].match(ATTRIBUTE);
    if (!a) continue;
    const specifier = a[3] ?? a[4];
    if (!isLocal(specifier)) continue;
    const start = m.index + a.index + a[0].length - 1 - specifier.length;
    refs.push({ tag: m[1].toLowerCase(), specifier, start, end: start + specifier.length });
  }
  for (const m of html.matchAll(INLINE_MODULE)) {
    const bodyStart = m.index + m[0].indexOf('>') + 1;
    for (const r of jsReferences(m[1]).filter((ref) => isLocal(ref.specifier))) {
      refs.push({ tag: 'inline', specifier: r.specifier, start: bodyStart + r.start, end: bodyStart + r.end });
    }
  }
  return refs.sort((a, b) => a.start - b.start);
}

/**
 * Files of the repository the modules name by a path from the page (a link to a doc, a file
 * fetched by the document): string literals that are such a path to an existing file.
 */
function linkedFiles(graph) {
  const files = new Set();
  for (const [file, { text }] of graph) {
    if (text === null || !file.endsWith('.js')) continue;
    for (const m of text.matchAll(/["'`](?:\.\/)?([\w-]+(?:\/[\w.-]+)*\.\w+)(?:#[\w-]*)?["'`]/g)) {
      const path = join(ROOT, m[1]);
      if (!graph.has(m[1]) && existsSync(path) && statSync(path).isFile()) files.add(m[1]);
    }
  }
  return files;
}

function htmlAttribute(value) {
  return value.replace(/&/g, '&amp;').replace(/"/g, '&quot;');
}

/** The preload links: the wasm modules first (the longest download), then every JS module. */
function preloadLinks(graph, names) {
  const files = [...graph.keys()];
  const wasm = files.filter((f) => f.endsWith('.wasm'))
    .map((f) => `<link rel="preload" href="${htmlAttribute(names.get(f))}" as="fetch" type="application/wasm" crossorigin>`);
  const modules = files.filter((f) => f.endsWith('.js') || f.endsWith('.mjs'))
    .map((f) => `<link rel="modulepreload" href="${htmlAttribute(names.get(f))}">`);
  return [...wasm, ...modules];
}

/**
 * Where a link to a repository path that is not part of the site points: the path on the
 * repository's host when the build knows it ({ base, ref }: `base/blob/ref/path`, `tree` for a
 * directory), else the path itself (a file is then copied into the site).
 */
function linkTarget(specifier, source) {
  const [path, suffix] = splitSuffix(specifier);
  const file = posix.normalize(path).replace(/\/$/, '');
  const absolute = join(ROOT, file);
  if (!source || !existsSync(absolute)) return specifier;
  return `${source.base}/${statSync(absolute).isDirectory() ? 'tree' : 'blob'}/${source.ref}/${file}${suffix}`;
}

/** index.html with hashed references, links to the source, and the preloads before its first link or script. */
function pageHtml(html, htmlRefs, graph, names, source) {
  let out = '';
  let last = 0;
  for (const r of htmlRefs) {
    const [path, suffix] = splitSuffix(r.specifier);
    const target = posix.normalize(path);
    let replaced = r.specifier;
    if (graph.has(target)) replaced = path.replace(/[^/]*$/, posix.basename(names.get(target))) + suffix;
    else if (r.tag === 'a') replaced = linkTarget(r.specifier, source);
    out += html.slice(last, r.start) + replaced;
    last = r.end;
  }
  out += html.slice(last);
  const head = out.search(/<(link|script)\b/i);
  if (head < 0) throw new Error('index.html has no <link> or <script> to put the preloads before');
  const indent = out.slice(out.lastIndexOf('\n', head) + 1, head);
  const links = preloadLinks(graph, names).map((l) => `${l}\n${indent}`).join('');
  return out.slice(0, head) + links + out.slice(head);
}

/**
 * The repository on its host, for links to its files: SITE_SOURCE_URL and SITE_SOURCE_REF, or
 * in GitHub Actions the repository and commit being built; null otherwise.
 */
export function sourceFromEnvironment(env = process.env) {
  if (env.SITE_SOURCE_URL) return { base: env.SITE_SOURCE_URL.replace(/\/$/, ''), ref: env.SITE_SOURCE_REF ?? 'main' };
  if (env.GITHUB_REPOSITORY && env.GITHUB_SHA) {
    return { base: `${env.GITHUB_SERVER_URL ?? 'https://github.com'}/${env.GITHUB_REPOSITORY}`, ref: env.GITHUB_SHA };
  }
  return null;
}

function writeFile(outDir, file, data) {
  const path = join(outDir, file);
  mkdirSync(dirname(path), { recursive: true });
  writeFileSync(path, data);
}

/** Writes the .gz and .br siblings of a compressible file; returns { raw, gz, br } bytes. */
function precompress(outDir, file, data) {
  const sizes = { raw: data.length, gz: null, br: null };
  if (!COMPRESSIBLE.has(extname(file))) return sizes;
  const gz = gzipSync(data, { level: 9 });
  const br = brotliCompressSync(data, {
    params: {
      [zlibConstants.BROTLI_PARAM_QUALITY]: zlibConstants.BROTLI_MAX_QUALITY,
      [zlibConstants.BROTLI_PARAM_MODE]: TEXT.has(extname(file)) ? zlibConstants.BROTLI_MODE_TEXT : zlibConstants.BROTLI_MODE_GENERIC,
      [zlibConstants.BROTLI_PARAM_SIZE_HINT]: data.length,
    },
  });
  if (gz.length < data.length) { writeFile(outDir, `${file}.gz`, gz); sizes.gz = gz.length; }
  if (br.length < data.length) { writeFile(outDir, `${file}.br`, br); sizes.br = br.length; }
  return sizes;
}

/**
 * Builds the site into outDir; returns [{ file, raw, gz, br, firstLoad }]. With `source`
 * (sourceFromEnvironment), index.html's links to repository files and directories point to
 * them on the repository's host instead of copies.
 */
export function buildSite(outDir, { source = null } = {}) {
  const html = readFileSync(join(ROOT, 'index.html'), 'utf8');
  const htmlRefs = htmlReferences(html);
  const assetEntries = htmlRefs.filter((r) => r.tag !== 'a').map((r) => posix.normalize(splitSuffix(r.specifier)[0]));
  const graph = readGraph(assetEntries);
  const names = hashedNames(graph);
  const links = new Set([
    ...(source ? [] : htmlRefs.filter((r) => r.tag === 'a').map((r) => posix.normalize(splitSuffix(r.specifier)[0]))),
    ...linkedFiles(graph),
  ]);

  rmSync(outDir, { recursive: true, force: true });
  mkdirSync(outDir, { recursive: true });
  const written = [];
  const emit = (file, data, firstLoad) => {
    writeFile(outDir, file, data);
    written.push({ file, firstLoad, ...precompress(outDir, file, data) });
  };
  emit('index.html', pageHtml(html, htmlRefs, graph, names, source), true);
  for (const [file, { bytes, text, refs }] of graph) {
    emit(names.get(file), text === null || refs.length === 0 ? bytes : rewrite(text, refs, names), true);
  }
  for (const file of links) {
    const absolute = join(ROOT, file);
    if (file === 'index.html' || graph.has(file) || !existsSync(absolute) || !statSync(absolute).isFile()) continue;
    emit(file, readFileSync(absolute), false);
  }
  return written;
}

function report(written, outDir) {
  const kb = (n) => (n === null ? '-' : (n / 1000).toFixed(1));
  const width = Math.max(...written.map((w) => w.file.length));
  console.log(`${'file'.padEnd(width)}  ${'raw KB'.padStart(8)} ${'gzip KB'.padStart(8)} ${'br KB'.padStart(8)}`);
  for (const w of written) {
    console.log(`${w.file.padEnd(width)}  ${kb(w.raw).padStart(8)} ${kb(w.gz).padStart(8)} ${kb(w.br).padStart(8)}${w.firstLoad ? '' : '  (linked)'}`);
  }
  const first = written.filter((w) => w.firstLoad);
  const sum = (key) => first.reduce((s, w) => s + (w[key] ?? w.raw), 0);
  console.log(`first load, ${first.length} files: ${kb(sum('raw'))} KB raw, ${kb(sum('gz'))} KB gzip, ${kb(sum('br'))} KB brotli`);
  console.log(`site written to ${outDir}`);
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const outDir = resolve(process.argv[2] ?? join(ROOT, 'dist'));
  try {
    report(buildSite(outDir, { source: sourceFromEnvironment() }), outDir);
  } catch (error) {
    console.error(`site: ${error.message}`);
    process.exit(1);
  }
}
