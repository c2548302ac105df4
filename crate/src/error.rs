//! One error type for the whole core. Every failure a user can provoke (bad input, a trim that
//! does not exist, a Riccati problem with no stabilising solution, leaving the inlet table) is a
//! value of this type with a message that names the cause; the core never panics on user input.

use serde::Serialize;
use std::fmt;

#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A user-supplied field is malformed or out of its allowed range.
    InvalidInput { field: String, reason: String },
    /// A quantity left the range over which the model is defined (inlet table, atmosphere, ...).
    OutOfRange {
        what: String,
        value: f64,
        min: f64,
        max: f64,
    },
    /// An iterative solve (trim, thermal throat, ...) did not converge.
    NoConvergence { what: String, detail: String },
    /// The algebraic Riccati equation has no stabilising solution for this problem.
    NoStabilisingSolution(String),
    /// A physical limit was hit (elevator beyond its stop at trim, engine cannot run, ...).
    Infeasible(String),
    /// The engine is unstarted at the operating point asked for, so no started trim exists
    /// there. Infeasible as a request; an ensemble counts such a draw as an unstart at t = 0.
    UnstartedAtOperatingPoint(String),
    /// An error of another kind that a user's field led to (a trim that does not exist at
    /// `initial.phi1`, a design with no stabilising solution at `controller`): the field says
    /// where to look, the cause keeps its kind.
    AtField { field: String, cause: Box<Error> },
    /// A failure that is not the user's: serialising an answer, reading a stream.
    Internal(String),
}

/// What kind of failure an [`Error`] is, as a program reading the answer sorts it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ErrorKind {
    /// A field is malformed or outside its range: change the input.
    InvalidInput,
    /// The input is well formed but asks for something that does not exist (no trim, no
    /// stabilising controller, an engine that cannot run there).
    Infeasible,
    /// An iterative solve did not converge.
    DidNotConverge,
    /// Not the user's doing.
    Internal,
}

/// An error as it crosses to the page and to programs: `{kind, field, reason, message}`.
/// `message` is the sentence the command line prints; `reason` is that sentence without the
/// field's "invalid FIELD: " prefix, to be shown beside the field.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ErrorReport {
    pub kind: ErrorKind,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
    pub reason: String,
    pub message: String,
}

/// The error as a program receives it, from the page's binding (`{ error, kind, field?, reason }`
/// beside no `ok`) and from `aeroprop --error-format json` on stderr: the same object for the
/// same failure, whichever way the request came.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ErrorAnswer {
    /// The sentence the command line prints.
    pub error: String,
    pub kind: ErrorKind,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
    pub reason: String,
}

impl Error {
    /// The error as [`ErrorAnswer`].
    pub fn answer(&self) -> ErrorAnswer {
        let ErrorReport {
            kind,
            field,
            reason,
            message,
        } = self.report();
        ErrorAnswer {
            error: message,
            kind,
            field,
            reason,
        }
    }

    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::InvalidInput {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// The error as bad input in `field`: what a scenario's field led to (a trim that does not
    /// exist, a design with no stabilising solution), so that the page can show it there.
    /// An error that already names its field keeps it.
    pub fn at_field(self, field: &str) -> Error {
        match self {
            Error::InvalidInput { .. } | Error::AtField { .. } => self,
            other => Error::AtField {
                field: field.to_string(),
                cause: Box::new(other),
            },
        }
    }

    /// The error of a part of a larger input: its field prefixed by `prefix` (`initial.mach`
    /// in an ensemble's base is `base.initial.mach`), or, when it names none, `prefix` itself.
    pub fn within(self, prefix: &str) -> Error {
        match self {
            Error::InvalidInput { field, reason } => Error::InvalidInput {
                field: prefixed(prefix, &field),
                reason,
            },
            Error::AtField { field, cause } => Error::AtField {
                field: prefixed(prefix, &field),
                cause,
            },
            other => Error::AtField {
                field: prefix.to_string(),
                cause: Box::new(other),
            },
        }
    }

    pub fn kind(&self) -> ErrorKind {
        match self {
            Error::InvalidInput { .. } | Error::OutOfRange { .. } => ErrorKind::InvalidInput,
            Error::NoStabilisingSolution(_)
            | Error::Infeasible(_)
            | Error::UnstartedAtOperatingPoint(_) => ErrorKind::Infeasible,
            Error::NoConvergence { .. } => ErrorKind::DidNotConverge,
            Error::AtField { cause, .. } => cause.kind(),
            Error::Internal(_) => ErrorKind::Internal,
        }
    }

    /// Whether the failure, under any field it is reported at, is an engine unstarted at the
    /// operating point.
    pub fn is_unstarted_at_operating_point(&self) -> bool {
        match self {
            Error::UnstartedAtOperatingPoint(_) => true,
            Error::AtField { cause, .. } => cause.is_unstarted_at_operating_point(),
            _ => false,
        }
    }

    /// The input field the error concerns, if it names one (an out-of-range quantity names
    /// itself: `gamma`, `altitude_m`).
    pub fn field(&self) -> Option<&str> {
        match self {
            Error::InvalidInput { field, .. } | Error::AtField { field, .. } => Some(field),
            Error::OutOfRange { what, .. } => Some(what),
            _ => None,
        }
    }

    /// The message without the "invalid FIELD: " prefix.
    pub fn reason(&self) -> String {
        match self {
            Error::InvalidInput { reason, .. } => reason.clone(),
            Error::AtField { cause, .. } => cause.to_string(),
            other => other.to_string(),
        }
    }

    pub fn report(&self) -> ErrorReport {
        ErrorReport {
            kind: self.kind(),
            field: self.field().map(str::to_string),
            reason: self.reason(),
            message: self.to_string(),
        }
    }

    /// Checks `min <= value <= max` (and finiteness) for a named quantity.
    pub fn check_range(what: &str, value: f64, min: f64, max: f64) -> Result<f64, Error> {
        if value.is_finite() && value >= min && value <= max {
            Ok(value)
        } else {
            Err(Error::OutOfRange {
                what: what.to_string(),
                value,
                min,
                max,
            })
        }
    }
}

/// `prefix.field`; `prefix[1]` for an index; `prefix` for the whole (`scenario`, `ensemble`).
fn prefixed(prefix: &str, field: &str) -> String {
    match field {
        "" | "scenario" | "ensemble" => prefix.to_string(),
        _ if field.starts_with('[') => format!("{prefix}{field}"),
        _ => format!("{prefix}.{field}"),
    }
}

/// A number as a message shows it: plainly, or in exponent form when it is very large or very
/// small (a range of [1e-8, 1e10], not [0.00000001, 10000000000]).
pub fn shown(value: f64) -> String {
    let size = value.abs();
    if size != 0.0 && size.is_finite() && !(1e-3..1e6).contains(&size) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidInput { field, reason } => write!(f, "invalid {field}: {reason}"),
            Error::OutOfRange {
                what,
                value,
                min,
                max,
            } => write!(
                f,
                "{what} = {value} is outside the model's range [{min}, {max}]"
            ),
            Error::NoConvergence { what, detail } => {
                write!(f, "{what} did not converge: {detail}")
            }
            Error::NoStabilisingSolution(why) => {
                write!(f, "the Riccati equation has no stabilising solution: {why}")
            }
            Error::Infeasible(why) | Error::UnstartedAtOperatingPoint(why) => write!(f, "{why}"),
            Error::AtField { field, cause } => write!(f, "invalid {field}: {cause}"),
            Error::Internal(why) => write!(f, "internal error: {why}"),
        }
    }
}

impl std::error::Error for Error {}
