// The command line as the independent reference for the numbers the end-to-end tests check,
// and scenarios built from its presets (as JSON, or as the share-link fragment that opens them).
import { execFileSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { deflateRawSync } from 'node:zlib';

export const CLI = process.env.AEROPROP_CLI ?? 'target/release/aeroprop';
// The paper's four cases (the page lists the engine protection's presets too; tests/protection.test.mjs).
export const PRESETS = ['controller-check', 'fuel-step', 'elevator-disturbance', 'critical-engine'];

/** The command line's output for a scenario given as JSON text ('{scenario}' in `args` is its file). */
export function cli(args, scenarioText) {
  if (scenarioText === undefined) return execFileSync(CLI, args, { encoding: 'utf8' });
  const dir = mkdtempSync(join(tmpdir(), 'aeroprop-e2e-'));
  const file = join(dir, 'scenario.json');
  writeFileSync(file, scenarioText);
  return execFileSync(CLI, args.map((a) => (a === '{scenario}' ? file : a)), { encoding: 'utf8', maxBuffer: 64 << 20 });
}

/** A preset's scenario as the command line prints it, with `changes` merged in (engine_params too). */
export function presetWith(name, changes = {}) {
  const scenario = JSON.parse(cli(['preset', name]));
  return { ...scenario, ...changes, engine_params: { ...scenario.engine_params, ...changes.engine_params } };
}

/** The share-link fragment (#s=1.<base64url(deflate-raw)>) that opens `scenario`. */
export function linkFragment(scenario) {
  return `#s=1.${deflateRawSync(Buffer.from(JSON.stringify(scenario))).toString('base64url')}`;
}
