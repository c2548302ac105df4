// Small helpers the page's modules share: scenario field paths ("fuel_steps[0].t_s"), and loops
// for data of any allowed size. A run has up to 200 001 samples per model, and a spread of that
// many values into a function's arguments (`Math.min(...values)`, `node.append(...rows)`,
// `String.fromCharCode(...bytes)`) throws "RangeError: Maximum call stack size exceeded";
// nothing in www/ passes an array's elements as arguments, these loop.

/** The smallest and largest finite numbers in `lists` (arrays or iterables of them): [min, max], or null. */
export function finiteExtent(lists) {
  let min = Infinity;
  let max = -Infinity;
  for (const values of lists) {
    for (const v of values) {
      if (!Number.isFinite(v)) continue;
      if (v < min) min = v;
      if (v > max) max = v;
    }
  }
  return min <= max ? [min, max] : null;
}

/** `parent.replaceChildren(...nodes)` for any number of nodes (or strings). */
export function replaceChildren(parent, nodes) {
  const fragment = document.createDocumentFragment();
  for (const node of nodes) fragment.append(node);
  parent.replaceChildren(fragment);
}

/** A scenario field's path as its parts: "fuel_steps[0].t_s" -> ["fuel_steps", 0, "t_s"]. */
export function pathParts(path) {
  return path.match(/[^.[\]]+/g).map((part) => (/^\d+$/.test(part) ? Number(part) : part));
}

/** The value at a field's path in `object` ("fuel_steps[0].t_s"), undefined where there is none. */
export function getPath(object, path) {
  return pathParts(path).reduce((value, part) => (value == null ? undefined : value[part]), object);
}
