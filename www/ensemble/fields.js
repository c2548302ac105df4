// The fields an ensemble can sweep or disperse: every number of the base scenario that the
// scenario's JSON Schema (the core's, `scenarioSchema`) declares a "number" (integers such as
// combustor_cells are left out: a value between two integers is not a scenario), by path as
// the core names it (`initial.mach`, `elevator_disturbances[0].delta_deg`,
// `controller.q_diag[2]`), with the schema's title, unit and range. Walking the base scenario
// beside the schema lists list entries that exist (a second fuel step only if there is one).

/** [{ path, title, unit, minimum, maximum }] for the normalised scenario `base`. */
export function numericFields(schema, base) {
  const out = [];
  walk(schema, base, '', out);
  return out;
}

function walk(node, value, path, out) {
  if (!node || value === null || value === undefined) return;
  if (typeof value === 'number') {
    if (isNumber(node)) out.push(describe(node, path));
    return;
  }
  if (Array.isArray(value)) {
    value.forEach((item, i) => walk(itemSchema(node, i), item, `${path}[${i}]`, out));
    return;
  }
  if (typeof value === 'object') {
    const properties = propertiesOf(node, value);
    for (const [key, child] of Object.entries(value)) {
      walk(properties[key], child, path ? `${path}.${key}` : key, out);
    }
  }
}

function isNumber(node) {
  const types = Array.isArray(node.type) ? node.type : [node.type];
  return types.includes('number');
}

/** An array's item schema: a tuple's own (`prefixItems`, the LQR weights) or the shared one. */
function itemSchema(node, i) {
  return node.prefixItems?.[i] ?? (typeof node.items === 'object' ? node.items : null);
}

/** An object's properties; for a tagged union (`oneOf`, the altitude command) the variant's. */
function propertiesOf(node, value) {
  if (node.properties) return node.properties;
  const variants = node.oneOf ?? node.anyOf ?? [];
  const variant = variants.find((v) => v.properties?.kind?.const === value.kind) ?? variants.find((v) => v.properties);
  return variant?.properties ?? {};
}

function describe(node, path) {
  return {
    path,
    title: node.title ?? node.description ?? path,
    unit: node['x-unit'] ?? '',
    minimum: node.minimum ?? null,
    maximum: node.maximum ?? null,
  };
}

/** The text a field picker shows: the path, then the schema's title and unit. */
export function fieldLabel(field) {
  const unit = field.unit ? ` (${field.unit})` : '';
  return `${field.path} — ${field.title}${unit}`;
}
