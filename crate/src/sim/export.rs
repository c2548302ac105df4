//! The CSV of runs, shared by the command line and the page, so that an export from either is
//! the same file: one row per sample, both models stacked. The run report in JSON is built
//! above, at the interface.

use super::result::{Run, NUMERIC_COLUMNS};
use serde::Serialize;
use std::fmt::Write;

/// Position of `mode` in the CSV: right after `margin` (the column order is an interface).
const MODE_AFTER: &str = "margin";
/// Position of `protection` (the engine protection's limit, a text column): last, after the
/// temperature it watches.
const PROTECTION_AFTER: &str = "tt4_k";
/// Position of `margin_limit` (which part of the margin governs, a text column): last, after
/// the two parts.
const MARGIN_LIMIT_AFTER: &str = "margin_pressure";

/// The CSV header: the first result columns in their published order, `mode`, `model`, then extensions.
pub fn csv_header() -> String {
    let mut names: Vec<&str> = Vec::new();
    for name in NUMERIC_COLUMNS {
        names.push(name);
        if name == MODE_AFTER {
            names.push("mode");
            names.push("model");
        }
        if name == PROTECTION_AFTER {
            names.push("protection");
        }
        if name == MARGIN_LIMIT_AFTER {
            names.push("margin_limit");
        }
    }
    names.join(",")
}

/// CSV of one or more runs, rows of each run in turn. Numbers are written in Rust's shortest
/// round-trip form; a quantity the model does not compute is an empty field.
pub fn csv(runs: &[Run]) -> String {
    let mut out = csv_header();
    out.push('\n');
    for run in runs {
        let numeric = run.columns.numeric();
        let model = serde_plain(&run.model);
        for row in 0..run.columns.len() {
            let mut first = true;
            for (name, values) in numeric.iter() {
                if !first {
                    out.push(',');
                }
                first = false;
                let v = values[row];
                if v.is_finite() {
                    let _ = write!(out, "{v}");
                }
                if *name == MODE_AFTER {
                    let _ = write!(out, ",{},{model}", serde_plain(&run.columns.mode[row]));
                }
                if *name == PROTECTION_AFTER {
                    let _ = write!(out, ",{}", serde_plain(&run.columns.protection[row]));
                }
                if *name == MARGIN_LIMIT_AFTER {
                    let _ = write!(out, ",{}", serde_plain(&run.columns.margin_limit[row]));
                }
            }
            out.push('\n');
        }
    }
    out
}

/// The engine mode's name as in JSON and CSV.
pub fn mode_name(mode: crate::engine::Mode) -> String {
    serde_plain(&mode)
}

/// The engine protection's limit's name as in JSON and CSV.
pub fn limiter_name(limiter: super::protection::Limiter) -> String {
    serde_plain(&limiter)
}

/// A unit enum's serde name (`scram`, `coupled`, ...).
fn serde_plain<T: Serialize>(value: &T) -> String {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::String(s)) => s,
        _ => String::new(),
    }
}
