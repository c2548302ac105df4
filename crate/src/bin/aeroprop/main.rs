//! `aeroprop`: the command line over the same core the page runs. All output is JSON (or CSV
//! where asked) on stdout; errors go to stderr with a non-zero exit code. A closed stdout (the
//! reader quit early, as `aeroprop run s.json --format csv | head -1` does) is the end of the
//! output, not an error: the command exits 0 without a message.
//!
//! The commands and their flags are declared once, here, with clap (help and usage come from
//! these declarations); each command builds the request of `aeroprop::api` and serialises its
//! answer, the same request and answer the page's wasm binding uses. `aeroprop::api` is all of
//! the crate the command line imports.

mod cli;
mod ensemble_cmd;
mod sim_cmd;

use aeroprop::api::{self, Error};
use clap::Parser;
use cli::ErrorFormat;
use std::io::{ErrorKind, Read, Write};
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = match cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage(&e),
    };
    let name = cli.command.name();
    match cli.command.run() {
        Ok(output) => print(&output),
        Err(e) => {
            match cli.error_format {
                ErrorFormat::Text => report(&format!("aeroprop {name}: {e}")),
                ErrorFormat::Json => report(&error_json(&e)),
            }
            ExitCode::FAILURE
        }
    }
}

/// The error as the page receives it, on one line.
fn error_json(e: &Error) -> String {
    let answer = e.answer();
    serde_json::to_string(&answer).unwrap_or(answer.error)
}

/// Help and version on stdout with success; a usage error on stderr with exit code 2 (as
/// `{"error", "kind": "invalid-input", "reason"}` when the command line asked for JSON errors:
/// clap could not parse it, so the flag is looked for among the raw arguments).
fn usage(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind::*;
    let text = e.render().to_string();
    match e.kind() {
        DisplayHelp | DisplayVersion => print(text.trim_end()),
        _ => {
            if asked_for_json_errors(std::env::args()) {
                let reason = e
                    .kind()
                    .as_str()
                    .unwrap_or("invalid command line")
                    .to_string();
                let usage_error =
                    Error::invalid("command line", format!("{reason}: {}", text.trim_end()));
                report(&error_json(&usage_error));
            } else {
                report(text.trim_end());
            }
            ExitCode::from(2)
        }
    }
}

fn asked_for_json_errors(args: impl Iterator<Item = String>) -> bool {
    let args: Vec<String> = args.collect();
    args.iter().any(|a| a == "--error-format=json")
        || args
            .windows(2)
            .any(|w| w[0] == "--error-format" && w[1] == "json")
}

/// Writes the output and a newline to stdout through one handle (`println!` panics when the
/// write fails). A broken pipe ends the output quietly with success; Rust ignores SIGPIPE, so
/// the write returns EPIPE instead of killing the process. Any other write error is reported.
fn print(output: &str) -> ExitCode {
    let mut stdout = std::io::stdout().lock();
    match writeln!(stdout, "{output}").and_then(|()| stdout.flush()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.kind() == ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            report(&format!("aeroprop: writing the output: {e}"));
            ExitCode::FAILURE
        }
    }
}

/// A message on stderr; if stderr itself is closed there is nobody to tell, so the error of
/// that write is dropped rather than turned into a panic (`eprintln!` would panic).
fn report(message: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{message}");
}

pub fn json<T: serde::Serialize>(value: &T) -> Result<String, Error> {
    serde_json::to_string_pretty(value)
        .map_err(|e| Error::Internal(format!("serialising the output: {e}")))
}

/// A command's JSON input (stdin), parsed as the page's requests are.
pub fn parse_input<T: serde::de::DeserializeOwned>(what: &str, text: &str) -> Result<T, Error> {
    api::parse(what, text)
}

pub fn read_stdin() -> Result<String, Error> {
    let mut text = String::new();
    std::io::stdin()
        .read_to_string(&mut text)
        .map_err(|e| Error::Internal(format!("reading stdin: {e}")))?;
    Ok(text)
}
