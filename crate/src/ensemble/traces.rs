//! Time traces for the page's fan charts: each run's margin, altitude, alpha and elevator
//! resampled on one time grid shared by every run, and their percentile bands per grid point
//! and model (docs/model.md section 12).
//!
//! A run's traces are one flat `Vec<f64>` laid out `[model][signal][point]` (models in
//! [`TRACE_MODELS`] order, signals in [`TRACE_SIGNALS`] order), so that many runs cross to the
//! page as one Float64Array. A model the scenario does not fly, a run that could not be run,
//! and every grid point after a run stopped (it left the envelope or the inlet table) are NaN:
//! the bands at a point are over the runs still flying there, and each band carries that
//! count, so that a band narrowing because runs stopped is visible as such.

use super::aggregate::percentile;
use crate::sim::{Columns, Model, Run};

/// Points of the time grid, both ends included. A fan chart is some 600 px wide, so 201 points
/// give 3 px each; at the presets' 30 s that is a point every 0.15 s, three of their 0.05 s
/// samples, which still resolves the short-period response (a period of about 0.5 s) and the
/// one-second disturbances. 1000 runs' traces are then 13 MB of doubles.
pub const TRACE_POINTS: usize = 201;

/// The models, in the order of a run's traces.
pub const TRACE_MODELS: [Model; 2] = [Model::Coupled, Model::Uncoupled];

/// The signals, in the order of a run's traces: their result column names.
pub const TRACE_SIGNALS: [&str; 4] = ["margin", "altitude_m", "alpha_deg", "delta_e_deg"];

/// Values of one run's traces: every model, signal and point.
pub const TRACE_LEN: usize = TRACE_MODELS.len() * TRACE_SIGNALS.len() * TRACE_POINTS;

/// The band percentiles (as fractions), lowest first: the 5-95 and 25-75 bands and the median.
pub const BAND_PERCENTILES: [f64; 5] = [0.05, 0.25, 0.50, 0.75, 0.95];

/// The grid: `TRACE_POINTS` instants from 0 to `duration_s`, the last exactly `duration_s`.
pub fn grid(duration_s: f64) -> Vec<f64> {
    let last = TRACE_POINTS - 1;
    (0..TRACE_POINTS)
        .map(|k| {
            if k == last {
                duration_s
            } else {
                duration_s * k as f64 / last as f64
            }
        })
        .collect()
}

fn column<'c>(columns: &'c Columns, signal: &str) -> &'c [f64] {
    match signal {
        "margin" => &columns.margin,
        "altitude_m" => &columns.altitude_m,
        "alpha_deg" => &columns.alpha_deg,
        "delta_e_deg" => &columns.delta_e_deg,
        _ => &[],
    }
}

/// `values` (sampled at the increasing times `t`) at each instant of `grid`, linear between
/// samples; NaN before the first and after the last sample (a run that stopped is not flying
/// there). An instant within a millionth of a sample interval of the last sample is the last
/// sample: the grid's end and the run's last sample are the same instant computed two ways.
pub fn resample(t: &[f64], values: &[f64], grid: &[f64]) -> Vec<f64> {
    let (Some(&first), Some(&last)) = (t.first(), t.last()) else {
        return vec![f64::NAN; grid.len()];
    };
    let slack = if t.len() > 1 {
        1e-6 * (t[1] - t[0])
    } else {
        0.0
    };
    grid.iter()
        .map(|&g| {
            if g < first - slack || g > last + slack {
                return f64::NAN;
            }
            let i = t.partition_point(|&s| s < g);
            if i == 0 {
                return values[0];
            }
            if i == t.len() {
                return values[t.len() - 1];
            }
            let (t0, t1) = (t[i - 1], t[i]);
            let w = (g - t0) / (t1 - t0);
            values[i - 1] + w * (values[i] - values[i - 1])
        })
        .collect()
}

/// One ensemble member's traces (`TRACE_LEN` values) from its runs, on `grid`.
pub fn run_traces(runs: &[Run], grid: &[f64]) -> Vec<f64> {
    let mut out = vec![f64::NAN; TRACE_LEN];
    for run in runs {
        let Some(m) = TRACE_MODELS.iter().position(|&model| model == run.model) else {
            continue;
        };
        for (s, signal) in TRACE_SIGNALS.iter().enumerate() {
            let values = resample(&run.columns.t_s, column(&run.columns, signal), grid);
            let at = trace_offset(m, s);
            out[at..at + TRACE_POINTS].copy_from_slice(&values);
        }
    }
    out
}

/// Where model `m`'s signal `s` starts in a run's traces.
pub fn trace_offset(m: usize, s: usize) -> usize {
    (m * TRACE_SIGNALS.len() + s) * TRACE_POINTS
}

/// One signal's bands for one model: per grid point, each of [`BAND_PERCENTILES`] over the
/// runs with a finite value there (NaN where there is none), and how many those are.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// `percentiles[j][k]`: percentile `BAND_PERCENTILES[j]` at grid point `k`.
    pub percentiles: Vec<Vec<f64>>,
    /// Runs with a value at each grid point (still flying there, this model computed it).
    pub flying: Vec<usize>,
}

/// The bands of `traces` (each a series of `points` values, one per run), with the
/// aggregates' own [`percentile`] (type 7): at each point the finite values sorted.
pub fn band<'t>(traces: impl IntoIterator<Item = &'t [f64]>, points: usize) -> Band {
    let mut at_point: Vec<Vec<f64>> = vec![Vec::new(); points];
    for trace in traces {
        for (k, &v) in trace.iter().take(points).enumerate() {
            if v.is_finite() {
                at_point[k].push(v);
            }
        }
    }
    let mut percentiles = vec![vec![f64::NAN; points]; BAND_PERCENTILES.len()];
    let mut flying = vec![0; points];
    for (k, values) in at_point.iter_mut().enumerate() {
        flying[k] = values.len();
        if values.is_empty() {
            continue;
        }
        values.sort_by(f64::total_cmp);
        for (j, &p) in BAND_PERCENTILES.iter().enumerate() {
            percentiles[j][k] = percentile(values, p);
        }
    }
    Band {
        percentiles,
        flying,
    }
}

/// The bands of many runs' traces (`runs` of `TRACE_LEN` values each, one after the other):
/// `bands[m][s]` for model `TRACE_MODELS[m]` and signal `TRACE_SIGNALS[s]`. Refuses a length
/// that is not `runs * TRACE_LEN`.
pub fn bands(traces: &[f64], runs: usize) -> Result<Vec<Vec<Band>>, crate::Error> {
    if traces.len() != runs * TRACE_LEN {
        return Err(crate::Error::invalid(
            "traces",
            format!("{} values are not {runs} runs of {TRACE_LEN}", traces.len()),
        ));
    }
    let series = |m: usize, s: usize| {
        let at = trace_offset(m, s);
        traces
            .chunks_exact(TRACE_LEN)
            .map(move |run| &run[at..at + TRACE_POINTS])
    };
    Ok((0..TRACE_MODELS.len())
        .map(|m| {
            (0..TRACE_SIGNALS.len())
                .map(|s| band(series(m, s), TRACE_POINTS))
                .collect()
        })
        .collect())
}
