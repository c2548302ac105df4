// The page's entry point. It loads the wasm core and shows the trimmed operating point for the
// flight condition in the form; everything numeric is computed by the Rust core.
import init, { trim, version } from './pkg/aeroprop.js';

const $ = (id) => document.getElementById(id);

const ROWS = [
  ['mach', 'Mach', 3], ['velocity_m_s', 'velocity (m/s)', 1], ['altitude_m', 'altitude (m)', 0],
  ['alpha_deg', 'alpha = theta (deg)', 4], ['delta_e_deg', 'elevator (deg)', 4],
  ['phi1', 'phi1', 4], ['thrust_N_per_m', 'thrust (N/m)', 0], ['margin', 'safety margin', 3],
  ['mode', 'engine mode', null],
];

function showTrim() {
  const query = {
    mach: Number($('op-mach').value),
    altitude_m: Number($('op-altitude').value),
    engine: $('op-engine').value,
  };
  const answer = trim(JSON.stringify(query));
  const table = $('op-table');
  if (answer.error) {
    $('op-status').textContent = answer.error;
    $('op-status').className = 'error';
    return;
  }
  const t = answer.ok;
  table.tBodies[0].replaceChildren(...ROWS.map(([key, label, digits]) => {
    const row = document.createElement('tr');
    const value = t[key];
    const text = value === null || value === undefined ? '—'
      : digits === null ? String(value) : Number(value).toFixed(digits);
    row.innerHTML = `<th scope="row">${label}</th><td data-key="${key}">${text}</td>`;
    return row;
  }));
  table.hidden = false;
  $('op-status').textContent = `trimmed by aeroprop core ${version()} (WebAssembly)`;
  $('op-status').className = '';
}

await init();
$('op-form').addEventListener('input', showTrim);
showTrim();
