//! Simulation (paper Sec. II.A and VI): the 3-DOF truth model, the unknown wind error and the
//! navigation errors.

pub mod deployment;
pub mod drop;
pub mod navigation;
pub mod truth;
pub mod wind_error;
