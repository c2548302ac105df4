// What every view shares about the two models the paper compares: one colour per model,
// the same in every plot, legend and table, and how numbers are written.

export const MODEL_STYLE = {
  coupled: { colour: '#1f5f8b', band: 'rgba(31, 95, 139, 0.16)', label: 'coupled' },
  uncoupled: { colour: '#d9730d', band: 'rgba(217, 115, 13, 0.16)', label: 'uncoupled' },
};

/** Quantities that are the same for both models (the altitude reference). */
export const SHARED_COLOUR = '#6b7280';

export function modelStyle(model) {
  return MODEL_STYLE[model] ?? { colour: '#555', band: 'rgba(80, 80, 80, 0.15)', label: model };
}

/** A number for a table or legend: `digits` significant figures, '–' when there is none. */
export function formatNumber(value, digits = 5) {
  if (value === null || value === undefined || !Number.isFinite(value)) return '–';
  if (value === 0) return '0';
  const magnitude = Math.abs(value);
  if (magnitude >= 1e7 || magnitude < 1e-4) return value.toExponential(digits - 1);
  const decimals = Math.max(0, digits - 1 - Math.floor(Math.log10(magnitude)));
  return value.toFixed(decimals);
}
