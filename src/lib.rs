//! # parafoil-planner
//!
//! In-flight trajectory planning and guidance for autonomous parafoils, after Rademacher, Lu,
//! Strahan & Cerimele, "In-Flight Trajectory Planning and Guidance for Autonomous Parafoils",
//! JGCD 32(6), 2009. Equation numbers in the documentation are the paper's.
//!
//! Modules follow the paper: [`model`] and [`wind`] (Sec. II), planning (Sec. III–IV), guidance
//! (Sec. V), simulation and Monte Carlo (Sec. VI). Conventions are in [`frames`].

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod api;
pub mod deployment;
pub mod drop_plan;
pub mod error;
pub mod experiment;
pub mod frames;
pub mod guidance;
pub mod interp;
pub mod model;
pub mod montecarlo;
pub mod planning;
pub mod random;
pub mod scenario;
pub mod schema;
pub mod sim;
mod strict_json;
pub mod study;
pub mod wind;

#[cfg(target_arch = "wasm32")]
pub mod wasm;

pub use error::{Error, Result};
