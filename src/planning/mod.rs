//! Trajectory planning (paper Sec. III–IV) in the wind-fixed planning frame: x along the required
//! final heading, y 90° clockwise, target at the origin, independent variable τ = altitude lost.

pub mod carp;
pub mod dubins;
pub mod energy_management;
pub mod final_glide;
pub mod hybrid;
pub mod min_energy;
pub mod modified_dubins;
pub mod reach;
pub mod reference;
pub mod release;
pub mod sampling;
