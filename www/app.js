// The page's entry point: wires the scenario editor, the simulation worker and the views.
//
// Flow: an edit -> (debounced) the editor's scenario -> the worker simulates it -> the time
// plots, the engine view and the controller view show the result, and the URL fragment is
// updated to share it. An invalid scenario shows its reason next to the field and leaves the
// last good plots in place. Every number shown is computed by the Rust core.
//
// The worker owns the results (worker.js): one edit is one request, whose answer carries
// what the views first show (the engine profiles at the instant, the operability map and the
// runs' paths on it); later questions about the result shown (another instant, another map,
// the CSV) name its scenario, which the worker simulates again if it no longer holds it.
//
// A newer edit cancels a slow run: once the run in flight has kept the worker busy for
// CANCEL_AFTER_MS while a newer scenario waits, the worker is replaced (sim-client.js) and the
// status line says so; so is a worker whose module trapped.
//
// The instant the views show (a sample of the result) has one owner, `instant` (instant.js):
// the time plots' cursor and the engine view (its slider, a new result) set it; the engine
// view and the operability map follow it. The slider also moves the plots' cursor to its
// sample, and the cursor it moves sets the same instant again (a no-op).
import { ControllerView } from './controller-view.js';
import { CorridorView } from './corridor-view.js';
import { ScenarioEditor } from './editor.js';
import { EngineView } from './engine-view.js';
import { EnsembleView } from './ensemble/view.js';
import { dataRow } from './dom.js';
import { EditHistory } from './history.js';
import { replaceChildren } from './helpers.js';
import { SelectedInstant } from './instant.js';
import { modelStyle } from './models.js';
import { OperabilityView } from './operability-view.js';
import { lineKey } from './plot-helpers.js';
import { TimePlots } from './plots.js';
import { presetDescription } from './presets.js';
import { decodeEnsembleFragment, decodeFragment, encodeEnsemble, encodeScenario } from './share.js';
import { SimulationClient } from './sim-client.js';
import { showSummary, summariseResult, summaryDigest } from './summary.js';
import { clearStale, markStale, staleState } from './stale.js';

const DEFAULT_PRESET = 'fuel-step';
const EDIT_DEBOUNCE_MS = 150;
/**
 * How long a newer scenario waits for the run in flight (from when the worker started on it)
 * before that run is cancelled by replacing the worker. The presets run in well under that, so
 * editing or dragging a value keeps the "latest only" behaviour (a newer edit waits for the run
 * in flight, then runs, the edits in between skipped) and never replaces the worker. A run
 * still going after half a second (fine steps, many combustor cells, a long duration) is given
 * up for the newer edit: with runs that slow, the page shows the latest edit's result instead
 * of the ones in between. A new worker and module instance take about 50 ms here (up to 150),
 * less than the wait they save.
 */
const CANCEL_AFTER_MS = 500;
const MAX_IMPORT_BYTES = 1024 * 1024;
/**
 * How long after a slider's last move the views that do not follow every result of a drag
 * (the engine view, the map, the controller, the ensemble panel's base) are drawn.
 */
const LIVE_SETTLE_MS = 300;
const CUSTOM = '';

const $ = (id) => document.getElementById(id);

const client = new SimulationClient({ onRestart: workerReplaced });
const simulations = client.latestOnly('simulate', { cancelAfterMs: CANCEL_AFTER_MS });
const profileRequests = client.latestOnly('profiles');
const effectRequests = client.latestOnly('closureEffects');
const mapRequests = client.latestOnly('operability');

const state = {
  version: '',
  presets: {},
  /** What the plots show: { result, runMs, scenarioText }. */
  shown: null,
  /** Counts the scenarios shown that the worker simulated again (after it was replaced). */
  resimulations: 0,
  /** Said with the next result: why the run before it was cancelled. */
  cancelNote: '',
  /** Counts shown results, so tests (and anything else) can wait for the next one. */
  generation: 0,
  editTimer: null,
  /** The edit waiting to run is a slider's move (app.js `simulate`'s `live`). */
  live: false,
  /** When a slider last moved (performance.now()). */
  liveAt: -Infinity,
  /** The ensemble panel's follow of the scenario shown, waiting (followInEnsemble). */
  ensembleTimer: null,
  /** The views waiting for a drag to settle (settleLater). */
  settleTimer: null,
  linkUpdates: 0,
  /** The ensemble panel's spec as a fragment part (`e=...`, share.js), once it has one. */
  ensemblePart: '',
};

const instant = new SelectedInstant();
const editor = new ScenarioEditor($('editor'), { onChange: scenarioEdited });
const editHistory = makeEditHistory();
const engineView = new EngineView($('engine-view'), {
  requestProfiles: (sample) => askShown(profileRequests, { sample }),
  requestClosureEffects: (sample) => askShown(effectRequests, { sample }),
  onInstantChosen: (sample) => plots.moveCursorTo(sample),
  // Every instant it shows (from the slider, the cursor, or a new result's default).
  onInstantShown: (sample) => instant.set(sample, 'engine view'),
  onTimeChosen: (t_s) => instant.choose(t_s),
});
const operabilityView = new OperabilityView($('operability'), {
  requestMap: (query) => askShown(mapRequests, { query }),
  instant,
});
const plots = new TimePlots($('time-charts'), { onInstant: (sample) => instant.set(sample, 'cursor') });
const controllerView = new ControllerView($('controller-view'));
const corridorView = makeCorridorView();
/** The ensemble panel, made once the core has given its presets, columns and schema. */
let ensembleView = null;
instant.subscribe((sample, by) => {
  if (by === 'cursor') engineView.showSample(sample);
});

/**
 * The flight corridor panel (corridor-view.js): the corridor in a worker of its own, the runs'
 * trajectories on it from the simulation worker, about the result shown.
 */
function makeCorridorView() {
  return new CorridorView($('corridor'), {
    requestPaths: () => askShown('corridorPaths', {}),
    instant,
    download,
  });
}

// --- running scenarios ---

function scenarioEdited(immediate, { live = false } = {}) {
  editHistory.edited();
  state.live = live;
  if (live) state.liveAt = performance.now();
  scheduleRun(immediate);
}

function scheduleRun(immediate) {
  $('preset-picker').value = CUSTOM;
  clearTimeout(state.editTimer);
  state.editTimer = setTimeout(runEditedScenario, immediate ? 0 : EDIT_DEBOUNCE_MS);
}

/**
 * Runs the scenario in the editor. `origin` says why, for the history (history.js `record`):
 * by default an edit, of the editor's current gesture.
 */
function runEditedScenario(origin = { kind: 'edit', key: `edit-${editor.gesture}` }) {
  state.editTimer = null;
  const read = editor.read();
  if (read.problems) {
    const count = read.problems.length;
    setStatus(`Not simulated: ${count} field${count > 1 ? 's need' : ' needs'} attention; the plots show the last good scenario.`, 'error');
    showStale(read.problems.map(({ input }) => editor.labelOf(input)));
    return;
  }
  simulate(JSON.stringify(read.scenario, null, 2), origin, { live: state.live && origin.kind === 'edit' });
  state.live = false;
}

/** Runs `scenarioText` (`live`: a slider's value, which never cancels the run in flight). */
async function simulate(scenarioText, origin, { live = false } = {}) {
  setStatus('simulating…', 'busy');
  const args = { scenario: scenarioText, instantS: instant.chosenS, map: operabilityView.choice(), live };
  const answer = await simulations.call(args, { cancels: !live });
  // Superseded, or cancelled for a newer scenario: that one's answer decides what is shown.
  if (answer.superseded || answer.restarted) return;
  if (answer.error) {
    // A newer scenario is already on its way: its answer decides what is shown.
    if (simulations.busy || state.editTimer) return;
    const note = state.cancelNote ? ` ${state.cancelNote}` : '';
    state.cancelNote = '';
    if (answer.trapped) {
      editor.showFormError(`This scenario made the simulation core fail: ${answer.error}.`);
      setStatus(`Not simulated: ${answer.error}; its worker was replaced by a fresh one. The plots show the last good scenario.${note}`, 'error');
      return;
    }
    // The core names the field and gives the reason without the field's prefix.
    const field = answer.field;
    if (!(field && editor.showFieldError(field, answer.reason ?? answer.error))) editor.showFormError(answer.error);
    setStatus(`Not simulated: ${answer.error}. The plots show the last good scenario.${note}`, 'error');
    showStale([field ? editor.labelFor(field) : answer.error]);
    return;
  }
  show({ ...answer.ok, scenarioText, origin, live });
}

/** The status line's word on a replaced worker (sim-client.js calls it at each replacement). */
function workerReplaced({ reason, kind, busyMs, error }) {
  if (reason === 'cancelled') {
    state.cancelNote = `The previous run was cancelled after ${(busyMs / 1000).toFixed(1)} s for the newer edit (its worker was replaced).`;
    setStatus(`simulating… ${state.cancelNote}`, 'busy');
    return;
  }
  const during = {
    simulate: 'a simulation', profiles: 'the engine profiles', closureEffects: 'the margin\'s largest closure effects', operability: 'the operability map', corridorPaths: 'the runs\' trajectories on the corridor', csv: 'the CSV export',
    check: 'a scenario check', hello: 'its start', 'test-trap': 'the test of trap recovery',
  }[kind] ?? `a '${kind}' request`;
  setStatus(`${capitalised(error)} during ${during}; its worker was replaced by a fresh one, and the page carries on with it.`, 'error');
}

function capitalised(text) {
  return `${text.charAt(0).toUpperCase()}${text.slice(1)}`;
}

/**
 * Asks the worker about the result shown, named by its scenario: on `via`, a channel of
 * sim-client.js, or as one request of that kind. Not while a run is in flight: its result,
 * shown next, comes with its own profiles and map. A question about a result no longer shown
 * is answered { stale } (the result shown asks its own).
 */
async function askShown(via, args) {
  const shown = state.shown;
  await simulations.idle();
  if (state.shown !== shown) return { stale: true };
  const request = { ...args, scenario: shown.scenarioText };
  const answer = await (typeof via === 'string' ? client.request(via, request) : via.call(request));
  if (answer.resimulated) state.resimulations += 1;
  return state.shown === shown ? answer : { stale: true };
}

/**
 * Shows a simulation's answer: the result, and the engine profiles at its instant and the
 * operability map that came with it.
 */
function show({ result, runMs, scenarioText, instantSample, profiles, map, origin, live = false }) {
  const shown = { result, runMs, scenarioText };
  state.shown = shown;
  state.generation += 1;
  clearStale();
  const scenario = JSON.parse(scenarioText);
  // A view that fails says so in its panel; the others are still drawn.
  const generation = state.generation;
  const views = [
    ['summary', null, () => showGlance(result, scenario)],
    ['time plots', plots, () => plots.update(result, { durationS: scenario.duration_s, marginMin: scenario.engine_protection?.margin_min ?? null })],
    // Before the engine view, whose new instant the map then marks on the new paths.
    ['operability map', operabilityView, () => operabilityView.update(result, scenario, generation, { sample: instantSample, map })],
    ['engine view', engineView, () => engineView.update(result, instantSample, profiles)],
    ['trim and controller', controllerView, () => controllerView.update(result)],
    ['flight corridor', corridorView, () => corridorView.update(result, scenario, generation)],
    ['run notes', null, () => showRunNotes(result)],
  ];
  // A slider's move is answered with the result alone (worker.js `live`): only the time plots
  // and the run notes follow each result of a drag, and the whole answer comes once it settles.
  const failed = drawViews(live ? views.filter(([name]) => LIVE_VIEWS.has(name)) : views);
  if (live) settleLater(shown);
  const models = result.runs.map((run) => run.model).join(' and ');
  const samples = result.runs.map((run) => run.columns.t_s.length).join(' / ');
  const problems = failed.length ? ` The ${failed.join(' and ')} could not be drawn (the panel says why).` : '';
  const note = state.cancelNote ? ` ${state.cancelNote}` : '';
  state.cancelNote = '';
  setStatus(`${scenarioTitle(result.name, scenarioText)}: ${models} simulated in ${Math.round(runMs)} ms (${samples} samples), `
    + `aeroprop core ${state.version} in WebAssembly, in a worker.${note}${problems}`,
  failed.length ? 'error' : simulations.busy ? 'busy' : '');
  updateLink(shown.scenarioText, origin);
  followInEnsemble();
}

/** The views drawn at every result of a slider's drag; the others follow once it settles. */
const LIVE_VIEWS = new Set(['time plots', 'run notes']);

function dragging() {
  return performance.now() - state.liveAt < LIVE_SETTLE_MS;
}

/** Draws views ([name, view, update]); the names of those that failed (each panel says why). */
function drawViews(views) {
  const failed = [];
  for (const [name, view, update] of views) {
    try {
      update();
    } catch (error) {
      console.error(error);
      view?.showMessage(`This panel could not be drawn: ${error}.`);
      failed.push(name);
    }
  }
  return failed;
}

/**
 * Once no slider has moved for LIVE_SETTLE_MS, asks for the whole answer of the result
 * `shown` (a live one), if it is still shown: its engine view, map and controller follow.
 */
function settleLater(shown) {
  clearTimeout(state.settleTimer);
  const check = () => {
    if (state.shown !== shown) {
      state.settleTimer = null;
      return; // a newer result draws its own
    }
    const wait = LIVE_SETTLE_MS - (performance.now() - state.liveAt);
    if (wait > 0) {
      state.settleTimer = setTimeout(check, wait);
      return;
    }
    state.settleTimer = null;
    simulate(shown.scenarioText, { kind: 'restore' });
  };
  state.settleTimer = setTimeout(check, LIVE_SETTLE_MS);
}

/**
 * The ensemble panel follows the scenario shown, during a slider's drag once the results stop
 * changing (not at each result: it reads the editor and redraws its whole form).
 */
function followInEnsemble() {
  clearTimeout(state.ensembleTimer);
  state.ensembleTimer = setTimeout(() => {
    state.ensembleTimer = null;
    ensembleView?.mainScenarioChanged();
  }, dragging() ? LIVE_SETTLE_MS : 0);
}

/** The scenario's name, marked "(edited)" when it is a preset's name on a changed scenario. */
function scenarioTitle(name, scenarioText) {
  const preset = state.presets[name];
  if (!name) return 'scenario';
  return !preset || sameScenario(preset, scenarioText) ? name : `${name} (edited)`;
}

function sameScenario(a, b) {
  return JSON.stringify(JSON.parse(a)) === JSON.stringify(JSON.parse(b));
}

/**
 * Marks the plots as the last good scenario's while the fields `labels` (or a reason) keep the
 * editor's scenario from running.
 */
function showStale(labels) {
  const fields = `the field${labels.length > 1 ? 's' : ''} ${labels.join(', ')}`;
  markStale(state.shown
    ? `Stale: these results are of the last good scenario (${scenarioTitle(state.shown.result.name, state.shown.scenarioText)}); fix ${fields} to simulate the scenario in the editor.`
    : `Nothing simulated yet: fix ${fields} to simulate the scenario in the editor.`);
}

/** The ensemble panel's spec edited: the link carries it from now on (with the scenario shown). */
async function ensembleSpecChanged(specText) {
  if (!specText) return;
  state.ensemblePart = await encodeEnsemble(specText);
  if (state.shown) updateLink(state.shown.scenarioText);
}

/** Opens a run of the ensemble (normalised scenario JSON) in the main view. */
function openEnsembleRun(normalisedJson, what) {
  hideBanner();
  loadScenario(normalisedJson);
  setStatus(`Opened ${what} in the main view: simulating…`, 'busy');
  showResultsTop();
}

/**
 * Loads checked scenario JSON into the editor and runs it; `origin` as `runEditedScenario`'s
 * (by default a new entry in the history).
 */
function loadScenario(normalisedJson, presetName = CUSTOM, origin = { kind: 'load' }) {
  editor.load(JSON.parse(normalisedJson));
  $('preset-picker').value = presetName;
  clearTimeout(state.editTimer);
  runEditedScenario(origin);
}

function loadPreset(name, origin = { kind: 'load' }) {
  loadScenario(state.presets[name], name, origin);
}

/** The history's entries and the undo and redo buttons (placed at the top of the editor). */
function makeEditHistory() {
  const made = new EditHistory({
    restore: (scenarioText) => {
      hideBanner();
      const name = JSON.parse(scenarioText).name;
      const preset = state.presets[name] && sameScenario(state.presets[name], scenarioText) ? name : CUSTOM;
      loadScenario(scenarioText, preset, { kind: 'restore' });
    },
    reopen: () => openFragment(location.hash),
  });
  $('editor').prepend(made.element);
  return made;
}

// --- the layout: the summary, the preset's description, the phone's switch ---

/** The summaries shown above the plots (for tests: window.aeroprop.summary()). */
const glance = { summaries: null };

/** The run at a glance above the plots, the switch bar's digest, and the preset's description. */
function showGlance(result, scenario) {
  const summaries = summariseResult(result);
  glance.summaries = summaries;
  showSummary($('summary-table'), summaries, { protectionOn: Boolean(scenario.engine_protection) });
  $('switch-digest').textContent = summaryDigest(summaries);
  $('preset-description').textContent = presetDescription($('preset-picker').value);
}

/** The results pane from its top (the summary), shown on a phone too (an ensemble run opened). */
function showResultsTop() {
  showPane('results');
  $('results').scrollTop = 0;
  $('run-summary').scrollIntoView({ block: 'start' });
}

/**
 * On a narrow screen one pane at a time, the scenario or the results, each keeping its own
 * scroll place (the window scrolls there, so the place is saved on leaving and restored on
 * coming back); on a wide one both are side by side and the switch is not shown.
 */
const paneScroll = { scenario: 0, results: 0 };

function showPane(which) {
  const layout = $('layout');
  const current = layout.dataset.showing;
  if (current === which) return;
  paneScroll[current] = window.scrollY;
  layout.dataset.showing = which;
  for (const button of document.querySelectorAll('#view-switch [data-show]')) {
    button.setAttribute('aria-pressed', String(button.dataset.show === which));
  }
  window.scrollTo(0, paneScroll[which]);
}

function setUpViewSwitch() {
  for (const button of document.querySelectorAll('#view-switch [data-show]')) {
    button.addEventListener('click', () => showPane(button.dataset.show));
  }
  // The skip link shows the results on a phone too; it moves the focus there itself, since a
  // change of the fragment would be read as a share link (openFragment).
  document.querySelector('.skip-link').addEventListener('click', (event) => {
    event.preventDefault();
    showPane('results');
    $('results').focus({ preventScroll: true });
    $('results').scrollIntoView({ block: 'start' });
  });
}

// --- share links ---

/**
 * Opens what a fragment carries: the scenario (a broken one says why and falls back to the
 * default) and the ensemble panel's spec, restored but not run (ensemble/view.js says why).
 */
async function openFragment(hash) {
  await openScenarioFragment(hash);
  const ensemble = await decodeEnsembleFragment(hash);
  if (ensemble.none || !ensembleView) return;
  if (ensemble.error) {
    ensembleView.showMessage(`The ensemble spec in this link could not be opened: ${ensemble.error}.`);
    return;
  }
  if (await ensembleView.restore(ensemble.json)) state.ensemblePart = await encodeEnsemble(ensemble.json);
}

/**
 * Opens the fragment's scenario. One that parses but that the core refuses is put in the editor
 * with its field marked and nothing simulated (openRefusedLink); one that does not even parse
 * says why and shows the default scenario. Either way the address bar keeps the link opened
 * until the user edits.
 */
async function openScenarioFragment(hash) {
  const decoded = await decodeFragment(hash);
  if (decoded.none) {
    loadPreset(DEFAULT_PRESET, { kind: 'open' });
    return;
  }
  let problem = decoded.error;
  if (!problem) {
    const checked = await client.request('check', { scenario: decoded.json });
    if (checked.ok) {
      hideBanner();
      const name = JSON.parse(checked.ok).name;
      loadScenario(checked.ok, checked.ok === state.presets[name] ? name : CUSTOM, { kind: 'open' });
      return;
    }
    if (openRefusedLink(decoded.json, checked)) return;
    problem = `the scenario in it is not valid (${checked.error})`;
  }
  showBanner(`This share link could not be opened: ${problem}. Showing the default scenario (${DEFAULT_PRESET}) instead.`);
  loadPreset(DEFAULT_PRESET, { kind: 'open', keepAddress: true });
}

/**
 * A link whose scenario the core refuses (`checked`, its error) for a value of a field the
 * editor has: the scenario goes into the editor over the default one (so that fields the link
 * leaves out have values), that field marked; nothing runs until an edit makes it valid. False
 * when the link's JSON is not a scenario object or the field is none the editor can mend (an
 * unknown field): the caller then shows the default scenario.
 */
function openRefusedLink(json, checked) {
  const linked = JSON.parse(json);
  if (!checked.field || !linked || typeof linked !== 'object' || Array.isArray(linked)) return false;
  clearTimeout(state.editTimer);
  editor.load(mergedOver(JSON.parse(state.presets[DEFAULT_PRESET]), linked));
  if (!editor.showFieldError(checked.field, checked.reason ?? checked.error)) return false;
  $('preset-picker').value = CUSTOM;
  showBanner(`This share link's scenario is not valid: ${checked.error}. It is in the editor as the link has it, the field marked; nothing is simulated until it is fixed.`);
  setStatus(`Not simulated: ${checked.error}.`, 'error');
  showStale([checked.field ? editor.labelFor(checked.field) : checked.error]);
  return true;
}

/** `over` with `top`'s values put in (objects merged key by key, lists and values replaced). */
function mergedOver(over, top) {
  const merged = { ...over };
  for (const [key, value] of Object.entries(top)) {
    const both = [over[key], value].every((v) => v && typeof v === 'object' && !Array.isArray(v));
    merged[key] = both ? mergedOver(over[key], value) : value;
  }
  return merged;
}

/**
 * Keeps the address bar's fragment on the scenario shown, and the history (history.js) on the
 * edits: `origin` as `runEditedScenario`'s; by default the same scenario's link made again.
 */
async function updateLink(scenarioText, origin = { kind: 'link' }) {
  const update = ++state.linkUpdates;
  const fragment = await encodeScenario(JSON.stringify(JSON.parse(scenarioText)));
  if (update !== state.linkUpdates) return; // a newer scenario's link is being made
  const url = origin.keepAddress ? undefined : state.ensemblePart ? `${fragment}&${state.ensemblePart}` : fragment;
  editHistory.record(url, scenarioText, origin);
  if (!$('share-output-row').hidden) $('share-output').value = location.href;
}

async function copyLink() {
  if (!state.shown) return;
  await updateLink(state.shown.scenarioText);
  const url = location.href;
  $('share-output').value = url;
  $('share-output-row').hidden = false;
  try {
    await navigator.clipboard.writeText(url);
    setStatus('Link copied: it carries the whole scenario; opening it shows these plots again.');
  } catch {
    $('share-output').select();
    setStatus('Copy the link from the field below (the browser did not allow copying it).');
  }
}

// --- files ---

async function exportCsv() {
  if (!state.shown) return;
  // The CSV of the result shown once the run in flight, if any, is done.
  await simulations.idle();
  const answer = await askShown('csv', {});
  if (answer.error || answer.stale) {
    setStatus(`Could not export the CSV: ${answer.error ?? 'the simulation changed; try again'}.`, 'error');
    return;
  }
  download(`${fileStem()}.csv`, `${answer.ok}\n`, 'text/csv');
}

function exportScenario() {
  if (!state.shown) return;
  download(`${fileStem()}.json`, `${state.shown.scenarioText}\n`, 'application/json');
}

async function importScenario(file) {
  if (!file) return;
  const fail = (reason) => showBanner(`Could not import ${file.name}: ${reason}. The scenario shown is unchanged.`);
  if (file.size > MAX_IMPORT_BYTES) return fail(`it is larger than ${MAX_IMPORT_BYTES / 1024} KiB`);
  const text = await file.text();
  const checked = await client.request('check', { scenario: text });
  if (checked.error) return fail(checked.error);
  hideBanner();
  loadScenario(checked.ok);
}

function download(name, text, type) {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const link = document.createElement('a');
  link.href = url;
  link.download = name;
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

function fileStem() {
  const name = state.shown?.result.name || 'scenario';
  return `aeroprop-${name.replace(/[^A-Za-z0-9_-]+/g, '-')}`;
}

// --- messages ---

function setStatus(text, kind = '') {
  $('status').textContent = text;
  $('status').className = `status ${kind}`;
}

function showBanner(text) {
  $('link-message').textContent = text;
  $('link-message').hidden = false;
}

function hideBanner() {
  $('link-message').hidden = true;
}

/** Why a run stopped early (in every plot a dashed line marks it), and the events of all runs. */
function showRunNotes(result) {
  replaceChildren($('stop-notes'), result.runs.filter((run) => run.stopped).map((run) => {
    const item = document.createElement('li');
    item.className = 'banner warning';
    item.dataset.model = run.model;
    item.style.borderLeftColor = modelStyle(run.model).colour;
    item.textContent = `The ${run.model} run ${run.stopped}; its plots end there.`;
    return item;
  }));
  const events = result.runs.flatMap((run) => run.events.map((e) => ({ ...e, model: run.model })))
    .sort((a, b) => a.t_s - b.t_s);
  replaceChildren($('events-table').tBodies[0], events.map((e) => {
    const row = dataRow([e.t_s.toFixed(2), e.model, e.kind, e.detail]);
    row.dataset.model = e.model;
    row.dataset.kind = e.kind;
    row.children[1].style.color = modelStyle(e.model).colour;
    return row;
  }));
  const counts = result.runs.map((run) => `${run.model} ${run.events.length}`).join(', ');
  $('events-summary').textContent = events.length ? `Events (${counts})` : 'Events: none';
  replaceChildren($('model-legend'), [...result.runs.flatMap((run) => {
    const key = document.createElement('span');
    key.className = 'model-key';
    const style = modelStyle(run.model);
    key.style.setProperty('--model-colour', style.colour);
    key.append(lineKey({ stroke: style.colour, width: style.width, dash: style.dashes[0] }), style.label);
    return [key, ' '];
  }), '(the uncoupled line dashed, drawn over the coupled one)']);
}

// --- read-only access for tests and the curious (the page never reads it back), and one
// test hook (testTrap) ---

Object.defineProperty(window, 'aeroprop', {
  value: Object.freeze({
    get generation() { return state.generation; },
    get busy() { return simulations.busy || state.editTimer !== null || state.ensembleTimer !== null || state.settleTimer !== null || editHistory.writing; },
    get scenarioText() { return state.shown?.scenarioText ?? null; },
    /** Whether the results are marked stale, and the mark's text. */
    stale: () => staleState(),
    get runMs() { return state.shown?.runMs ?? null; },
    /** The sample every view shows (instant.js), or null before the first result. */
    get instant() { return instant.sample; },
    /** The result shown, columns as plain arrays (a number that is not finite as null; text columns, such as mode, as they are). */
    result() {
      if (!state.shown) return null;
      const { result } = state.shown;
      return structuredClone({
        ...result,
        runs: result.runs.map((run) => ({
          ...run,
          columns: Object.fromEntries(Object.entries(run.columns)
            .map(([name, values]) => [name, Array.from(values, (v) => (typeof v !== 'number' || Number.isFinite(v) ? v : null))])),
        })),
      });
    },
    plotted: (key) => plots.plotted(key),
    markers: (key) => plots.markers(key),
    /** A time plot's time axis in view ({ x: [min, max] }, s) and its series shown ({ shown: [bool] }). */
    plotView: (key) => plots.view(key),
    /** Where a time plot's marker labels were written, and its plotting area (CSS px). */
    markerLabels: (key) => plots.markerLabels(key),
    /** A time plot's horizontal reference lines (the margin's 0 and margin_min). */
    references: (key) => plots.references(key),
    /** The run at a glance: one summary per model (summary.js), as shown above the plots. */
    summary: () => structuredClone(glance.summaries),
    engineMarkers: () => engineView.markers(),
    /** The ensemble panel: its state, records, aggregates, what its plots drew, its stats. */
    ensemble: () => ensembleView?.exposed() ?? null,
    engineProfiles: () => engineView.profiles(),
    /** The operability map drawn: the map, where it is, the paths, trim and instant marks. */
    operability: () => operabilityView.exposed(),
    /** The flight corridor panel: open or not, its state, the core's corridor and the runs' trajectories. */
    corridor: () => corridorView.exposed(),
    requestsSent: () => ({ ...client.sent }),
    /** How many times the worker simulated a scenario shown again, having been replaced since. */
    resimulations: () => state.resimulations,
    /** Each replacement of the worker: [{ reason: 'cancelled' | 'trap', kind, busyMs, error? }]. */
    workerRestarts: () => structuredClone(client.restarts),
    /**
     * Test hook: the worker behaves as if a call into the module trapped (worker.js 'test-trap'),
     * so that the page replaces it; resolves to that request's answer.
     */
    testTrap: () => client.request('test-trap'),
    /** The same in the ensemble pool's first worker (the pool makes one if it has none). */
    ensembleTestTrap: () => ensembleView.pool.request('test-trap'),
  }),
});

// --- start ---

$('preset-picker').addEventListener('change', (event) => {
  if (event.target.value !== CUSTOM) {
    hideBanner();
    loadPreset(event.target.value);
  }
});
setUpViewSwitch();
$('copy-link').addEventListener('click', copyLink);
$('export-csv').addEventListener('click', exportCsv);
$('export-json').addEventListener('click', exportScenario);
$('import-json').addEventListener('change', async (event) => {
  await importScenario(event.target.files[0]);
  event.target.value = ''; // so that importing the same file again is a change
});
// Back and Forward through the page's own entries are the history's (history.js); a fragment
// typed into the address bar is opened.
window.addEventListener('hashchange', () => {
  if (editHistory.ownsEntry) return;
  editHistory.adopt();
  openFragment(location.hash);
});

const hello = await client.request('hello');
// The editor's labels, units, ranges and choices are the core's (before any scenario loads).
const schema = hello.error ? hello : await client.request('schema');
if (schema.ok) editor.useSchema(schema.ok);
if (hello.error) {
  setStatus(`The simulation core could not start: ${hello.error}`, 'error');
} else {
  state.version = hello.ok.version;
  state.presets = hello.ok.presets;
  plots.useColumns(hello.ok.columns, hello.ok.categoryColumns);
  ensembleView = new EnsembleView($('ensemble'), {
    mainScenario: () => {
      if (!state.shown) return null; // the editor holds no scenario before the first one loads
      const read = editor.read();
      return read.problems ? null : read.scenario;
    },
    presets: state.presets, columns: hello.ok.columns, openScenario: openEnsembleRun, onSpecChange: ensembleSpecChanged, download,
  });
  if (schema.ok) ensembleView.useSchema(schema.ok);
  const custom = new Option('custom (edited)', CUSTOM);
  replaceChildren($('preset-picker'), [custom, ...Object.keys(state.presets).map((name) => new Option(name, name))]);
  await openFragment(location.hash);
}
