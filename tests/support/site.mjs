// The built static site (tools/site.mjs) served by tools/serve.mjs in a child process, as a
// host would serve it, for the end-to-end test of the site and the browser benchmark's first
// load: the server's per-response log (status, encoding, body and wire bytes) is collected so
// that what a load transferred is counted where it was sent.
import { spawn } from 'node:child_process';
import { fileURLToPath } from 'node:url';

const SERVE = fileURLToPath(new URL('../../tools/serve.mjs', import.meta.url));

/** One served response, parsed from serve.mjs's --log line. */
function parseLogLine(line) {
  const m = line.match(/^(\S+) (\S+) (\d+) (\S+) (\d+) wire=(\d+)$/);
  if (!m) return null;
  return { method: m[1], path: m[2], status: Number(m[3]), encoding: m[4] === '-' ? null : m[4], bytes: Number(m[5]), wire: Number(m[6]) };
}

/**
 * Serves `dir` on a free port: { url, responses, stop() }, `responses` growing with each
 * response the server finishes ({ method, path, status, encoding, bytes, wire }).
 */
export function serveSite(dir) {
  const child = spawn(process.execPath, [SERVE, dir, '--port', '0', '--log'], { stdio: ['ignore', 'pipe', 'pipe'] });
  // A parent that exits or fails leaves no server behind.
  const stopOnExit = () => child.kill();
  process.on('exit', stopOnExit);
  const responses = [];
  let stderr = '';
  child.stderr.on('data', (chunk) => { stderr += chunk; });
  return new Promise((resolve, reject) => {
    let buffered = '';
    let url = null;
    child.stdout.on('data', (chunk) => {
      buffered += chunk;
      let newline;
      while ((newline = buffered.indexOf('\n')) >= 0) {
        const line = buffered.slice(0, newline);
        buffered = buffered.slice(newline + 1);
        const served = line.match(/^serving (\S+)$/);
        if (served && !url) {
          url = served[1];
          resolve({ url, responses, stop: () => { process.off('exit', stopOnExit); child.kill(); } });
        } else {
          const response = parseLogLine(line);
          if (response) responses.push(response);
        }
      }
    });
    child.on('exit', (code) => {
      if (!url) reject(new Error(`tools/serve.mjs exited (${code}) before serving: ${stderr}`));
    });
  });
}

/**
 * Opens `url` in a fresh context of `browser` (an empty HTTP cache: a first visit), over an
 * emulated `network` if given (see emulateNetwork), and waits
 * for the first plots: { context, page, errors, firstPlotsMs, wasmStartMs, htmlEndMs },
 * firstPlotsMs the page's time from navigation to the first result drawn (its `generation`
 * counts results shown), wasmStartMs when the document's .wasm request started and htmlEndMs
 * when index.html had arrived (the page's resource and navigation timing).
 */
export async function coldLoad(browser, url, { timeout = 60_000, network = null } = {}) {
  const context = await browser.newContext({ viewport: { width: 1440, height: 900 } });
  const page = await context.newPage();
  if (network) await emulateNetwork(context, page, network);
  const errors = [];
  page.on('console', (msg) => { if (msg.type() === 'error') errors.push(msg.text()); });
  page.on('pageerror', (err) => errors.push(String(err)));
  await page.goto(url, { timeout, waitUntil: 'commit' });
  const handle = await page.waitForFunction(() => window.aeroprop?.generation > 0 && performance.now(), null,
    { polling: 'raf', timeout });
  const firstPlotsMs = await handle.jsonValue();
  const { wasmStartMs, htmlEndMs } = await page.evaluate(() => ({
    wasmStartMs: performance.getEntriesByType('resource').find((e) => e.name.endsWith('.wasm'))?.startTime ?? null,
    htmlEndMs: performance.getEntriesByType('navigation')[0]?.responseEnd ?? null,
  }));
  return { context, page, errors, firstPlotsMs, wasmStartMs, htmlEndMs };
}

/**
 * Chromium's network emulation for the page: { rttMs, mbitPerS } (a round trip added to each
 * request, the download and upload throughput).
 */
async function emulateNetwork(context, page, { rttMs, mbitPerS }) {
  const cdp = await context.newCDPSession(page);
  await cdp.send('Network.enable');
  const bytesPerS = (mbitPerS * 1e6) / 8;
  await cdp.send('Network.emulateNetworkConditions',
    { offline: false, latency: rttMs, downloadThroughput: bytesPerS, uploadThroughput: bytesPerS });
}

/** The responses of one load: count, wire bytes, the .wasm responses. */
export function loadTotals(responses) {
  return {
    requests: responses.length,
    wireBytes: responses.reduce((sum, r) => sum + r.wire, 0),
    wasm: responses.filter((r) => r.path.endsWith('.wasm')),
  };
}
