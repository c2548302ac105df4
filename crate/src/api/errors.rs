//! Errors as the faces hand them on: the core's one error type, its answer object (`{error,
//! kind, field?, reason}`, the same from the page's binding and `aeroprop --error-format
//! json`), and the parsing of a request's JSON, which names the request when it fails.

pub use crate::error::{Error, ErrorAnswer, ErrorKind};

/// A request's JSON text parsed as `T`, as the command line and the page parse it (unknown
/// fields rejected where `T` says so); a failure is invalid input named `what`.
pub fn parse<T: serde::de::DeserializeOwned>(what: &str, json: &str) -> Result<T, Error> {
    serde_json::from_str(json).map_err(|e| Error::invalid(what, e.to_string()))
}
