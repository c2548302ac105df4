// What each preset is for, shown under the preset picker: what the paper shows (for its four
// cases) and what this model shows, in a sentence or two. The numbers are those of the
// README's presets table and docs/protection.md (each asserted there by crate/src/sim/presets.rs
// and the protection tests); a preset without an entry is named only.

export const PRESET_DESCRIPTIONS = {
  'controller-check': {
    paper: 'the altitude follows a climb command with about 2 s of delay, the attitude steady.',
    model: 'a 3.79 m/s climb followed with 1.96 s of lag and no overshoot; α steady to 0.01° during the climb.',
  },
  'fuel-step': {
    paper: 'a stage-1 fuel step makes the thrust rise and fall; the moment and δe move only when coupled, α and θ change slightly when coupled; the coupled air flow is lower.',
    model: 'thrust 29.0 → 55.1 kN/m and back; the coupled thrust moment rises by 67.5 kN·m/m and δe peaks at 2.62° (0.22° uncoupled); α moves 0.31° coupled, 0.09° uncoupled.',
  },
  'elevator-disturbance': {
    paper: 'δe returns quickly, the moment balance is broken briefly, and the thrust oscillates with the attitude and settles.',
    model: 'δe back within 0.05° in 2 s; a pitching-moment kick of 8.6 kN·m/m, back to about 0 in 1 s; the coupled thrust falls by 2.4 N/m as α dips 0.002°.',
  },
  'critical-engine': {
    paper: 'the uncoupled margin keeps growing, while the coupled inlet unstarts at 15 s.',
    model: 'both margins grow (0.038 → 0.32 at 15 s → 0.45 and 0.44 at 30 s) and neither inlet unstarts: a known divergence from the paper (docs/model.md).',
  },
  acceleration: {
    model: 'not a case of the paper. From Mach 5 at 22 km a constant-q climb while the stage-1 demand, scheduled in Mach, rises by 0.3 to Mach 5.28, unprotected: the coupled inlet unstarts at 28.7 s (the uncoupled at 27.6 s) and the vehicle ends at Mach 5.103.',
  },
  'acceleration-protected': {
    model: 'not a case of the paper. The same acceleration with the engine protection: the margin loop takes hold at 25.1 s and the temperature loop later; the inlet stays started and the vehicle ends at Mach 5.282.',
  },
  'critical-engine-protected': {
    model: 'not a case of the paper. The critical case with the engine protection, which shifts fuel to stage 2 from the first step (the trim\'s margin is 0.038) and lets go at 5.1 s.',
  },
  ascent: {
    model: 'not a case of the paper. From Mach 4.5 towards 6.5 at 70 kPa, gains and stage-1 fuel scheduled in Mach, the demand passing the unstart boundary between Mach 5 and 5.25, unprotected: both inlets unstart at 177.3 s near Mach 5.18; the coupled vehicle slows and leaves the inlet table at 365.6 s.',
  },
  'ascent-protected': {
    model: 'not a case of the paper. The same ascent with the engine protection: the inlet stays started (lowest margin 0.154) and the temperature limit (2400 K) holds the vehicle near Mach 5.83 at 400 s, short of 6.5.',
  },
};

/** The description of a preset as one paragraph's text, or a note for a scenario of one's own. */
export function presetDescription(name) {
  if (!name) return 'A scenario of your own (edited, imported or opened from a link): the summary and the plots are its run.';
  const entry = PRESET_DESCRIPTIONS[name];
  if (!entry) return `Preset ${name}.`;
  const paper = entry.paper ? `The paper shows: ${entry.paper} ` : '';
  return `${name}. ${paper}This model: ${entry.model}`;
}
