// The scenario editor's fixed fields, one row each, in the order the form shows them: the
// input's id (`f-<id>`), the field's path in the scenario JSON, and the input's step, the
// granularity its arrows move in (no step: a choice). Grouped by the element of index.html
// that holds them (`data-fields`). Everything else about a field (label, unit, range,
// choices, description) is the core's scenario schema's (editor.js `useSchema`).
//
// A row's options: `text` a text input; `wide` the field spans the row; `optional` a number
// that may be left empty (its placeholder says what empty means).
export const FIXED_FIELDS = {
  scenario: [
    ['name', 'name', null, { text: true, wide: true }],
  ],
  'operating-point': [
    ['mach', 'initial.mach', 0.1],
    ['altitude', 'initial.altitude_m', 100],
    ['trim', 'initial.trim'],
    ['phi1', 'initial.phi1', 0.01],
    ['phi2', 'initial.phi2', 0.01],
    ['atmosphere', 'atmosphere'],
  ],
  'models-and-time': [
    ['coupling', 'coupling'],
    ['engine', 'engine'],
    ['duration', 'duration_s', 1],
    ['dt', 'dt_s', 0.001],
    ['sample', 'sample_s', 0.01],
  ],
  step: [
    ['step-t', 'altitude_command.t_s', 0.5],
    ['step-delta', 'altitude_command.delta_m', 10],
  ],
  ramp: [
    ['ramp-start', 'altitude_command.start_s', 0.5],
    ['ramp-end', 'altitude_command.end_s', 0.5],
    ['ramp-rate', 'altitude_command.rate_m_s', 1],
  ],
  'constant-q-climb': [
    ['cq-start', 'altitude_command.start_s', 0.5],
    ['cq-end', 'altitude_command.end_s', 0.5],
    ['cq-accel', 'altitude_command.acceleration_m_s2', 0.1, { optional: 'trim\'s' }],
  ],
  controller: [
    ['r', 'controller.r', 0.1],
    ['design-model', 'controller.design_model'],
    ['shape-rate', 'command_shaping.climb_rate_max_m_s', 1],
    ['shape-accel', 'command_shaping.vertical_accel_max_m_s2', 0.1],
    ['shape-rate-change', 'command_shaping.rate_change_max_m_s', 0.5],
  ],
};

/**
 * The columns of a list's rows: the field of an element and its step, as above (`integer` a
 * choice of whole numbers). A row's inputs get their path and id when it is drawn.
 */
export const LIST_FIELDS = {
  fuel_steps: [
    ['t_s', 0.5],
    ['stage', null, { integer: true }],
    ['delta_phi', 0.01],
    ['ramp_s', 0.1],
  ],
  elevator_disturbances: [
    ['start_s', 0.5],
    ['end_s', 0.5],
    ['delta_deg', 0.05],
  ],
};
