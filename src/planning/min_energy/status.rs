//! Why a solve failed, as a typed value ([`MinEnergyFailure`]).

use super::problem::Coefficients;
use crate::error::{invalid, Error};

/// Why a solve failed.
#[derive(Debug, Clone, PartialEq)]
pub enum MinEnergyFailure {
    /// The problem is malformed (the error names the field).
    Invalid(Error),
    /// No initial guess converged.
    NoConvergence {
        /// Smallest scaled residual reached, metres.
        best_residual: f64,
        /// Coefficients at that residual.
        best: Coefficients,
        /// Iterations spent in total.
        iterations: usize,
    },
    /// The sample count requested is below 2.
    TooFewSamples(usize),
}

impl core::fmt::Display for MinEnergyFailure {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            MinEnergyFailure::Invalid(e) => write!(f, "{e}"),
            MinEnergyFailure::NoConvergence {
                best_residual,
                iterations,
                ..
            } => write!(
                f,
                "minimum-control-energy path did not converge: best end-point residual \
                 {best_residual:.3} m after {iterations} iterations"
            ),
            MinEnergyFailure::TooFewSamples(n) => {
                write!(f, "min_energy.samples must be at least 2, got {n}")
            }
        }
    }
}

impl From<MinEnergyFailure> for Error {
    fn from(f: MinEnergyFailure) -> Error {
        match f {
            MinEnergyFailure::Invalid(e) => e,
            MinEnergyFailure::TooFewSamples(n) => {
                invalid("min_energy.samples", format!("must be at least 2, got {n}"))
            }
            other => Error::Planning(other.to_string()),
        }
    }
}
