//! Trajectory planning (paper Sec. III–IV) in the wind-fixed planning frame: x along the required
//! final heading, y 90° clockwise, target at the origin, independent variable τ = altitude lost.

pub mod dubins;
pub mod min_energy;
pub mod modified_dubins;
