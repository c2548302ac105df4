//! What the integration tests share. Each test crate includes this with `mod common;` and uses
//! the part it needs: closeness to a reference ([`closeness`], re-exported here), and running
//! the built command line (below): one way to spawn it, its three streams piped, so that every
//! test sees the binary as a shell does.
#![allow(dead_code)]

pub mod bisection;
pub mod care_cases;
mod closeness;
#[allow(unused_imports)] // each test crate uses the ones it needs
pub use care_cases::uniform_sequence;
#[allow(unused_imports)]
pub use closeness::{close, largest_relative_difference, relative_error};

/// A matrix from the rows a JSON fixture writes it as.
pub fn matrix(rows: &[Vec<f64>]) -> nalgebra::DMatrix<f64> {
    nalgebra::DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

/// The calibrated engine, prepared (its march grid built), shared by a test crate's tests.
pub fn default_engine() -> aeroprop::engine::PreparedScramjet<'static> {
    static ENGINE: std::sync::OnceLock<aeroprop::engine::Scramjet> = std::sync::OnceLock::new();
    ENGINE
        .get_or_init(aeroprop::engine::Scramjet::default)
        .prepare()
        .expect("the calibrated engine prepares")
}

use std::io::Write;
use std::process::{Child, Command, Output, Stdio};

/// The binary Cargo built for these tests.
pub const BINARY: &str = env!("CARGO_BIN_EXE_aeroprop");

/// `aeroprop ARGS` started with stdin, stdout and stderr piped (the caller writes and reads).
pub fn spawn(args: &[&str]) -> Child {
    Command::new(BINARY)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the aeroprop binary runs")
}

/// `aeroprop ARGS` with `stdin` written to it (None: nothing), then closed; waits for the end.
pub fn aeroprop(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = spawn(args);
    let mut input = child.stdin.take().expect("stdin is piped");
    if let Some(text) = stdin {
        input
            .write_all(text.as_bytes())
            .expect("stdin takes the input");
    }
    drop(input);
    child.wait_with_output().expect("the binary ends")
}

/// As `aeroprop`, as (exit success, stdout, stderr), both streams required to be UTF-8.
pub fn run_text(args: &[&str], stdin: &str) -> (bool, String, String) {
    let out = aeroprop(args, Some(stdin));
    (
        out.status.success(),
        String::from_utf8(out.stdout).expect("stdout is UTF-8"),
        String::from_utf8(out.stderr).expect("stderr is UTF-8"),
    )
}
