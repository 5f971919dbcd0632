//! Typed errors. Every message names the field, line or value at fault, so a person can fix the
//! input without reading code.

use std::fmt;

/// Every error the core returns. The wasm bindings turn these into JS `Error`s with the same text.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A numeric or enumerated parameter is out of range or not finite.
    InvalidParameter {
        /// Name of the field, as the user sees it (e.g. `canopy.glide_ratio`).
        field: String,
        /// What is wrong and what would be accepted.
        message: String,
    },
    /// Text input (a sounding, a CSV) could not be read.
    Parse {
        /// 1-based line number of the offending line (0 when the whole input is at fault).
        line: usize,
        /// 1-based column, when known.
        column: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// A scenario JSON document is malformed; `path` is the JSON path (e.g. `canopy.airspeed_ms`).
    Scenario {
        /// JSON path of the bad value.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// The planner could not produce a trajectory (the message says why).
    Planning(String),
    /// A simulated flight (or a guidance cycle) failed: no landing to report.
    Flight {
        /// What went wrong, as a category Monte Carlo reports count by.
        reason: FlightFailure,
        /// Details: when, and the values at fault.
        message: String,
    },
}

/// Why a flight produced no landing ([`Error::Flight`]).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum FlightFailure {
    /// The guidance law could not compute a finite command.
    NonFiniteCommand,
    /// The truth state became non-finite (the integration diverged).
    Diverged,
    /// The truth state left what a gliding canopy can do (airspeed, climb, flight-path angle).
    ImpossibleState,
    /// No touchdown within the flight-time limit.
    NoTouchdown,
}

impl FlightFailure {
    /// Kebab-case identifier (as serialised).
    pub fn id(self) -> &'static str {
        match self {
            FlightFailure::NonFiniteCommand => "non-finite-command",
            FlightFailure::Diverged => "diverged",
            FlightFailure::ImpossibleState => "impossible-state",
            FlightFailure::NoTouchdown => "no-touchdown",
        }
    }
}

impl Error {
    /// The error's category, for counting failures by reason: the [`FlightFailure`] id of a
    /// flight error, else `invalid-parameter`, `parse`, `scenario` or `planning`.
    pub fn reason(&self) -> &'static str {
        match self {
            Error::InvalidParameter { .. } => "invalid-parameter",
            Error::Parse { .. } => "parse",
            Error::Scenario { .. } => "scenario",
            Error::Planning(_) => "planning",
            Error::Flight { reason, .. } => reason.id(),
        }
    }
}

/// Builds an [`Error::Flight`].
pub fn flight_failure(reason: FlightFailure, message: impl Into<String>) -> Error {
    Error::Flight {
        reason,
        message: message.into(),
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidParameter { field, message } => write!(f, "invalid {field}: {message}"),
            Error::Parse {
                line,
                column: Some(c),
                message,
            } => write!(f, "line {line}, column {c}: {message}"),
            Error::Parse {
                line,
                column: None,
                message,
            } => write!(f, "line {line}: {message}"),
            Error::Scenario { path, message } => write!(f, "scenario {path}: {message}"),
            Error::Planning(message) => write!(f, "planning failed: {message}"),
            Error::Flight { reason, message } => {
                write!(f, "flight failed ({}): {message}", reason.id())
            }
        }
    }
}

impl std::error::Error for Error {}

/// Result with the crate's [`Error`].
pub type Result<T> = core::result::Result<T, Error>;

/// Builds an [`Error::InvalidParameter`].
pub fn invalid(field: &str, message: impl Into<String>) -> Error {
    Error::InvalidParameter {
        field: field.to_string(),
        message: message.into(),
    }
}

/// Checks that `value` is finite.
pub fn check_finite(field: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(invalid(
            field,
            format!("must be a finite number, got {value}"),
        ))
    }
}

/// Checks that `value` is finite and within `[lo, hi]` (inclusive).
pub fn check_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<f64> {
    check_finite(field, value)?;
    if value < lo || value > hi {
        Err(invalid(
            field,
            format!("must be between {lo} and {hi}, got {value}"),
        ))
    } else {
        Ok(value)
    }
}

/// Checks that `value` is finite and strictly positive, and at most `hi`.
pub fn check_positive(field: &str, value: f64, hi: f64) -> Result<f64> {
    check_finite(field, value)?;
    if value <= 0.0 || value > hi {
        Err(invalid(
            field,
            format!("must be greater than 0 and at most {hi}, got {value}"),
        ))
    } else {
        Ok(value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_field_and_value() {
        let e = check_range("canopy.glide_ratio", f64::NAN, 0.5, 10.0).unwrap_err();
        assert!(e.to_string().contains("canopy.glide_ratio"));
        let e = check_positive("canopy.airspeed_ms", -3.0, 100.0).unwrap_err();
        assert!(e.to_string().contains("-3"));
        let e = Error::Parse {
            line: 12,
            column: Some(8),
            message: "bad number".into(),
        };
        assert_eq!(e.to_string(), "line 12, column 8: bad number");
    }
}
