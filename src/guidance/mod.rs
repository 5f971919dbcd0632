//! Guidance (paper Sec. IV–V): what runs on board. Every guidance law sees only [`Navigation`]
//! data and returns a [`Command`]; the truth simulation never leaks into it.

use glam::DVec2;

pub mod baseline;
pub mod landing_fence;
pub mod paper;
pub mod select;
pub mod tracking;
pub mod variant;
pub mod wind_estimate;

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

/// Which phase a guidance law is in (for records and colouring).
///
/// The first three are the paper's trajectory types (Sec. IV, step 4: η > 5, 1 < η ≤ 5,
/// 0 ≤ η ≤ 1); homing, final approach and flare name the terminal and fallback modes shared
/// with the baselines; the short and stretched Dubins paths are additions of `adaptive` (last,
/// so that the others keep their codes and flight hashes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(rename_all = "kebab-case")]
pub enum Phase {
    /// Losing excess altitude (paper: Dubins path to the energy-management circle; T-approach:
    /// crosswind shuttling).
    EnergyManagement,
    /// Tracking a minimum-control-energy path (paper Sec. III.B).
    MinimumControlEnergy,
    /// Tracking a modified Dubins path (paper Sec. III.C).
    ModifiedDubins,
    /// Flying straight at an aim point (η < 0 in the paper; the baselines' homing legs).
    Homing,
    /// Final leg into the wind.
    FinalApproach,
    /// Flare just above the ground (the T-approach's; `adaptive`'s
    /// [`crate::guidance::variant::Additions::landing_flare`]).
    Flare,
    /// Tracking the short Dubins path (η just below 0, an addition of `adaptive`;
    /// [`crate::planning::hybrid::PlanKind::ShortDubins`]).
    ShortDubins,
    /// Tracking the stretched Dubins path (η just above 0 where modified Dubins and minimum
    /// control energy give none, an addition of `adaptive`;
    /// [`crate::planning::hybrid::PlanKind::StretchedDubins`]).
    StretchedDubins,
}

impl Phase {
    /// The phase reported in records while the paper guidance flies a plan of `kind`.
    pub(crate) fn of_plan(kind: crate::planning::hybrid::PlanKind) -> Phase {
        use crate::planning::hybrid::PlanKind;
        match kind {
            PlanKind::EnergyManagement => Phase::EnergyManagement,
            PlanKind::MinimumControlEnergy => Phase::MinimumControlEnergy,
            PlanKind::ModifiedDubins => Phase::ModifiedDubins,
            PlanKind::Homing => Phase::Homing,
            PlanKind::ShortDubins => Phase::ShortDubins,
            PlanKind::StretchedDubins => Phase::StretchedDubins,
        }
    }
}

/// What a guidance law reports about itself each cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuidanceStatus {
    /// Current phase.
    pub phase: Phase,
    /// Normalised altitude margin η (Sec. IV); NaN when the law does not compute one.
    pub altitude_margin: f64,
    /// Along-track error e_atrack of eq. 100, m; NaN when the law tracks no reference.
    pub along_track_error: f64,
    /// Cross-track error e_xtrack of eq. 100, m; NaN when the law tracks no reference.
    pub cross_track_error: f64,
}

/// A guidance law: navigation in, command out; no allocation per call after construction.
pub trait GuidanceLaw {
    /// One guidance cycle: reads the navigation solution, returns the command to hold until the
    /// next cycle.
    fn update(&mut self, nav: &Navigation) -> Command;
    /// The law's status after the latest [`GuidanceLaw::update`].
    fn status(&self) -> GuidanceStatus;
}
