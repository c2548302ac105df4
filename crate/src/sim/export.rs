//! The CSV of runs, shared by the command line and the page, so that an export from either is
//! the same file: one row per sample, both models stacked. The run report in JSON is built
//! above, at the interface.

use super::result::{Run, RESULT_COLUMNS};

/// The run's model, a column of the CSV only (the JSON has a run per model): right after
/// `mode` (the column order is an interface).
const MODEL_AFTER: &str = "mode";

/// The CSV header: the result columns in their published order ([`RESULT_COLUMNS`]), `model`
/// after `mode`.
pub fn csv_header() -> String {
    let mut names: Vec<&str> = Vec::new();
    for column in &RESULT_COLUMNS {
        names.push(column.name());
        if column.name() == MODEL_AFTER {
            names.push("model");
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
        let model = crate::names::name(&run.model);
        for row in 0..run.columns.len() {
            for (i, (name, text)) in run.columns.texts(row).iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                out.push_str(text.as_deref().unwrap_or_default());
                if *name == MODEL_AFTER {
                    out.push(',');
                    out.push_str(&model);
                }
            }
            out.push('\n');
        }
    }
    out
}
