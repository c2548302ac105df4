//! The README's "A first run" is the command line's: each `$ aeroprop ...` shown there is run
//! (the second through the library's JSON, as its `jq` pipeline shapes it) and its printed
//! output compared with what the binary gives: every key and string exactly, every number to
//! 1e-12 relative (a test build may compute the last bit of a libm function differently from
//! the release CLI the README was written from; docs/architecture.md says why).
#![cfg(not(target_arch = "wasm32"))]

mod common;

use serde_json::Value;

const README: &str = include_str!("../../README.md");

/// The shell blocks of the README's "A first run" section: each command (continuation lines
/// joined) with the lines printed under it.
fn first_run() -> Vec<(String, String)> {
    let start = README
        .find("## A first run")
        .expect("the README has its first run");
    let section = &README[start..];
    let section = &section[..section[3..].find("\n## ").map_or(section.len(), |e| e + 3)];
    let mut out = Vec::new();
    let mut in_block = false;
    let mut lines = section.lines().peekable();
    while let Some(line) = lines.next() {
        if line.starts_with("```") {
            in_block = !in_block;
            continue;
        }
        if !in_block {
            continue;
        }
        let Some(first) = line.strip_prefix("$ ") else {
            panic!("a block of the first run starts with its command: {line}");
        };
        let mut command = first.trim_end_matches('\\').trim().to_string();
        let mut continued = first.ends_with('\\');
        while continued {
            let next = lines.next().expect("the command's continuation");
            continued = next.ends_with('\\');
            command = format!("{command} {}", next.trim_end_matches('\\').trim());
        }
        let mut output = String::new();
        while let Some(next) = lines.peek() {
            if next.starts_with("```") || next.starts_with("$ ") {
                break;
            }
            output.push_str(lines.next().unwrap());
            output.push('\n');
        }
        out.push((command, output));
    }
    out
}

/// Whether two JSON answers are the same: keys, strings and structure exactly, numbers to
/// 1e-12 relative (or absolute, near zero).
fn same(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            (x - y).abs() <= 1e-12 * x.abs().max(y.abs()).max(1.0)
        }
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(x, y)| same(x, y))
        }
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len()
                && x.iter()
                    .zip(y)
                    .all(|((kx, vx), (ky, vy))| kx == ky && same(vx, vy))
        }
        _ => a == b,
    }
}

/// The stages of a shell pipeline, split at the `|` outside single quotes.
fn pipeline(command: &str) -> Vec<String> {
    let (mut stages, mut stage, mut quoted) = (Vec::new(), String::new(), false);
    for c in command.chars() {
        match c {
            '\'' => quoted = !quoted,
            '|' if !quoted => {
                stages.push(stage.trim().to_string());
                stage.clear();
                continue;
            }
            _ => {}
        }
        stage.push(c);
    }
    stages.push(stage.trim().to_string());
    stages
}

fn stdout_of(args: &[&str], stdin: Option<&str>) -> String {
    let out = common::aeroprop(args, stdin);
    assert!(
        out.status.success(),
        "aeroprop {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}

#[test]
fn the_readme_first_run_is_the_command_lines() {
    let blocks = first_run();
    assert_eq!(blocks.len(), 2, "the trim and the climb");

    // The trim: the command as printed; the pretty JSON has the same lines, keys in order.
    let (command, printed) = &blocks[0];
    let args: Vec<&str> = command
        .strip_prefix("aeroprop ")
        .expect("an aeroprop command")
        .split_whitespace()
        .collect();
    assert_eq!(args[0], "trim");
    let got = stdout_of(&args, None);
    assert_eq!(
        got.lines().count(),
        printed.lines().count(),
        "the trim prints as many lines as the README shows:\n{got}"
    );
    let (got, shown): (Value, Value) = (
        serde_json::from_str(&got).unwrap(),
        serde_json::from_str(printed).unwrap(),
    );
    assert!(
        same(&got, &shown),
        "the README's trim is\n{printed}\nthe CLI gives\n{got:#}"
    );

    // The climb: `aeroprop preset P | jq '.altitude_command = {...}' | aeroprop run - | jq -c
    // '.runs[] | {model, events}'`, the jq steps done here on the JSON.
    let (command, printed) = &blocks[1];
    let stages = pipeline(command);
    assert_eq!(stages.len(), 4, "{command}");
    let preset = stages[0]
        .strip_prefix("aeroprop preset ")
        .expect("a preset first");
    let assignment = stages[1]
        .strip_prefix("jq '.altitude_command = ")
        .and_then(|s| s.strip_suffix('\''))
        .expect("the altitude command set by jq");
    assert_eq!(stages[2], "aeroprop run -");
    assert_eq!(stages[3], "jq -c '.runs[] | {model, events}'");
    let mut scenario: Value = serde_json::from_str(&stdout_of(&["preset", preset], None)).unwrap();
    scenario["altitude_command"] = serde_json::from_str(assignment).expect("JSON");
    let report: Value =
        serde_json::from_str(&stdout_of(&["run", "-"], Some(&scenario.to_string()))).unwrap();
    let runs = report["runs"].as_array().expect("the runs");
    let shown: Vec<Value> = printed
        .lines()
        .map(|l| serde_json::from_str(l).expect("one JSON object a line"))
        .collect();
    assert_eq!(runs.len(), shown.len(), "a line per run");
    for (run, line) in runs.iter().zip(&shown) {
        let got = serde_json::json!({"model": run["model"], "events": run["events"]});
        assert!(
            same(&got, line),
            "the README shows {line}, the run gives {got}"
        );
    }
    // What the README says of it: the coupled inlet unstarts, the uncoupled one does not.
    assert_eq!(shown[0]["model"], "coupled");
    assert_eq!(shown[0]["events"][0]["kind"], "unstart");
    assert_eq!(shown[1]["events"], Value::Array(vec![]));
}
