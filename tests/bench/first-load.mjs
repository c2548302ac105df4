// The first visit, timed and weighed (part of browser-bench.mjs): the built site (dist/,
// `./build.sh site`) served by tools/serve.mjs with its precompressed files, opened in a
// fresh browser context each time (nothing cached), until the page has drawn its first
// plots. Bytes are counted by the server as written to the connection (headers included),
// over everything the page and its workers asked for until a second after the plots. The
// loopback has no latency; the same loads over Chromium's emulation of a 20 Mbit/s network
// with a 40 ms round trip show what the network adds.
import { coldLoad, loadTotals, serveSite } from '../support/site.mjs';

const SETTLE_MS = 1000;
const EMULATED = { rttMs: 40, mbitPerS: 20 };

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : 0.5 * (s[m - 1] + s[m]);
};

/** `loads` cold loads through `server`, over `network` (null: the loopback as it is). */
async function coldLoads(browser, server, loads, network) {
  const samples = [];
  for (let i = 0; i < loads; i++) {
    const mark = server.responses.length;
    const load = await coldLoad(browser, server.url, { network });
    await load.page.waitForTimeout(SETTLE_MS);
    await load.context.close();
    if (load.errors.length) throw new Error(`the site logged errors: ${load.errors.join('; ')}`);
    samples.push({ ...load, ...loadTotals(server.responses.slice(mark)) });
  }
  return samples;
}

/** `loads` cold loads of the site in `dir`, on the loopback and emulated: medians and the bytes (which do not vary). */
export async function measureFirstLoad(browser, dir, loads) {
  const server = await serveSite(dir);
  try {
    const local = await coldLoads(browser, server, loads, null);
    const emulated = await coldLoads(browser, server, loads, EMULATED);
    const last = local.at(-1);
    return {
      loads,
      first_load_requests: last.requests,
      first_load_bytes: last.wireBytes,
      first_load_wasm_encoding: last.wasm.map((r) => r.encoding).join(','),
      first_plots_ms: median(local.map((s) => s.firstPlotsMs)),
      first_plots_min_ms: Math.min(...local.map((s) => s.firstPlotsMs)),
      wasm_request_start_ms: median(local.map((s) => s.wasmStartMs)),
      html_response_end_ms: median(local.map((s) => s.htmlEndMs)),
      emulated_network: EMULATED,
      emulated_first_plots_ms: median(emulated.map((s) => s.firstPlotsMs)),
      emulated_wasm_request_start_ms: median(emulated.map((s) => s.wasmStartMs)),
      emulated_html_response_end_ms: median(emulated.map((s) => s.htmlEndMs)),
    };
  } finally {
    server.stop();
  }
}

export function printFirstLoad(f) {
  const n = `median of ${f.loads}`;
  const net = `${f.emulated_network.mbitPerS} Mbit/s, ${f.emulated_network.rttMs} ms round trip`;
  console.log(`browser first load from dist/ (cold, ${f.first_load_requests} requests, wasm ${f.first_load_wasm_encoding}): ${(f.first_load_bytes / 1000).toFixed(1)} KB`);
  console.log(`browser first plots after navigation, cold from dist/ (${n}): ${Math.round(f.first_plots_ms)} ms`);
  console.log(`browser wasm request start after navigation, cold from dist/ (${n}): ${Math.round(f.wasm_request_start_ms)} ms`
    + ` (index.html in at ${Math.round(f.html_response_end_ms)} ms)`);
  console.log(`browser first plots after navigation, cold from dist/ over ${net} (${n}): ${Math.round(f.emulated_first_plots_ms)} ms`);
  console.log(`browser wasm request start after navigation, cold from dist/ over ${net} (${n}): ${Math.round(f.emulated_wasm_request_start_ms)} ms`
    + ` (index.html in at ${Math.round(f.emulated_html_response_end_ms)} ms)`);
}
