//! Simulation (paper Sec. II.A and VI): the 3-DOF truth model, the unknown wind error and the
//! navigation errors.

pub mod drop;
pub mod navigation;
pub mod truth;
pub mod wind_error;

/// The deployment phase lives below planning ([`crate::deployment`]: the reach map and the CARP
/// plan from the opening state); re-exported here, where it was first written.
pub use crate::deployment;
