// What a wasm module's bytes are (`./build.sh bench` runs it on the page's module): its
// sections, and when the module keeps its name section (wasm-opt -g) the code grouped by
// what it does, from each function's name: serde's parsing and printing, the exported
// functions' wasm-bindgen wrappers (with what the optimiser inlined into them), core's
// formatting, the core modules of aeroprop. One `wasm size, ...: N KB (P %)` line each,
// shares of the whole module; KB are 1000 bytes.
//
//   node tools/wasm-size.mjs MODULE.wasm
import { readFileSync } from 'node:fs';

const SECTIONS = ['custom', 'type', 'import', 'function', 'table', 'memory', 'global', 'export', 'start',
  'element', 'code', 'data', 'datacount'];

/** Groups of functions by name, first match wins. */
const GROUPS = [
  ['serde, serde_json, serde_path_to_error (the JSON formats: parse, validate paths, print)', /serde|Deserializ|Serializ|Visitor|path_to_error|zmij/],
  ['the exported functions (wasm-bindgen wrappers, with what was inlined into them)', /shim$|wasm_bindgen|__wbg|__wbindgen|externref|js_sys|^export /],
  ['core and alloc (formatting, floats to text, strings, collections, allocator)', /^<?(core|alloc|std)\b|^__rustc|^__rdl|^<(char|u\d+|i\d+|f\d+|str)|compiler_builtins|^mem(cpy|set|move|cmp)$|^__[a-z0-9]+[td]i3$|^__powidf2$/],
  ['nalgebra (generic code not inlined into aeroprop)', /nalgebra|simba/],
  ['libm', /libm/],
  ['aeroprop::control (Riccati, LQR, loop margins)', /aeroprop::control/],
  ['aeroprop::engine', /aeroprop::engine/],
  ['aeroprop::sim', /aeroprop::sim/],
  ['aeroprop::vehicle, physics, numerics', /aeroprop::(vehicle|physics|numerics)/],
  ['aeroprop::ensemble', /aeroprop::ensemble/],
  ['aeroprop::api, wasm', /aeroprop::(api|wasm)/],
  ['aeroprop, other', /aeroprop/],
];

class Reader {
  constructor(bytes, offset = 0) { this.bytes = bytes; this.p = offset; }
  u32() {
    let result = 0;
    let shift = 0;
    let byte;
    do {
      byte = this.bytes[this.p++];
      result += (byte & 0x7f) * 2 ** shift;
      shift += 7;
    } while (byte & 0x80);
    return result;
  }
  name() {
    const length = this.u32();
    const text = this.bytes.subarray(this.p, this.p + length).toString('utf8');
    this.p += length;
    return text;
  }
}

/** The module's sections: [{ id, name, header, start, size }] (name: the custom section's; header: where its id is). */
function sections(bytes) {
  if (bytes.readUInt32LE(0) !== 0x6d736100) throw new Error('not a wasm module');
  const out = [];
  const r = new Reader(bytes, 8);
  while (r.p < bytes.length) {
    const header = r.p;
    const id = bytes[r.p++];
    const size = r.u32();
    const start = r.p;
    const name = id === 0 ? new Reader(bytes, start).name() : SECTIONS[id] ?? `section ${id}`;
    out.push({ id, name, header, start, size });
    r.p = start + size;
  }
  return out;
}

/** How many functions the module imports (they come first in the function index space). */
function importedFunctions(bytes, section) {
  const r = new Reader(bytes, section.start);
  let functions = 0;
  for (let n = r.u32(); n > 0; n--) {
    r.name();
    r.name();
    const kind = bytes[r.p++];
    if (kind === 0) { functions++; r.u32(); } // a function: its type index
    else if (kind === 1) { r.p++; limits(r); } // a table: element type, limits
    else if (kind === 2) limits(r); // a memory
    else if (kind === 3) r.p += 2; // a global: value type, mutability
    else if (kind === 4) { r.p++; r.u32(); } // a tag
  }
  return functions;
}

function limits(r) {
  const flags = r.bytes[r.p++];
  r.u32();
  if (flags & 1) r.u32();
}

/** Each defined function's body size, by function index. */
function bodySizes(bytes, section, firstIndex) {
  const r = new Reader(bytes, section.start);
  const sizes = new Map();
  const count = r.u32();
  for (let i = 0; i < count; i++) {
    const start = r.p;
    const size = r.u32();
    r.p += size;
    sizes.set(firstIndex + i, r.p - start);
  }
  return sizes;
}

/** Function names from the name section: Map(index -> name), empty when the module has none. */
function functionNames(bytes, section) {
  const names = new Map();
  if (!section) return names;
  const r = new Reader(bytes, section.start);
  r.name();
  const end = section.start + section.size;
  while (r.p < end) {
    const id = bytes[r.p++];
    const size = r.u32();
    const next = r.p + size;
    if (id === 1) {
      for (let n = r.u32(); n > 0; n--) {
        const index = r.u32();
        names.set(index, r.name());
      }
    }
    r.p = next;
  }
  return names;
}

/** { total, sections: [{ name, bytes }], groups: [{ name, bytes }] | null } */
export function wasmSize(bytes) {
  const all = sections(bytes);
  const find = (name) => all.find((s) => s.name === name);
  const names = functionNames(bytes, find('name'));
  let groups = null;
  if (names.size) {
    const imports = find('import') ? importedFunctions(bytes, find('import')) : 0;
    const sums = new Map([...GROUPS.map(([name]) => [name, 0]), ['other functions', 0]]);
    for (const [index, size] of bodySizes(bytes, find('code'), imports)) {
      const name = names.get(index) ?? '';
      const group = GROUPS.find(([, pattern]) => pattern.test(name))?.[0] ?? 'other functions';
      sums.set(group, sums.get(group) + size);
    }
    sums.set('data (strings: messages, field names, the schema; tables)', find('data')?.size ?? 0);
    groups = [...sums].map(([name, size]) => ({ name, bytes: size })).sort((a, b) => b.bytes - a.bytes);
  }
  const nameSection = find('name');
  const total = bytes.length - (nameSection ? nameSection.start + nameSection.size - nameSection.header : 0);
  return { total, sections: all.map((s) => ({ name: s.name, bytes: s.size })), groups };
}

if (process.argv[1] && process.argv[1].endsWith('wasm-size.mjs')) {
  const file = process.argv[2];
  if (!file) {
    console.error('usage: node tools/wasm-size.mjs MODULE.wasm');
    process.exit(2);
  }
  const { total, sections: parts, groups } = wasmSize(readFileSync(file));
  const line = (what, bytes) => console.log(`wasm size, ${what}: ${(bytes / 1000).toFixed(1)} KB (${(100 * bytes / total).toFixed(1)} %)`);
  console.log(`wasm size, the module without its name section: ${(total / 1000).toFixed(1)} KB`);
  for (const s of parts.filter((p) => ['code', 'data'].includes(p.name))) line(`${s.name} section`, s.bytes);
  for (const g of groups ?? []) line(g.name, g.bytes);
}
