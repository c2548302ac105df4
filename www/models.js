// What every view shares about the two models the paper compares: one colour and one line
// style per model, the same in every plot, legend and table, and how numbers are written.
//
// The models differ in more than colour, so that they stay apart in greyscale and for a
// colour-blind reader: the coupled model is drawn solid and wide, the uncoupled one dashed and
// narrower on top of it, so that where the two agree the coupled line shows between the
// uncoupled one's dashes. `dashes[variant]` is the pattern of a chart's first, second and third
// quantity (alpha and theta, or the fuel's demand, command and burning) for that model.

export const MODEL_STYLE = {
  coupled: {
    colour: '#1f5f8b', tint: '#6c9ec4', band: 'rgba(31, 95, 139, 0.16)', label: 'coupled',
    width: 2.4, dashes: [[], [2, 3], [10, 3, 2, 3]], order: 0,
  },
  uncoupled: {
    colour: '#a85100', tint: '#e09a4f', band: 'rgba(168, 81, 0, 0.14)', label: 'uncoupled',
    width: 1.4, dashes: [[7, 4], [1, 4], [4, 2, 1, 2]], order: 1,
  },
};

/** Quantities that are the same for both models (the altitude reference). */
export const SHARED_COLOUR = '#6b7280';

const OTHER = {
  colour: '#555555', tint: '#999999', band: 'rgba(80, 80, 80, 0.15)', width: 1.6, dashes: [[], [2, 3], [10, 3, 2, 3]], order: 2,
};

export function modelStyle(model) {
  return MODEL_STYLE[model] ?? { ...OTHER, label: model };
}

/** The dash pattern (canvas pixels at ratio 1) of a model's `variant`-th quantity. */
export function modelDash(model, variant = 0) {
  const { dashes } = modelStyle(model);
  return dashes[variant % dashes.length];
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
