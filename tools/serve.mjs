// A static server for the built site (`./build.sh serve`), as a production host would serve
// it: the precompressed sibling (.br, else .gz, written by tools/site.mjs) when the request's
// Accept-Encoding allows it, the right Content-Type (application/wasm for the module, which
// streaming compilation requires), and cache headers by name: a content-hashed name
// (`app.3f9c2a1b7e.js`) never changes content, so it may be cached for a year without
// revalidation; anything else (index.html, linked docs) is `no-cache`, revalidated by ETag.
//
//   node tools/serve.mjs [DIR] [--port N] [--host H] [--log]
//
// DIR defaults to dist/; port 8080 ($PORT), host 127.0.0.1; port 0 picks a free one. Prints
// `serving http://HOST:PORT/` once listening; --log prints one line per response (method,
// path, status, encoding, body bytes, `wire=` bytes written to the connection with the headers).
import { createReadStream, existsSync, statSync } from 'node:fs';
import { createServer } from 'node:http';
import { extname, join, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';

const CONTENT_TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.wasm': 'application/wasm',
  '.json': 'application/json; charset=utf-8',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
  '.md': 'text/markdown; charset=utf-8',
  '.txt': 'text/plain; charset=utf-8',
};
/** A name with tools/site.mjs's content hash before its extension. */
const HASHED = /\.[0-9a-f]{10}\.[a-z0-9]+$/;
const IMMUTABLE = 'public, max-age=31536000, immutable';

/** The encodings the request accepts, with a non-zero q. */
function acceptedEncodings(header = '') {
  const accepted = new Set();
  for (const part of header.split(',')) {
    const [name, ...params] = part.trim().toLowerCase().split(';');
    const q = params.map((p) => p.trim()).find((p) => p.startsWith('q='));
    if (name && (!q || Number(q.slice(2)) > 0)) accepted.add(name);
  }
  return accepted;
}

/** The file under root the URL path names (index.html for a directory), or null. */
function fileFor(root, urlPath) {
  let path;
  try {
    path = decodeURIComponent(urlPath);
  } catch {
    return null;
  }
  const absolute = resolve(join(root, path));
  if (absolute !== root && !absolute.startsWith(root + sep)) return null;
  if (!existsSync(absolute)) return null;
  const stat = statSync(absolute);
  if (stat.isDirectory()) return fileFor(root, `${path.replace(/\/?$/, '/')}index.html`);
  return stat.isFile() ? absolute : null;
}

/** Which copy of `file` to send: { path, encoding, size, mtimeMs }. */
function variantFor(file, accepted) {
  for (const [encoding, suffix] of [['br', '.br'], ['gzip', '.gz']]) {
    if (accepted.has(encoding) && existsSync(file + suffix)) {
      return { path: file + suffix, encoding, ...sizeAndTime(file + suffix) };
    }
  }
  return { path: file, encoding: null, ...sizeAndTime(file) };
}

function sizeAndTime(path) {
  const { size, mtimeMs } = statSync(path);
  return { size, mtimeMs };
}

function headersFor(file, variant) {
  const compressible = existsSync(`${file}.br`) || existsSync(`${file}.gz`);
  return {
    'Content-Type': CONTENT_TYPES[extname(file)] ?? 'application/octet-stream',
    'Content-Length': String(variant.size),
    'Cache-Control': HASHED.test(file) ? IMMUTABLE : 'no-cache',
    ETag: `"${variant.size.toString(16)}-${Math.floor(variant.mtimeMs).toString(16)}${variant.encoding ? `-${variant.encoding}` : ''}"`,
    'X-Content-Type-Options': 'nosniff',
    ...(variant.encoding ? { 'Content-Encoding': variant.encoding } : {}),
    ...(compressible ? { Vary: 'Accept-Encoding' } : {}),
  };
}

/**
 * Counts the bytes of each response on the wire, headers included: from the connection's
 * byte count when it starts to that count when it ends, or when the connection's next
 * response starts (a piped body's 'finish' may come after the client has asked for the next).
 */
const responseOnSocket = new WeakMap();
function wireCounter(socket) {
  const previous = responseOnSocket.get(socket);
  if (previous && previous.end === null) previous.end = socket.bytesWritten;
  const counter = { start: socket.bytesWritten, end: null };
  responseOnSocket.set(socket, counter);
  return () => (counter.end ?? socket.bytesWritten) - counter.start;
}

/** The request handler for the site in `root`; `log(line)` is called once per response. */
export function siteHandler(root, log = () => {}) {
  const base = resolve(root);
  return (request, response) => {
    /** Sends the response; `body` is a string or { path } of the file to stream (not for HEAD). */
    const finish = (status, headers, body) => {
      const wire = wireCounter(request.socket);
      response.writeHead(status, headers);
      response.on('close', () => {
        log(`${request.method} ${request.url} ${status} ${headers['Content-Encoding'] ?? '-'} `
          + `${headers['Content-Length'] ?? 0} wire=${wire()}`);
      });
      if (body === undefined || request.method === 'HEAD') response.end();
      else if (typeof body === 'string') response.end(body);
      else createReadStream(body.path).pipe(response);
    };
    if (request.method !== 'GET' && request.method !== 'HEAD') {
      finish(405, { Allow: 'GET, HEAD', 'Content-Length': '0' });
      return;
    }
    const file = fileFor(base, new URL(request.url, 'http://host').pathname);
    if (!file) {
      finish(404, { 'Content-Type': 'text/plain; charset=utf-8', 'Content-Length': '10', 'Cache-Control': 'no-cache' },
        'not found\n');
      return;
    }
    const variant = variantFor(file, acceptedEncodings(request.headers['accept-encoding']));
    const headers = headersFor(file, variant);
    if (request.headers['if-none-match'] === headers.ETag) {
      delete headers['Content-Length'];
      finish(304, headers);
      return;
    }
    finish(200, headers, { path: variant.path });
  };
}

function parseArguments(argv) {
  const options = { dir: null, port: Number(process.env.PORT ?? 8080), host: '127.0.0.1', log: false };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === '--port') options.port = Number(argv[++i]);
    else if (a === '--host') options.host = argv[++i];
    else if (a === '--log') options.log = true;
    else if (!a.startsWith('--') && options.dir === null) options.dir = a;
    else throw new Error(`unknown argument ${a} (usage: node tools/serve.mjs [DIR] [--port N] [--host H] [--log])`);
  }
  if (!Number.isInteger(options.port) || options.port < 0 || options.port > 65535) {
    throw new Error(`--port must be an integer from 0 to 65535, not ${options.port}`);
  }
  return options;
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  let options;
  try {
    options = parseArguments(process.argv.slice(2));
  } catch (error) {
    console.error(`serve: ${error.message}`);
    process.exit(2);
  }
  const root = resolve(options.dir ?? join(fileURLToPath(new URL('..', import.meta.url)), 'dist'));
  if (!existsSync(join(root, 'index.html'))) {
    console.error(`serve: ${root} has no index.html (./build.sh site writes dist/)`);
    process.exit(1);
  }
  const server = createServer(siteHandler(root, options.log ? (line) => console.log(line) : undefined));
  server.on('error', (error) => {
    console.error(`serve: ${error.message}`);
    process.exit(1);
  });
  server.listen(options.port, options.host, () => {
    console.log(`serving http://${options.host}:${server.address().port}/`);
  });
}
