//! Guidance (paper Sec. IV–V): what runs on board. Every guidance law sees only [`Navigation`]
//! data and returns a [`Command`]; the truth simulation never leaks into it.

use glam::DVec2;

pub mod baseline;

/// What the navigation system tells the guidance each cycle (never the truth state).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Navigation {
    /// Time since release, s.
    pub time: f64,
    /// Measured position in the ground frame (north, east), m, target at the origin.
    pub position: DVec2,
    /// Measured height above the target's ground level, m.
    pub height: f64,
    /// Measured heading (of the air-relative velocity), radians clockwise from north.
    pub heading: f64,
    /// Measured ground velocity (north, east), m/s.
    pub ground_velocity: DVec2,
}

/// The guidance output for one cycle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command {
    /// Commanded pseudo bank angle σ_com, radians; positive turns right (eq. 7).
    pub bank: f64,
    /// Commanded longitudinal control ε_com: brake fraction relative to trim (eq. 8, ε_trim = 0);
    /// positive = more brake. Always 0 when longitudinal control is disabled.
    pub longitudinal: f64,
}
