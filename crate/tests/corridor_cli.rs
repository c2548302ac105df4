//! `aeroprop corridor` on the command line: the default corridor runs, its JSON field names and
//! CSV columns are those documented (docs/corridor.md), the picture docs/corridor.md draws of
//! it is its cells, and a bad flag is refused naming it.

mod common;

use common::aeroprop;
use serde_json::Value;

fn corridor(args: &[&str]) -> std::process::Output {
    let mut all = vec!["corridor"];
    all.extend_from_slice(args);
    aeroprop(&all, None)
}

fn refused(args: &[&str], flag: &str) {
    let out = corridor(args);
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(out.stdout.is_empty());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(flag), "{args:?}: {err:?} does not name {flag}");
}

#[test]
fn the_default_corridor_runs_with_the_documented_fields() {
    let out = corridor(&["--jobs", "2"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["law"], "level");
    assert_eq!(v["height_axis"], "q_pa");
    assert_eq!(v["mach"].as_array().unwrap().len(), 13);
    assert_eq!(v["q_pa"].as_array().unwrap().len(), 9);
    let cells: Vec<&Value> = v["cells"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|row| row.as_array().unwrap())
        .collect();
    assert_eq!(cells.len(), 13 * 9);
    for cell in &cells {
        for key in [
            "mach",
            "altitude_m",
            "q_pa",
            "trimmable",
            "phi1",
            "alpha_deg",
            "delta_e_deg",
            "margin",
            "margin_limit",
            "tt4_k",
            "max_accel_m_s2",
            "max_accel_phi1",
            "max_accel_bound",
        ] {
            assert!(cell.get(key).is_some(), "{key} in {cell}");
        }
        // `reason` is there exactly when the cell does not trim.
        assert_eq!(
            cell["trimmable"] == false,
            cell.get("reason").is_some(),
            "{cell}"
        );
    }
    assert_eq!(
        picture(&v),
        documented_picture(),
        "docs/corridor.md's picture of the default corridor"
    );
    let boundaries = v["boundaries"].as_array().unwrap();
    assert!(!boundaries.is_empty());
    for key in [
        "along",
        "mach",
        "q_pa",
        "altitude_m",
        "trimmable_at",
        "untrimmable_at",
        "reason",
    ] {
        assert!(boundaries[0].get(key).is_some(), "{key}");
    }
}

#[test]
fn the_csv_form_has_one_row_per_cell() {
    let out = corridor(&[
        "--mach",
        "5:6:2",
        "--q-pa",
        "60000:70000:2",
        "--format",
        "csv",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().filter(|l| !l.is_empty()).collect();
    assert_eq!(lines[0], aeroprop::api::CORRIDOR_COLUMNS.join(","));
    assert_eq!(lines.len(), 1 + 4);
    let columns = lines[0].split(',').count();
    assert!(lines.iter().all(|l| l.split(',').count() == columns));
    assert!(lines[1].starts_with("0,0,5,"), "{}", lines[1]);
}

#[test]
fn bad_flags_are_refused_naming_the_flag() {
    refused(&["--mach", "3:7:4"], "--mach");
    refused(&["--mach", "4:7"], "--mach");
    refused(&["--q-pa", "1000:70000:4"], "--q-pa");
    refused(
        &["--q-pa", "30000:70000:4", "--altitude-m", "20000:30000:4"],
        "--altitude-m",
    );
    refused(&["--phi1", "0.4", "--accel-m-s2", "1"], "--accel-m-s2");
    refused(&["--margin-min", "1.5"], "--margin-min");
    refused(&["--phi1-max", "3"], "--phi1-max");
    refused(&["--jobs", "0"], "--jobs");
    refused(&["--format", "xml"], "--format");
}

#[test]
fn a_json_error_names_the_field() {
    let out = aeroprop(
        &["corridor", "--mach", "3:7:4", "--error-format", "json"],
        None,
    );
    assert!(!out.status.success());
    let v: Value = serde_json::from_slice(&out.stderr).unwrap();
    assert_eq!(v["kind"], "invalid-input");
    assert_eq!(v["field"], "--mach");
}

/// One letter per reason or limit, as docs/corridor.md's key gives them.
fn letter(name: &Value) -> &'static str {
    match name.as_str() {
        Some("unstarted") => "U",
        Some("alpha-outside-inlet-table") => "T",
        Some("alpha-outside-fits") => "F",
        Some("insufficient-thrust") => "H",
        Some("elevator-limit") => "E",
        Some("no-trim") => "N",
        Some("margin") => "M",
        Some("fuel-cap") => "C",
        Some("peak") => "K",
        Some("length") => "L",
        Some("pressure") => "P",
        _ => "-",
    }
}

/// One grid of the picture: Mach across, dynamic pressure (kPa) down from the highest.
fn grid(v: &Value, title: &str, symbol: &dyn Fn(&Value) -> &'static str) -> Vec<String> {
    let mut lines = vec![title.to_string()];
    let machs = v["mach"].as_array().unwrap();
    let header: String = machs
        .iter()
        .map(|m| format!("{:>5.2}", m.as_f64().unwrap()))
        .collect();
    lines.push(format!("{:>7}{header}", "kPa"));
    let q = v["q_pa"].as_array().unwrap();
    for i in (0..q.len()).rev() {
        let row: String = v["cells"][i]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| format!("{:>5}", symbol(c)))
            .collect();
        let kpa = (q[i].as_f64().unwrap() / 1000.0).round();
        lines.push(format!("{kpa:>7}{row}"));
    }
    lines
}

fn picture(v: &Value) -> String {
    let trim = |c: &Value| {
        if c["trimmable"] == true {
            "."
        } else {
            letter(&c["reason"])
        }
    };
    let mut lines = grid(v, "trim", &trim);
    lines.push(String::new());
    lines.extend(grid(v, "margin limit", &|c| letter(&c["margin_limit"])));
    lines.push(String::new());
    lines.extend(grid(v, "largest acceleration bound", &|c| {
        letter(&c["max_accel_bound"])
    }));
    lines.join("\n")
}

/// The fenced block after `<!-- default-corridor -->` in docs/corridor.md.
fn documented_picture() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/corridor.md");
    let text = std::fs::read_to_string(path).expect("docs/corridor.md");
    let after = text
        .split("<!-- default-corridor -->")
        .nth(1)
        .expect("the marker");
    let block = after.split("```").nth(1).expect("a fenced block");
    let block = block.strip_prefix("text").unwrap_or(block);
    block.trim_matches('\n').to_string()
}
