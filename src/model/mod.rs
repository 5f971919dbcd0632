//! Physical models (paper Sec. II): canopy performance for planning, aerodynamics for the truth
//! simulation, and the atmosphere.

pub mod aero;
pub mod atmosphere;
pub mod brake;
pub mod canopy;
pub mod flare;
