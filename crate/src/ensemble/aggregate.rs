//! Aggregates of an ensemble's runs, per model: the probability of unstart with its 95 %
//! Wilson interval, percentiles of each outcome, and each input's rank correlation with each
//! outcome (which input drives the result). Computed from the runs alone, in index order.

use super::outcomes::OUTCOME_NAMES;
use super::RunRecord;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The percentiles reported, as their JSON keys.
pub const PERCENTILES: [(&str, f64); 3] = [("5", 0.05), ("50", 0.50), ("95", 0.95)];
/// The two-sided 95 % point of the standard normal.
const Z95: f64 = 1.959_963_984_540_054;

pub type Aggregates = BTreeMap<String, ModelAggregates>;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelAggregates {
    /// Runs with outcomes for this model.
    pub runs: usize,
    /// Runs that could not be run at all (no trim, no controller: each run says why); they are
    /// left out of every other figure here.
    pub failed_runs: usize,
    pub unstarted: usize,
    /// unstarted / runs; null when no run has outcomes for this model.
    pub p_unstart: Option<f64>,
    pub p_unstart_ci95: Option<[f64; 2]>,
    /// {outcome: {"5", "50", "95"}}; an outcome no run has (no unstart) is absent.
    pub percentiles: BTreeMap<String, BTreeMap<String, f64>>,
    /// {input path: {outcome: Spearman's rho}}; null where either side does not vary.
    pub rank_correlations: BTreeMap<String, BTreeMap<String, Option<f64>>>,
}

pub fn aggregates(runs: &[RunRecord]) -> Aggregates {
    aggregates_of(runs, &[])
}

/// The aggregates of every model some run has outcomes for and of every one of `models`
/// (the ensemble's own), so that an ensemble whose runs all failed still says how many.
pub fn aggregates_of(runs: &[RunRecord], models: &[String]) -> Aggregates {
    let mut models: Vec<&String> = runs
        .iter()
        .flat_map(|r| r.outcomes.keys())
        .chain(models)
        .collect();
    models.sort();
    models.dedup();
    models
        .into_iter()
        .map(|model| (model.clone(), model_aggregates(runs, model)))
        .collect()
}

fn model_aggregates(runs: &[RunRecord], model: &str) -> ModelAggregates {
    let with: Vec<&RunRecord> = runs
        .iter()
        .filter(|r| r.outcomes.contains_key(model))
        .collect();
    let n = with.len();
    let unstarted = with.iter().filter(|r| r.outcomes[model].unstarted).count();
    let mut percentiles = BTreeMap::new();
    for name in OUTCOME_NAMES {
        let mut values: Vec<f64> = with
            .iter()
            .filter_map(|r| r.outcomes[model].value(name))
            .collect();
        if values.is_empty() {
            continue;
        }
        values.sort_by(f64::total_cmp);
        let row = PERCENTILES
            .iter()
            .map(|(key, p)| (key.to_string(), percentile(&values, *p)))
            .collect();
        percentiles.insert(name.to_string(), row);
    }
    let mut rank_correlations = BTreeMap::new();
    let inputs: Vec<&String> = with
        .first()
        .map(|r| r.inputs.keys().collect())
        .unwrap_or_default();
    for input in inputs {
        let mut row = BTreeMap::new();
        for name in OUTCOME_NAMES.iter().chain(&["unstarted"]) {
            // Runs where both the input and the outcome exist.
            let pairs: Vec<(f64, f64)> = with
                .iter()
                .filter_map(|r| {
                    let o = &r.outcomes[model];
                    let y = if *name == "unstarted" {
                        Some(f64::from(u8::from(o.unstarted)))
                    } else {
                        o.value(name)
                    };
                    Some((*r.inputs.get(input)?, y?))
                })
                .collect();
            row.insert(name.to_string(), spearman(&pairs));
        }
        rank_correlations.insert(input.clone(), row);
    }
    let (p, ci) = wilson(unstarted, n);
    ModelAggregates {
        runs: n,
        failed_runs: runs.iter().filter(|r| r.outcomes.is_empty()).count(),
        unstarted,
        p_unstart: (n > 0).then_some(p),
        p_unstart_ci95: (n > 0).then_some(ci),
        percentiles,
        rank_correlations,
    }
}

/// The `p` quantile of sorted `values`, linear between order statistics (Hyndman and Fan's
/// type 7, NumPy's default).
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let k = h.floor() as usize;
    match sorted.get(k + 1) {
        Some(next) => sorted[k] + (h - k as f64) * (next - sorted[k]),
        None => sorted[k],
    }
}

/// The proportion k/n and its 95 % Wilson score interval (Wilson 1927), which stays inside
/// [0, 1] and is not empty at k = 0 or k = n. NaN for n = 0.
pub fn wilson(k: usize, n: usize) -> (f64, [f64; 2]) {
    if n == 0 {
        return (f64::NAN, [f64::NAN; 2]);
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = Z95 * Z95;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = Z95 / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    (p, [(centre - half).max(0.0), (centre + half).min(1.0)])
}

/// Spearman's rank correlation: Pearson's of the ranks, ties given their mean rank (as SciPy's
/// `spearmanr`); `None` for fewer than two pairs or a side that does not vary.
pub fn spearman(pairs: &[(f64, f64)]) -> Option<f64> {
    if pairs.len() < 2 {
        return None;
    }
    let xs = ranks(&pairs.iter().map(|p| p.0).collect::<Vec<_>>());
    let ys = ranks(&pairs.iter().map(|p| p.1).collect::<Vec<_>>());
    pearson(&xs, &ys)
}

fn ranks(values: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    let mut ranks = vec![0.0; values.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && values[order[j + 1]] == values[order[i]] {
            j += 1;
        }
        // Ranks i+1 ..= j+1 share their mean.
        let mean = (i + j) as f64 / 2.0 + 1.0;
        for &k in &order[i..=j] {
            ranks[k] = mean;
        }
        i = j + 1;
    }
    ranks
}

fn pearson(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    (sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
}
