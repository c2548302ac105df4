// The editor's limits are the core's: the scenario schema read from the page's own wasm module
// (scenarioSchema, the same as `aeroprop schema`) against every editor input's min and max, every
// select's options, and every label's title and unit. The test looks fields up in the schema
// itself, not with the editor's code.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { afterResult, selectPreset, usePage } from './support/page.mjs';
import { cli } from './support/scenario.mjs';

const session = usePage();

/** The schema from the page's wasm module (loaded here on the page's main thread). */
async function pageSchema() {
  return session.page.evaluate(async () => {
    // The module beside the page's own (www/app.js imports ./pkg/aeroprop.js).
    const app = document.querySelector('script[type="module"]').src;
    const module = await import(new URL('pkg/aeroprop.js', app).href);
    await module.default();
    return module.scenarioSchema().ok;
  });
}

/** The schema node of "a.b[3].c" ("[i]": prefixItems[i], else items); `kind` picks a oneOf branch. */
function nodeAt(schema, path, kind) {
  let node = schema;
  for (const part of path.split('.')) {
    const [, name, index] = /^([^[]+)(?:\[(\d+)\])?$/.exec(part);
    let next = node.properties?.[name];
    if (!next) {
      const branch = (node.oneOf ?? []).find((b) => b.properties?.kind?.const === kind && b.properties[name]);
      next = branch?.properties[name];
    }
    assert.ok(next, `the schema has ${path} (${part})`);
    if (index !== undefined) next = next.prefixItems?.[Number(index)] ?? next.items;
    node = next;
  }
  return node;
}

/** Every editor input with its path, limits, options, label text and unit. */
async function editorInputs() {
  return session.page.evaluate(() => [...document.querySelectorAll('#editor [data-path]')].map((input) => {
    const label = input.closest('.field')?.querySelector('label');
    const unit = label?.querySelector('.unit')?.textContent ?? '';
    return {
      path: input.dataset.path,
      id: input.id,
      tag: input.tagName,
      kind: input.closest('.command-params')?.dataset.kind,
      min: input.getAttribute('min'),
      max: input.getAttribute('max'),
      step: input.getAttribute('step'),
      options: input.tagName === 'SELECT' ? [...input.options].map((o) => [o.value, o.textContent]) : null,
      label: label ? label.textContent.slice(0, label.textContent.length - unit.length).trim() : null,
      unit,
    };
  }));
}

function expectedChoices(node) {
  if (node.oneOf?.every((b) => 'const' in b)) return node.oneOf.map((b) => [String(b.const), b.title]);
  return node.enum.map((v) => [String(v), String(v)]);
}

test('the page module\'s schema is the one `aeroprop schema` prints', async () => {
  assert.deepEqual(await pageSchema(), JSON.parse(cli(['schema'])));
});

test('every editor input has the schema\'s range, choices, title and unit', async () => {
  await selectPreset(session.page, 'fuel-step');
  // A row of each list, so that their inputs are there too.
  await afterResult(session.page, () => session.page.click('[data-add="elevator_disturbances"]'));
  await session.page.click('details.engine-params summary');
  const schema = await pageSchema();
  const inputs = await editorInputs();
  const paths = new Set(inputs.map((i) => i.path));
  for (const path of ['initial.mach', 'fuel_steps[0].t_s', 'elevator_disturbances[0].delta_deg',
    'altitude_command.rate_m_s', 'controller.q_diag[5]', 'controller.r', 'engine_params.gamma',
    'engine_params.injector_stations_m[1]', 'engine_params.combustor_cells', 'engine_params.gas_model']) {
    assert.ok(paths.has(path), `the editor has ${path}`);
  }
  let numbers = 0;
  for (const input of inputs) {
    const what = `${input.path} (#${input.id})`;
    if (input.path === 'altitude_command.kind') {
      const branches = nodeAt(schema, 'altitude_command').oneOf;
      assert.deepEqual(input.options, branches.map((b) => [b.properties.kind.const, b.title]), what);
      continue;
    }
    const node = nodeAt(schema, input.path, input.kind);
    if (input.tag === 'SELECT') {
      assert.deepEqual(input.options, expectedChoices(node), `${what}: options`);
    } else if (node.type === 'number' || node.type === 'integer' || node.type?.includes?.('number')) {
      numbers += 1;
      if (input.path === 'initial.mach') {
        // With the preset's engine, the one-dimensional one: the inlet table's range.
        const [min, max] = node['x-range-by'].ranges['one-d'];
        assert.deepEqual([Number(input.min), Number(input.max)], [min, max], what);
      } else {
        assert.equal(Number(input.min), node.minimum, `${what}: min`);
        assert.equal(Number(input.max), node.maximum, `${what}: max`);
      }
      if (node.type === 'integer') assert.equal(input.step, '1', `${what}: a whole number`);
    }
    // (An engine parameter's array element is labelled by the array's title and its number.)
    if (node.title) {
      assert.equal(input.label, node.title, `${what}: label`);
    }
    assert.equal(input.unit, node['x-unit'] ?? '', `${what}: unit`);
  }
  assert.ok(numbers > 40, `${numbers} number inputs checked`);
  assert.deepEqual(session.errors, []);
});

test('the Mach range follows the engine, as the schema says', async () => {
  await selectPreset(session.page, 'fuel-step');
  const ranges = nodeAt(await pageSchema(), 'initial.mach')['x-range-by'].ranges;
  const machRange = () => session.page.evaluate(() => {
    const mach = document.querySelector('#f-mach');
    return [Number(mach.min), Number(mach.max)];
  });
  assert.deepEqual(await machRange(), ranges['one-d']);
  await session.page.selectOption('#f-engine', 'parker-fit');
  assert.deepEqual(await machRange(), ranges['parker-fit']);
  await afterResult(session.page, () => session.page.selectOption('#f-engine', 'one-d'));
  assert.deepEqual(await machRange(), ranges['one-d']);
});

test('a value past a schema limit is refused next to its field, with that limit', async () => {
  await selectPreset(session.page, 'fuel-step');
  const schema = await pageSchema();
  const max = nodeAt(schema, 'initial.altitude_m').maximum;
  const original = await session.page.inputValue('#f-altitude');
  await session.page.fill('#f-altitude', String(max + 1));
  await session.page.waitForSelector('#f-altitude[aria-invalid="true"]');
  // The field's help, then its error (www/field-help.js).
  const id = (await session.page.getAttribute('#f-altitude', 'aria-describedby')).split(' ').at(-1);
  assert.equal(await session.page.textContent(`#${id}`), `must be at most ${max}`);
  await afterResult(session.page, () => session.page.fill('#f-altitude', original));
  assert.equal(await session.page.locator('.field-error').count(), 0);
});

test('the airframe scale factors are edited like any field, and travel in the scenario', async () => {
  const { page } = session;
  await selectPreset(page, 'fuel-step');
  for (const key of ['lift_scale', 'drag_scale', 'moment_scale', 'mass_scale', 'inertia_scale']) {
    assert.equal(await page.locator(`[data-path="vehicle_params.${key}"]`).count(), 1, key);
  }
  await page.locator('details:has(#vehicle-param-fields) > summary').click();
  await afterResult(page, () => page.fill('[data-path="vehicle_params.drag_scale"]', '1.2'));
  const scenario = JSON.parse(await page.evaluate(() => window.aeroprop.scenarioText));
  assert.equal(scenario.vehicle_params.drag_scale, 1.2);
});
