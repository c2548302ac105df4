//! `aeroprop`: the command line over the same core the page runs. All output is JSON (or CSV
//! where asked) on stdout; errors go to stderr with a non-zero exit code. A closed stdout (the
//! reader quit early, as `aeroprop run s.json --format csv | head -1` does) is the end of the
//! output, not an error: the command exits 0 without a message.

mod args;
mod engine_cmd;
mod map_cmd;
mod sim_cmd;
mod vehicle_cmd;

use aeroprop::Error;
use std::io::{ErrorKind, Read, Write};
use std::process::ExitCode;

const USAGE: &str = "usage: aeroprop <command> [flags]
commands:
  trim       --mach M | --velocity-m-s V, --altitude-m H [--atmosphere us76|exponential]
             [--engine one-d|parker-fit] [--phi1 X] [--phi2 Y]
  linearize  (same flags as trim)
  lqr        reads {\"A\", \"B\", \"Q\", \"R\"} on stdin
  presets    lists the paper's cases
  preset     NAME: prints that scenario's JSON
  run        FILE|- [--format csv|json] [--model coupled|uncoupled] [--profile-at T_S]
  engine     --mach M --altitude-m H --alpha-deg A --phi1 X [--phi2 Y]
             [--atmosphere us76|exponential] [--was-unstarted true|false] [--engine-params JSON]
  duct       reads {\"gamma\", \"inflow\": {\"mach\", \"p_Pa\", \"T_K\"}, \"x_m\", \"area_m2\",
             \"Tt_K\"?, \"cf\"?, \"hydraulic_diameter_m\"?} on stdin
  engine-duct --m2 M --p2-pa P --tt2-k T --phi1 X [--phi2 Y]: the engine from station 2";

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let Some((command, rest)) = argv.split_first() else {
        report(USAGE);
        return ExitCode::from(2);
    };
    match dispatch(command, rest) {
        Ok(output) => print(&output),
        Err(e) => {
            report(&format!("aeroprop {command}: {e}"));
            ExitCode::FAILURE
        }
    }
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

/// Runs one subcommand and returns what it prints.
fn dispatch(command: &str, args: &[String]) -> Result<String, Error> {
    match command {
        "trim" => json(&vehicle_cmd::trim(args)?),
        "linearize" => json(&vehicle_cmd::linearize(args)?),
        "lqr" => json(&vehicle_cmd::lqr(&read_stdin()?)?),
        "presets" => sim_cmd::list_presets(),
        "preset" => sim_cmd::preset(args),
        "run" => sim_cmd::run(args),
        "map" => map_cmd::map(args),
        "engine" => json(&engine_cmd::engine(args)?),
        "duct" => json(&engine_cmd::duct(&read_stdin()?)?),
        "engine-duct" => json(&engine_cmd::engine_duct(args)?),
        "help" | "--help" | "-h" => Ok(USAGE.to_string()),
        other => Err(Error::invalid(
            "command",
            format!("'{other}' is not one\n{USAGE}"),
        )),
    }
}

pub fn json<T: serde::Serialize>(value: &T) -> Result<String, Error> {
    serde_json::to_string_pretty(value)
        .map_err(|e| Error::Internal(format!("serialising the output: {e}")))
}

/// A command's JSON input (stdin), parsed as the page's requests are.
pub fn parse_input<T: serde::de::DeserializeOwned>(what: &str, text: &str) -> Result<T, Error> {
    serde_json::from_str(text).map_err(|e| Error::invalid(what, e.to_string()))
}

pub fn read_stdin() -> Result<String, Error> {
    let mut text = String::new();
    std::io::stdin()
        .read_to_string(&mut text)
        .map_err(|e| Error::Internal(format!("reading stdin: {e}")))?;
    Ok(text)
}
