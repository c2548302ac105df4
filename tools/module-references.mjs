// The references one file of the page makes to others, found by reading it as its language
// does, so that tools/site.mjs can give every asset a content-hashed name without a list of
// files: in JavaScript the static and dynamic imports' specifiers, `export ... from`, and
// `new URL('...', import.meta.url)` (how the page names its workers and how the wasm-bindgen
// glue names its .wasm); in CSS `url(...)` and `@import`. Each reference is the string's
// position in the text, to be replaced in place.
//
// JavaScript is tokenised (comments, strings, template literals and regular expressions
// skipped as such), not searched with a pattern: a specifier-like string in a comment is not
// a reference, and an `import.meta.url` the hashing cannot follow (a computed `new URL`, a
// computed dynamic import) is an error rather than a file left out of the site.

const KEYWORDS_BEFORE_EXPRESSION = new Set(['return', 'typeof', 'instanceof', 'in', 'of', 'new',
  'delete', 'void', 'throw', 'case', 'do', 'else', 'yield', 'await', 'extends']);

/** JavaScript tokens that matter here: { type: 'name' | 'string' | 'punct' | 'other', value, start, end }. */
export function tokenize(source) {
  const tokens = [];
  const braces = []; // 'block' or 'template' for each open `{` / `${`
  let i = 0;
  const push = (type, value, start) => tokens.push({ type, value, start, end: i });
  while (i < source.length) {
    const c = source[i];
    const start = i;
    if (/\s/.test(c)) { i++; continue; }
    if (source.startsWith('//', i)) { i = lineEnd(source, i); continue; }
    if (source.startsWith('/*', i)) { i = blockCommentEnd(source, i); continue; }
    if (c === '"' || c === "'") {
      i = stringEnd(source, i);
      push('string', source.slice(start + 1, i - 1), start);
      continue;
    }
    if (c === '`' || (c === '}' && braces.at(-1) === 'template')) {
      if (c === '}') braces.pop();
      i = templateChunkEnd(source, i + 1);
      if (source.startsWith('${', i - 2)) braces.push('template');
      push('other', 'template', start);
      continue;
    }
    if (c === '/' && regexAllowed(tokens.at(-1))) {
      i = regexEnd(source, i);
      push('other', 'regex', start);
      continue;
    }
    if (/[A-Za-z_$\u0080-\uffff]/.test(c)) {
      while (i < source.length && /[\w$\u0080-\uffff]/.test(source[i])) i++;
      push('name', source.slice(start, i), start);
      continue;
    }
    if (/[0-9]/.test(c)) {
      while (i < source.length && /[\w.]/.test(source[i])) i++;
      push('other', 'number', start);
      continue;
    }
    if (c === '{') braces.push('block');
    if (c === '}') braces.pop();
    i++;
    push('punct', c, start);
  }
  return tokens;
}

function lineEnd(source, i) {
  const end = source.indexOf('\n', i);
  return end < 0 ? source.length : end;
}

function blockCommentEnd(source, i) {
  const end = source.indexOf('*/', i + 2);
  if (end < 0) throw new Error(`unterminated comment at offset ${i}`);
  return end + 2;
}

function stringEnd(source, i) {
  const quote = source[i];
  for (let j = i + 1; j < source.length; j++) {
    if (source[j] === '\\') j++;
    else if (source[j] === quote) return j + 1;
    else if (source[j] === '\n') break;
  }
  throw new Error(`unterminated string at offset ${i}`);
}

/** From inside a template literal to just after its closing backtick or its next `${`. */
function templateChunkEnd(source, i) {
  for (let j = i; j < source.length; j++) {
    if (source[j] === '\\') j++;
    else if (source[j] === '`') return j + 1;
    else if (source[j] === '$' && source[j + 1] === '{') return j + 2;
  }
  throw new Error(`unterminated template literal at offset ${i}`);
}

/** A `/` starts a regular expression where an expression may start, else it divides. */
function regexAllowed(previous) {
  if (!previous) return true;
  if (previous.type === 'name') return KEYWORDS_BEFORE_EXPRESSION.has(previous.value);
  if (previous.type === 'punct') return !')]}'.includes(previous.value);
  return false;
}

function regexEnd(source, i) {
  let inClass = false;
  for (let j = i + 1; j < source.length; j++) {
    const c = source[j];
    if (c === '\\') j++;
    else if (c === '[') inClass = true;
    else if (c === ']') inClass = false;
    else if (c === '/' && !inClass) {
      j++;
      while (j < source.length && /\w/.test(source[j])) j++;
      return j;
    }
    else if (c === '\n') break;
  }
  throw new Error(`unterminated regular expression at offset ${i}`);
}

/**
 * The references of a JavaScript module: [{ specifier, start, end, kind }], kind 'import'
 * (static, re-export or dynamic: a module of the graph) or 'url' (`new URL(s, import.meta.url)`:
 * a worker's module or any other asset). start/end span the specifier's characters.
 */
export function jsReferences(source) {
  const t = tokenize(source);
  const refs = [];
  const at = (k, type, value) => t[k] && t[k].type === type && (value === undefined || t[k].value === value);
  const ref = (k, kind) => refs.push({ specifier: t[k].value, start: t[k].start + 1, end: t[k].end - 1, kind });
  const importMetaUrl = (k) => at(k, 'name', 'import') && at(k + 1, 'punct', '.') && at(k + 2, 'name', 'meta') &&
    at(k + 3, 'punct', '.') && at(k + 4, 'name', 'url');
  const followed = new Set(); // token indices of the `import` of import.meta.url followed here
  for (let k = 0; k < t.length; k++) {
    const afterDot = at(k - 1, 'punct', '.');
    if (at(k, 'name', 'new') && at(k + 1, 'name', 'URL') && at(k + 2, 'punct', '(') && at(k + 3, 'string') &&
        at(k + 4, 'punct', ',') && importMetaUrl(k + 5) && at(k + 10, 'punct', ')')) {
      ref(k + 3, 'url');
      followed.add(k + 5);
    } else if (at(k, 'name', 'import') && !afterDot) {
      if (at(k + 1, 'punct', '(')) {
        if (!at(k + 2, 'string') || !(at(k + 3, 'punct', ')') || at(k + 3, 'punct', ','))) {
          throw new Error(`a dynamic import() with a computed specifier at offset ${t[k].start}: the site cannot hash what it loads`);
        }
        ref(k + 2, 'import');
      } else if (at(k + 1, 'string')) {
        ref(k + 1, 'import');
      } else if (!at(k + 1, 'punct', '.')) {
        const from = fromClause(t, k + 1);
        if (from >= 0) ref(from, 'import');
      }
    } else if (at(k, 'name', 'export') && !afterDot && (at(k + 1, 'punct', '{') || at(k + 1, 'punct', '*'))) {
      const from = fromClause(t, k + 1);
      if (from >= 0) ref(from, 'import');
    }
  }
  for (let k = 0; k < t.length; k++) {
    if (importMetaUrl(k) && !followed.has(k) && !at(k - 1, 'punct', '.')) {
      throw new Error(`import.meta.url used other than as new URL('<relative path>', import.meta.url) at offset ${t[k].start}: the site cannot hash what it names`);
    }
  }
  return refs;
}

/**
 * The index of the specifier string of the `from` clause of an import or export whose
 * clause starts at token k (`{ a, b as c }`, `* as ns`, `name, { ... }`), or -1 when the
 * declaration has none (`export { a }`).
 */
function fromClause(t, k) {
  for (let j = k; j < t.length && j < k + 2000; j++) {
    if (t[j].type === 'name' && t[j].value === 'from' && t[j + 1]?.type === 'string') return j + 1;
    if (t[j].type === 'punct' && t[j].value === ';') return -1;
    // A declaration ends at the first name after its closing brace that is not `from`.
    if (t[j].type === 'punct' && t[j].value === '}' && !(t[j + 1]?.type === 'name' && t[j + 1].value === 'from')) return -1;
  }
  return -1;
}

/** The references of a style sheet: `url(...)` and `@import "..."`, same shape as jsReferences'. */
export function cssReferences(source) {
  const refs = [];
  const withoutComments = source.replace(/\/\*[\s\S]*?\*\//g, (comment) => ' '.repeat(comment.length));
  const pattern = /url\(\s*(["']?)([^"')\s]+)\1\s*\)|@import\s+(["'])([^"']+)\3/g;
  for (const m of withoutComments.matchAll(pattern)) {
    const specifier = m[2] ?? m[4];
    const start = m.index + m[0].indexOf(specifier);
    refs.push({ specifier, start, end: start + specifier.length, kind: 'url' });
  }
  return refs;
}
