// Share links: the whole scenario travels in the URL fragment (never sent to a server) as
//   #s=<link version>.<base64url(deflate-raw(UTF-8 JSON))>
// and the ensemble panel's spec, when it has one, as a second part in the same form:
//   #s=1.<scenario>&e=1.<ensemble spec>
// (base64url has no '&', so a link of either kind splits into its parts unambiguously).
// using the browser's own CompressionStream, no library. A fragment is untrusted input: it is
// size-capped before and after decompression and every failure becomes a message, never an
// exception. The scenario itself is then checked by the core, which rejects unknown fields.

export const LINK_VERSION = 1;
/** Largest scenario accepted from a link, compressed or not. */
export const MAX_LINK_BYTES = 64 * 1024;
const KEY = 's=';
const ENSEMBLE_KEY = 'e=';

/** The fragment (with its '#') that carries `scenarioJson`. */
export async function encodeScenario(scenarioJson) {
  return `#${await encodePart(KEY, scenarioJson)}`;
}

/** The fragment part (`e=...`, no '#') that carries an ensemble spec. */
export function encodeEnsemble(specJson) {
  return encodePart(ENSEMBLE_KEY, specJson);
}

async function encodePart(key, json) {
  const compressed = await pipeBytes(new TextEncoder().encode(json), new CompressionStream('deflate-raw'));
  return `${key}${LINK_VERSION}.${toBase64Url(compressed)}`;
}

/**
 * Reads a fragment: { none: true } when it carries no scenario, { json } when it does, or
 * { error } with a sentence saying what is wrong with the link.
 */
export function decodeFragment(hash) {
  return decodeKey(hash, KEY);
}

/** As `decodeFragment`, for the ensemble spec part of the fragment. */
export function decodeEnsembleFragment(hash) {
  return decodeKey(hash, ENSEMBLE_KEY);
}

function decodeKey(hash, key) {
  const fragment = hash.startsWith('#') ? hash.slice(1) : hash;
  const part = fragment.split('&').find((p) => p.startsWith(key));
  return part === undefined ? { none: true } : decodeBody(part.slice(key.length));
}

async function decodeBody(body) {
  if (body.length > (MAX_LINK_BYTES * 4) / 3 + 16) {
    return { error: `the link is larger than ${MAX_LINK_BYTES / 1024} KiB` };
  }
  const dot = body.indexOf('.');
  const version = dot < 0 ? '' : body.slice(0, dot);
  if (!/^\d+$/.test(version)) return { error: 'the link has no format version' };
  if (Number(version) !== LINK_VERSION) {
    return { error: `the link is in format version ${version}; this page reads version ${LINK_VERSION}` };
  }
  const bytes = fromBase64Url(body.slice(dot + 1));
  if (!bytes) return { error: 'the link is damaged (its data is not valid base64url)' };
  let inflated;
  try {
    inflated = await pipeBytes(bytes, new DecompressionStream('deflate-raw'), MAX_LINK_BYTES);
  } catch (e) {
    return {
      error: e instanceof TooLarge
        ? `the scenario in the link is larger than ${MAX_LINK_BYTES / 1024} KiB`
        : 'the link is truncated or damaged (its compressed data does not decompress)',
    };
  }
  let json;
  try {
    json = new TextDecoder('utf-8', { fatal: true }).decode(inflated);
    JSON.parse(json);
  } catch {
    return { error: 'the link is damaged (it does not contain JSON)' };
  }
  return { json };
}

class TooLarge extends Error {}

/** Runs bytes through a (de)compression stream, refusing more than `limit` bytes of output. */
async function pipeBytes(bytes, transform, limit = Infinity) {
  const writer = transform.writable.getWriter();
  // Write errors surface again on the reading side; catch them here so none goes unhandled.
  writer.write(bytes).catch(() => {});
  writer.close().catch(() => {});
  const reader = transform.readable.getReader();
  const chunks = [];
  let total = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    total += value.length;
    if (total > limit) {
      reader.cancel().catch(() => {});
      throw new TooLarge();
    }
    chunks.push(value);
  }
  const out = new Uint8Array(total);
  let offset = 0;
  for (const chunk of chunks) {
    out.set(chunk, offset);
    offset += chunk.length;
  }
  return out;
}

function toBase64Url(bytes) {
  // A byte at a time (a scenario is a few kB): no spread of the bytes into arguments (helpers.js).
  let binary = '';
  for (const byte of bytes) binary += String.fromCharCode(byte);
  return btoa(binary).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

/** The bytes of a base64url text, or null when it is not one. */
function fromBase64Url(text) {
  if (!/^[A-Za-z0-9_-]*$/.test(text) || text.length % 4 === 1) return null;
  const base64 = text.replace(/-/g, '+').replace(/_/g, '/').padEnd(Math.ceil(text.length / 4) * 4, '=');
  try {
    return Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
  } catch {
    return null;
  }
}
