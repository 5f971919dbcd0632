//! The solver's tunables in one place: step and table sizes, tolerances, iteration budgets, the
//! direct transcription's and the multiple shooting's sizes, and the [`Preference`] among converged
//! windings. Changing one changes flight bits: the goldens in tests/ guard them.

/// Number of nodes in the k(|κ|/κ_max) cubic-Hermite table.
pub const SLOPE_TABLE_NODES: usize = 33;

/// Largest horizontal step of the RK4 integration as a fraction of the minimum turn radius.
pub const STEP_TURN_FRACTION: f64 = 0.4;

/// Fewest RK4 steps used for any problem.
pub const MIN_STEPS: usize = 64;

/// Most RK4 steps the solver will take; problems needing more are rejected as invalid.
pub const MAX_STEPS: usize = 20_000;

/// Convergence tolerance on the scaled residual norm, metres (positions in m, heading × r_min).
pub const RESIDUAL_TOLERANCE: f64 = 1e-6;

/// Residual (scaled metres) accepted when Levenberg–Marquardt stalls above
/// [`RESIDUAL_TOLERANCE`].
pub const STALLED_TOLERANCE: f64 = 1e-2;

/// Levenberg–Marquardt iterations allowed from one initial guess.
pub const MAX_ITERATIONS_PER_START: usize = 40;

/// Levenberg–Marquardt iterations allowed from a warm start before the cold stages take over.
pub const WARM_START_ITERATIONS: usize = 10;

/// Position tolerance of [`ReplayCheck::reaches_target`](super::ReplayCheck::reaches_target), metres.
pub const REPLAY_POSITION_TOLERANCE: f64 = 0.5;

/// Heading tolerance of [`ReplayCheck::reaches_target`](super::ReplayCheck::reaches_target), radians (0.5°).
pub const REPLAY_HEADING_TOLERANCE: f64 = 0.5 * core::f64::consts::PI / 180.0;

/// Largest turn of one RK4 sub-step of [`replay`](super::replay), radians: RK4's error per
/// sub-step grows with the fifth power of its turn, so at 0.1 rad a 2 km path at full curvature
/// replays to a few millimetres, far inside [`REPLAY_POSITION_TOLERANCE`]. (Four sub-steps per
/// sample interval whatever the turn, as before, cost four times the work on a 400-sample
/// reference of a gentle path.)
pub const REPLAY_SUBSTEP_TURN: f64 = 0.1;

/// Most RK4 sub-steps of [`replay`](super::replay) per sample interval (a bound on its time for a
/// reference with few samples over a long path).
pub const REPLAY_MAX_SUBSTEPS: usize = 64;

/// Which converged solution the solver returns when several windings converge.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Preference {
    /// The least control energy ½∫κ² ds (the paper's optimum among the windings found).
    #[default]
    LeastEnergy,
    /// The path whose farthest point from the target is nearest (in whole minimum turn radii),
    /// least energy among equals. For in-flight guidance: a path that loops near the target keeps
    /// its altitude margin longer than a lower-energy one that glides away and back, so a
    /// replan after an unmodelled headwind still has room to shorten it.
    StayNearTarget,
}

/// Largest damped-Newton step in scaled unknowns.
pub(super) const NEWTON_STEP_LIMIT: f64 = 1.0;

/// Converged solutions compared (least control energy wins) before the multi-start stops.
pub const SOLUTIONS_COMPARED: usize = 2;

/// Candidates refined by Levenberg–Marquardt (best screened first).
pub const SCREENED_STARTS: usize = 8;

/// Fewest segments of the direct transcription.
pub const DIRECT_MIN_SEGMENTS: usize = 48;

/// Most segments of the direct transcription.
pub const DIRECT_MAX_SEGMENTS: usize = 320;

/// Target segment length of the direct transcription as a fraction of r_min (so a segment turns
/// at most about this many radians at full curvature).
pub(super) const DIRECT_SEGMENT_TURN: f64 = 1.0;

/// SQP iterations allowed for one direct transcription.
pub(super) const DIRECT_ITERATIONS: usize = 30;

/// Weight of the quadratic penalty on |κ| > κ_max relative to the ∫κ² ds cost.
pub(super) const DIRECT_PENALTY: f64 = 1.0e3;

/// A candidate is skipped once one has converged if its transcribed cost exceeds this factor
/// times the converged path's ∫κ² ds.
pub(super) const PRUNE_FACTOR: f64 = 1.3;

/// Most multiple-shooting intervals.
pub(super) const SHOOTING_INTERVALS_MAX: usize = 48;

/// Horizontal path length of one multiple-shooting interval, in minimum turn radii.
pub(super) const SHOOTING_INTERVAL_RADII: f64 = 6.0;

/// Newton iterations of the multiple-shooting stage.
pub(super) const SHOOTING_ITERATIONS: usize = 15;

/// Step halvings of the multiple-shooting line search (each is a full shot with sensitivities;
/// a direction that needs more is not worth following).
pub(super) const SHOOTING_LINE_SEARCH: usize = 6;

/// Multiple-shooting residual norm (scaled metres) at which the single-shooting polish takes over.
pub(super) const SHOOTING_TOLERANCE: f64 = 1e-7;
