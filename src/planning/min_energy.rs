//! Minimum-control-energy fixed-time paths (paper Sec. III.D–E, eqs. 41–76).
//!
//! In the wind-fixed planning frame (x along the required final heading, y 90° clockwise, ψ from
//! x toward y, target (0, 0, ψ ≡ 0) at τ = τ_f) the paper's minimum-control-energy problem
//! (cost ½∫u² dτ, eq. 67) has the saturated linear feedback law (eqs. 71–72)
//!
//! ```text
//!     u = sat(−(c1 x + c2 y + c3)),
//! ```
//!
//! because the costates p_x, p_y are constant (eqs. 47–48) and p_ψ = c1 x + c2 y + c3 (eq. 52).
//! Planning reduces to finding the three constants such that the trajectory ends on the target
//! (eqs. 38–40), a three-equation root-finding problem (Sec. III.E).
//!
//! # Departure from the paper's normalised model
//!
//! The paper derives the law with ã = 1 (eqs. 32–34 normalised), i.e. τ measured as horizontal
//! path length and u as the control. We keep the law's *form* but integrate the reduced model with
//! the horizontal curvature κ as the control and the glide slope that curvature actually costs
//! (turning steepens the glide, eq. 18): with k(κ) = [`Performance::slope_for_curvature`]
//! (altitude lost per metre of horizontal path, k_G/cos σ(κ)),
//!
//! ```text
//!     dx/dτ = cos ψ / k(κ),   dy/dτ = sin ψ / k(κ),   dψ/dτ = κ / k(κ),
//!     κ = sat(−(c1 x + c2 y + c3)),  |κ| ≤ κ_max = 1 / r_min.
//! ```
//!
//! The altitude bookkeeping therefore agrees with the Dubins costs (turns at k_T = k_G/cos σ,
//! straights at k_G), so τ_f and the altitude margin mean the same thing for both planners. With
//! k varying with κ the law is no longer exactly the optimum of ½∫κ² ds (the Hamiltonian gains a
//! κ-dependent speed factor), but it is a three-parameter family that reaches the target with the
//! same qualitative shape; the reported `control_energy` is ½∫κ² ds over horizontal path length s.
//!
//! # Numerics
//!
//! * k(κ) comes from a cubic-Hermite table in |κ|/κ_max built once per [`Performance`]
//!   ([`SLOPE_TABLE_NODES`] nodes from `slope_for_curvature`, relative error below 1e-9), because
//!   `bank_for_curvature` is a Newton solve and the integrator needs k and dk/dκ four times a step.
//! * Fixed-step RK4 in τ. The step count ([`MinEnergySolver::steps_for`]) limits the horizontal
//!   distance of a step to [`STEP_TURN_FRACTION`] of the minimum turn radius (a heading change of
//!   at most that many radians per step), with the horizontal length bounded by τ_f / k_G; the
//!   end-point error against a 16× finer integration is below 1e-4 m on the test suite's cases
//!   (tests/min_energy.rs asserts < 1e-3 m) and about 1 cm on the most unstable 2 km paths,
//!   where the law amplifies any perturbation (0.4 was chosen over 0.2 for speed: it halves
//!   every integration and leaves the convergence rates unchanged).
//! * The 3×3 Jacobian of the end point with respect to (c1, c2, c3) comes from the variational
//!   equations integrated with the same RK4 steps (so it is the exact derivative of the discrete
//!   map). Each iteration tries a damped Newton step (J δ = −r, halved until ‖r‖ drops) and falls
//!   back to Levenberg–Marquardt solved by QR on [J; √λ D] (the normal equations square an
//!   already poor conditioning on long paths). Residuals are scaled: positions in metres, heading
//!   error in radians × r_min; unknowns are scaled so that each is a curvature × r_min.
//! * Winding number: ψ(τ_f) ≡ 0 (mod 2π) is imposed as ψ(τ_f) = 2π m with m fixed per start.
//! * Cold starts, stage 1 (direct transcription): the path is discretised into N equal-length
//!   circular-arc segments (N ≈ path length / (0.5 r_min), [`DIRECT_MIN_SEGMENTS`] …
//!   [`DIRECT_MAX_SEGMENTS`]); the headings at the nodes and the length are the unknowns of
//!   min Σ κ² h (plus a quadratic penalty above κ_max) subject to reaching (0, 0),
//!   ψ_N = 2π m and Σ h k(κ) = τ_f. SQP with the exact Lagrangian Hessian, which is
//!   tridiagonal in the headings with one dense row for the length, so an iteration is O(N)
//!   (LDLᵀ of the tridiagonal block, Schur complements for the length and the three
//!   multipliers); l1-merit line search. It is started from a cubic Bézier from the start to
//!   the target with arms sized to the required length (its own winding: the least-turning
//!   candidate), and for each further winding (the nearest multiple of 2π to ψ_0 ± 1 and each
//!   CSC word's) from the CSC path of radius ≥ r_min costing exactly τ_f, the winding
//!   difference spread as a uniform turn rate. The law is least-squares-fitted to each
//!   transcribed curvature on its unsaturated segments (κ is linear in position there).
//! * Stage 2 (lifted multiple shooting): τ is cut into intervals of about
//!   `SHOOTING_INTERVAL_RADII` r_min of path; the interval start states (from the transcribed
//!   path) and the shared constants are solved by Newton with a backtracking line search on
//!   the defect norm. The step is first computed condensed (forward recursion of the 3×3
//!   transition and coefficient sensitivities, one 3×3 solve); where the law is so unstable that
//!   the recursion cancels (products of Φ reach 1e12 on some 2 km paths) the whole lifted
//!   system (3M unknowns) is solved by pivoted elimination instead.
//! * Stage 3: the single-shooting damped Newton / LM polish on the full RK4 grid (the returned
//!   constants are always those of the integrated law). Candidates are refined in order of
//!   transcribed cost until [`SOLUTIONS_COMPARED`] converge; the least control energy wins.
//!   With [`Preference::StayNearTarget`] (what the in-flight planner uses) the initial paths are
//!   ranked by their farthest point from the target instead, transcribed and polished one at a
//!   time in that order, and the first that converges wins (so usually one SQP solve, not
//!   eight): the least-energy winding often glides far away and back, and along such a path the
//!   altitude margin drains early, so an unmodelled headwind leaves the replans nothing to
//!   shorten (P1 wind-error Monte Carlo, lateral control, when this was introduced: mean miss
//!   12.6 m with the least energy, 6.1 m staying near).
//! * Fallbacks: the original screened multi-start (the law fitted to each CSC reference and a
//!   grid of scaled constants, [`SCREENED_STARTS`] refined), then continuation in the offset
//!   (start position scaled by λ < 1, margin held, λ walked to 1). A warm start (previous
//!   solution, its winding) is tried before everything and usually needs 1–3 iterations.
//! * Candidates whose transcribed cost exceeds `PRUNE_FACTOR` × the best converged ∫κ² ds
//!   are skipped (the transcription predicts the law's energy to a few per cent).
//! * Acceptance: the polish iterates to [`RESIDUAL_TOLERANCE`]; where the law is so unstable
//!   that rounding stops it earlier, a stalled residual below [`STALLED_TOLERANCE`] (1 cm, 50×
//!   inside the replay tolerance) is accepted.
//! * Measured on 1,000 random cases (±2 km in the wind-fixed frame, any heading, η ∈ (1, 5],
//!   Parafoil 1; tests/min_energy.rs): 99.5 % converge and replay within tolerance (68 % before
//!   the transcription and multiple-shooting stages, and the solutions found now have lower
//!   control energy); the planner-acceptance set gives 507/508. The remaining failures are
//!   ≈ 2 km offsets with η < 1.4 where the law is extremely unstable (end-point sensitivity to
//!   the constants ~1e12 m): the solution converges but the independent 401-sample replay of its
//!   curvature ends 0.5–0.75 m off, or (one case) no candidate converges
//!   ([`MinEnergyFailure::NoConvergence`]).
//! * The iterations do not allocate: fixed-size arrays, and sampling writes into a caller's
//!   reused `Vec`.

// `!(a <= b)` is deliberate throughout: it also rejects NaN. Index loops read better than
// iterator chains in the small fixed-size matrix code.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

use crate::error::{check_finite, check_positive, invalid, Error};
use crate::frames::{wrap_pi, TWO_PI};
use crate::model::canopy::Performance;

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

/// Position tolerance of [`ReplayCheck::reaches_target`], metres.
pub const REPLAY_POSITION_TOLERANCE: f64 = 0.5;

/// Heading tolerance of [`ReplayCheck::reaches_target`], radians (0.5°).
pub const REPLAY_HEADING_TOLERANCE: f64 = 0.5 * core::f64::consts::PI / 180.0;

/// A fixed-time planning problem in the wind-fixed planning frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MinEnergyProblem {
    /// Initial (x, y, ψ): metres, metres, radians (ψ from x toward y).
    pub start: (f64, f64, f64),
    /// τ_f: altitude to lose before reaching the target, metres.
    pub tau_f: f64,
    /// Reduced planning model at the planning density.
    pub perf: Performance,
}

impl MinEnergyProblem {
    /// Checks that every field is finite and physically meaningful; errors name the field.
    pub fn validate(&self) -> crate::Result<()> {
        let (x, y, psi) = self.start;
        check_finite("min_energy.start.x", x)?;
        check_finite("min_energy.start.y", y)?;
        check_finite("min_energy.start.psi", psi)?;
        if libm::hypot(x, y) > 1.0e6 {
            return Err(invalid(
                "min_energy.start",
                format!("offset from the target must be at most 1000 km, got ({x}, {y}) m"),
            ));
        }
        if libm::fabs(psi) > 1.0e3 {
            return Err(invalid(
                "min_energy.start.psi",
                format!("must be at most 1000 rad in magnitude, got {psi}"),
            ));
        }
        check_positive("min_energy.tau_f", self.tau_f, 1.0e6)?;
        let p = &self.perf;
        check_positive("min_energy.perf.glide_slope", p.glide_slope, 1.0e3)?;
        check_positive("min_energy.perf.min_radius", p.min_radius, 1.0e6)?;
        check_positive(
            "min_energy.perf.straight_airspeed",
            p.straight_airspeed,
            1.0e3,
        )?;
        check_positive("min_energy.perf.cos_glide_angle", p.cos_glide_angle, 1.0)?;
        if !(p.max_bank > 0.0 && p.max_bank < core::f64::consts::FRAC_PI_2) {
            return Err(invalid(
                "min_energy.perf.max_bank",
                format!("must be in (0, π/2) rad, got {}", p.max_bank),
            ));
        }
        let steps = raw_steps(self);
        if !(steps <= MAX_STEPS as f64) {
            return Err(invalid(
                "min_energy.tau_f",
                format!(
                    "{} m of altitude is {:.0} minimum turn radii of path, more than the {} the \
                     integrator allows",
                    self.tau_f,
                    self.tau_f / (p.glide_slope * p.min_radius),
                    (MAX_STEPS as f64 * STEP_TURN_FRACTION) as usize
                ),
            ));
        }
        Ok(())
    }
}

fn raw_steps(problem: &MinEnergyProblem) -> f64 {
    let p = &problem.perf;
    let path_length = problem.tau_f / p.glide_slope;
    libm::ceil(path_length / (STEP_TURN_FRACTION * p.min_radius))
}

/// The constants of the guidance law κ = sat(−(c1 x + c2 y + c3)) and the winding it was solved
/// for (ψ(τ_f) = 2π · `winding`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    /// c1 = −p_y, 1/m².
    pub c1: f64,
    /// c2 = p_x, 1/m².
    pub c2: f64,
    /// c3, 1/m (the unsaturated curvature command at the target is −c3).
    pub c3: f64,
    /// Number of full turns m in ψ(τ_f) = 2π m.
    pub winding: i32,
}

/// A converged minimum-control-energy path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MinEnergyPath {
    /// Guidance-law constants.
    pub coefficients: Coefficients,
    /// Levenberg–Marquardt iterations spent in total (all starts and windings tried).
    pub iterations: usize,
    /// Scaled end-point residual of the solution, metres (‖(x, y, r_min Δψ)‖).
    pub residual: f64,
    /// ½∫κ² ds over the horizontal path, 1/m.
    pub control_energy: f64,
    /// RK4 steps used per integration.
    pub steps: usize,
    /// Whether the warm start converged (no cold multi-start was needed).
    pub warm_started: bool,
}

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

/// One sample of a planned path: the reference point the tracking controller follows
/// ([`crate::planning::reference::ReferencePoint`]; ψ is continuous and ends at 2π · winding).
pub use crate::planning::reference::ReferencePoint as PathSample;

/// k(κ) and dk/dκ from a cubic-Hermite table in u = |κ|/κ_max ∈ [0, 1].
#[derive(Debug, Clone, Copy)]
struct SlopeTable {
    max_curvature: f64,
    value: [f64; SLOPE_TABLE_NODES],
    /// dk/du at the nodes.
    slope: [f64; SLOPE_TABLE_NODES],
}

impl SlopeTable {
    fn new(perf: &Performance) -> SlopeTable {
        let max_curvature = perf.max_curvature();
        let mut value = [0.0; SLOPE_TABLE_NODES];
        let mut slope = [0.0; SLOPE_TABLE_NODES];
        let last = (SLOPE_TABLE_NODES - 1) as f64;
        for i in 0..SLOPE_TABLE_NODES {
            let kappa = max_curvature * i as f64 / last;
            let bank = perf.bank_for_curvature(kappa);
            value[i] = perf.turn_slope(bank);
            // dk/dκ = (dk_T/dσ) / (dκ/dσ); dk_T/dσ = k_G sin σ / cos² σ.
            let c = libm::cos(bank);
            let dk_dbank = perf.glide_slope * libm::sin(bank) / (c * c);
            let h = 1e-6;
            let dkappa_dbank = (perf.curvature(bank + h) - perf.curvature(bank - h)) / (2.0 * h);
            slope[i] = dk_dbank / dkappa_dbank * max_curvature;
        }
        SlopeTable {
            max_curvature,
            value,
            slope,
        }
    }

    /// (k, dk/dκ) at signed curvature `kappa` (|κ| ≤ κ_max).
    #[inline]
    fn eval(&self, kappa: f64) -> (f64, f64) {
        let u = (libm::fabs(kappa) / self.max_curvature).min(1.0);
        let last = (SLOPE_TABLE_NODES - 1) as f64;
        let (k, dk_dt, _) = self.cell(u * last);
        // dt/dκ = sign(κ) · last / κ_max.
        let dk = dk_dt * last / self.max_curvature;
        (k, if kappa < 0.0 { -dk } else { dk })
    }
}

impl SlopeTable {
    /// (k, dk/dκ, d²k/dκ²) at any signed curvature: the table inside |κ| ≤ κ_max, extended
    /// linearly beyond (for the direct transcription's penalised iterates).
    #[inline]
    fn eval2(&self, kappa: f64) -> (f64, f64, f64) {
        let last = (SLOPE_TABLE_NODES - 1) as f64;
        let a = libm::fabs(kappa);
        let sign = if kappa < 0.0 { -1.0 } else { 1.0 };
        if a > self.max_curvature {
            let k_end = self.value[SLOPE_TABLE_NODES - 1];
            let dk_end = self.slope[SLOPE_TABLE_NODES - 1] / self.max_curvature;
            return (
                k_end + dk_end * (a - self.max_curvature),
                sign * dk_end,
                0.0,
            );
        }
        let (k, dk_dt, ddk_dt) = self.cell(a / self.max_curvature * last);
        let f = last / self.max_curvature;
        (k, sign * dk_dt * f, ddk_dt * f * f)
    }

    /// The cubic Hermite cell at table coordinate s ∈ [0, nodes − 1] (s = |κ|/κ_max · (nodes −
    /// 1)): (k, dk/dt, d²k/dt²) in the cell's own t ∈ [0, 1].
    #[inline]
    fn cell(&self, s: f64) -> (f64, f64, f64) {
        let last = (SLOPE_TABLE_NODES - 1) as f64;
        let i = (s as usize).min(SLOPE_TABLE_NODES - 2);
        let t = s - i as f64;
        let h = 1.0 / last;
        let (p0, p1) = (self.value[i], self.value[i + 1]);
        let (m0, m1) = (self.slope[i] * h, self.slope[i + 1] * h);
        let t2 = t * t;
        let t3 = t2 * t;
        let k = (2.0 * t3 - 3.0 * t2 + 1.0) * p0
            + (t3 - 2.0 * t2 + t) * m0
            + (-2.0 * t3 + 3.0 * t2) * p1
            + (t3 - t2) * m1;
        let dk_dt = (6.0 * t2 - 6.0 * t) * p0
            + (3.0 * t2 - 4.0 * t + 1.0) * m0
            + (-6.0 * t2 + 6.0 * t) * p1
            + (3.0 * t2 - 2.0 * t) * m1;
        let ddk_dt = (12.0 * t - 6.0) * p0
            + (6.0 * t - 4.0) * m0
            + (-12.0 * t + 6.0) * p1
            + (6.0 * t - 2.0) * m1;
        (k, dk_dt, ddk_dt)
    }
}

/// See [`MinEnergySolver::law_point`].
#[derive(Debug, Clone, Copy)]
struct LawPoint {
    inside: bool,
    kappa: f64,
    g: f64,
    dg: f64,
    dh: f64,
    sn: f64,
    cs: f64,
}

/// Augmented RK4 state: x, y, ψ, the 3×3 sensitivity ∂(x, y, ψ)/∂(c1, c2, c3) row by row, and
/// the accumulated ½∫κ² ds.
type Augmented = [f64; 13];

/// The end of one integration.
#[derive(Debug, Clone, Copy)]
struct EndPoint {
    state: [f64; 3],
    sensitivity: [[f64; 3]; 3],
    energy: f64,
}

/// Solver with the k(κ) table for one [`Performance`] (rebuilt when a problem brings another).
#[derive(Debug, Clone)]
pub struct MinEnergySolver {
    perf: Performance,
    table: SlopeTable,
    continuation: bool,
    preference: Preference,
    screened_starts: usize,
    solutions_compared: usize,
    direct: Transcription,
    /// Dense lifted-Newton system of the multiple-shooting fallback (reused).
    dense: Vec<f64>,
}

/// Per-solve constants: scales and integration grid.
#[derive(Debug, Clone, Copy)]
struct Setup {
    start: [f64; 3],
    tau_f: f64,
    steps: usize,
    /// Length scale for the heading residual and the curvature unknowns: r_min.
    length: f64,
    /// Position scale of the c1, c2 unknowns: max(offset, r_min).
    position: f64,
    max_curvature: f64,
}

impl Setup {
    /// Scaled unknowns → coefficients.
    #[inline]
    fn coefficients(&self, a: &[f64; 3]) -> [f64; 3] {
        let s12 = 1.0 / (self.length * self.position);
        [a[0] * s12, a[1] * s12, a[2] / self.length]
    }

    #[inline]
    fn scaled(&self, c: &[f64; 3]) -> [f64; 3] {
        let s12 = self.length * self.position;
        [c[0] * s12, c[1] * s12, c[2] * self.length]
    }
}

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

/// Keeps in `slot` whichever failed attempt (with its winding) ends nearest the target.
fn keep_least_residual(slot: &mut Option<(Attempt, i32)>, att: Attempt, m: i32) {
    if slot
        .as_ref()
        .map_or(true, |(w, _)| att.residual < w.residual)
    {
        *slot = Some((att, m));
    }
}

/// Outcome of one Levenberg–Marquardt run.
#[derive(Debug, Clone, Copy)]
struct Attempt {
    scaled: [f64; 3],
    residual: f64,
    energy: f64,
    iterations: usize,
    converged: bool,
}

impl MinEnergySolver {
    /// A solver for `perf` (builds the k(κ) table: a few dozen `bank_for_curvature` solves).
    pub fn new(perf: Performance) -> MinEnergySolver {
        MinEnergySolver {
            perf,
            table: SlopeTable::new(&perf),
            continuation: true,
            preference: Preference::LeastEnergy,
            screened_starts: SCREENED_STARTS,
            solutions_compared: SOLUTIONS_COMPARED,
            direct: Transcription::default(),
            dense: Vec::new(),
        }
    }

    /// Reserves the solver's buffers for the largest problem it accepts (the direct
    /// transcription at [`DIRECT_MAX_SEGMENTS`], the multiple-shooting Newton matrix at its most
    /// intervals), so that an in-flight planner never allocates on a problem larger than the
    /// ones before it.
    pub fn reserve_for_flight(&mut self) {
        self.direct.reserve_max();
        let n = 3 * SHOOTING_INTERVALS_MAX;
        self.dense
            .reserve_exact((n * (n + 1)).saturating_sub(self.dense.len()));
    }

    /// The performance the table was built for.
    pub fn performance(&self) -> &Performance {
        &self.perf
    }

    /// RK4 steps used for `problem`: the horizontal path length is at most τ_f / k_G, and each
    /// step covers at most [`STEP_TURN_FRACTION`] × r_min of it (clamped to
    /// [[`MIN_STEPS`], [`MAX_STEPS`]]).
    pub fn steps_for(problem: &MinEnergyProblem) -> usize {
        let n = raw_steps(problem);
        if n.is_finite() {
            (n as usize).clamp(MIN_STEPS, MAX_STEPS)
        } else {
            MAX_STEPS
        }
    }

    /// Validates, refreshes the table if `problem.perf` changed, and sets the grid: the step count
    /// is [`MinEnergySolver::steps_for`] rounded up to a multiple of the sample intervals, so the
    /// sampled path is exactly the solved one.
    fn prepare(
        &mut self,
        problem: &MinEnergyProblem,
        samples: usize,
    ) -> Result<Setup, MinEnergyFailure> {
        problem.validate().map_err(MinEnergyFailure::Invalid)?;
        if problem.perf != self.perf {
            self.perf = problem.perf;
            self.table = SlopeTable::new(&problem.perf);
        }
        let (x, y, psi) = problem.start;
        let length = problem.perf.min_radius;
        Ok(Setup {
            start: [x, y, psi],
            tau_f: problem.tau_f,
            steps: {
                let intervals = samples.max(2) - 1;
                Self::steps_for(problem).div_ceil(intervals) * intervals
            },
            length,
            position: libm::hypot(x, y).max(length),
            max_curvature: problem.perf.max_curvature(),
        })
    }

    /// The law and the reduced model at one state, shared by the right-hand sides: the
    /// commanded curvature κ = sat(−(c1 x + c2 y + c3)) (eqs. 71–72), whether it is unsaturated,
    /// g = 1/k(κ) (horizontal metres per metre of τ), dg/dκ, d(κ g)/dκ and sincos ψ.
    #[inline(always)]
    fn law_point(&self, x: f64, y: f64, psi: f64, c: &[f64; 3], max_curvature: f64) -> LawPoint {
        let raw = -(c[0] * x + c[1] * y + c[2]);
        let kappa = raw.clamp(-max_curvature, max_curvature);
        let (k, dk) = self.table.eval(kappa);
        let g = 1.0 / k;
        let dg = -dk * g * g;
        let (sn, cs) = libm::sincos(psi);
        LawPoint {
            inside: raw > -max_curvature && raw < max_curvature,
            kappa,
            g,
            dg,
            dh: g + kappa * dg,
            sn,
            cs,
        }
    }

    /// Right-hand side of the augmented system.
    #[inline]
    fn derivative(&self, a: &Augmented, c: &[f64; 3], max_curvature: f64) -> Augmented {
        let (x, y) = (a[0], a[1]);
        let LawPoint {
            inside,
            kappa,
            g,
            dg,
            dh,
            sn,
            cs,
        } = self.law_point(x, y, a[2], c, max_curvature);
        let mut d = [0.0; 13];
        d[0] = cs * g;
        d[1] = sn * g;
        d[2] = kappa * g;
        // w_j = ∂κ/∂c_j along the trajectory = −(c1 ∂x/∂c_j + c2 ∂y/∂c_j + e_j), e = (x, y, 1).
        for j in 0..3 {
            let w = if inside {
                let e = [x, y, 1.0][j];
                -(c[0] * a[3 + j] + c[1] * a[6 + j] + e)
            } else {
                0.0
            };
            let s_psi = a[9 + j];
            d[3 + j] = -sn * g * s_psi + cs * dg * w;
            d[6 + j] = cs * g * s_psi + sn * dg * w;
            d[9 + j] = dh * w;
        }
        d[12] = 0.5 * kappa * kappa * g;
        d
    }

    /// One RK4 step of the state alone (bit-identical to the state part of
    /// [`MinEnergySolver::rk4_step`]: the state derivatives do not depend on the sensitivities).
    #[inline]
    fn rk4_state_step(&self, a: &[f64; 3], c: &[f64; 3], h: f64, kmax: f64) -> [f64; 3] {
        let f = |s: &[f64; 3]| {
            let raw = -(c[0] * s[0] + c[1] * s[1] + c[2]);
            let kappa = raw.clamp(-kmax, kmax);
            let (k, _) = self.table.eval(kappa);
            let g = 1.0 / k;
            let (sn, cs) = libm::sincos(s[2]);
            [cs * g, sn * g, kappa * g]
        };
        let k1 = f(a);
        let mut t = [0.0; 3];
        for i in 0..3 {
            t[i] = a[i] + 0.5 * h * k1[i];
        }
        let k2 = f(&t);
        for i in 0..3 {
            t[i] = a[i] + 0.5 * h * k2[i];
        }
        let k3 = f(&t);
        for i in 0..3 {
            t[i] = a[i] + h * k3[i];
        }
        let k4 = f(&t);
        let mut out = [0.0; 3];
        for i in 0..3 {
            out[i] = a[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        out
    }

    #[inline]
    fn rk4_step(&self, a: &Augmented, c: &[f64; 3], h: f64, kmax: f64) -> Augmented {
        let k1 = self.derivative(a, c, kmax);
        let mut t = [0.0; 13];
        for i in 0..13 {
            t[i] = a[i] + 0.5 * h * k1[i];
        }
        let k2 = self.derivative(&t, c, kmax);
        for i in 0..13 {
            t[i] = a[i] + 0.5 * h * k2[i];
        }
        let k3 = self.derivative(&t, c, kmax);
        for i in 0..13 {
            t[i] = a[i] + h * k3[i];
        }
        let k4 = self.derivative(&t, c, kmax);
        let mut out = [0.0; 13];
        for i in 0..13 {
            out[i] = a[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        out
    }

    fn integrate(&self, setup: &Setup, c: &[f64; 3], steps: usize) -> EndPoint {
        let mut a: Augmented = [0.0; 13];
        a[0] = setup.start[0];
        a[1] = setup.start[1];
        a[2] = setup.start[2];
        let h = setup.tau_f / steps as f64;
        for _ in 0..steps {
            a = self.rk4_step(&a, c, h, setup.max_curvature);
        }
        EndPoint {
            state: [a[0], a[1], a[2]],
            sensitivity: [[a[3], a[4], a[5]], [a[6], a[7], a[8]], [a[9], a[10], a[11]]],
            energy: a[12],
        }
    }

    /// End point (x, y, ψ) of the law with `coefficients` integrated with `steps` RK4 steps (for
    /// convergence studies; the solver uses [`MinEnergySolver::steps_for`]).
    pub fn endpoint(
        &mut self,
        problem: &MinEnergyProblem,
        coefficients: &Coefficients,
        steps: usize,
    ) -> Result<(f64, f64, f64), MinEnergyFailure> {
        let setup = self.prepare(problem, 2)?;
        let c = [coefficients.c1, coefficients.c2, coefficients.c3];
        let e = self.integrate(&setup, &c, steps.clamp(1, MAX_STEPS * 16));
        Ok((e.state[0], e.state[1], e.state[2]))
    }

    /// Scaled residual vector for winding `m`.
    #[inline]
    fn residual(setup: &Setup, e: &EndPoint, m: i32) -> [f64; 3] {
        [
            e.state[0],
            e.state[1],
            setup.length * (e.state[2] - TWO_PI * m as f64),
        ]
    }

    /// Jacobian of the scaled residual with respect to the scaled unknowns.
    #[inline]
    fn jacobian(setup: &Setup, e: &EndPoint) -> [[f64; 3]; 3] {
        let s12 = 1.0 / (setup.length * setup.position);
        let col = [s12, s12, 1.0 / setup.length];
        let row = [1.0, 1.0, setup.length];
        let mut j = [[0.0; 3]; 3];
        for (r, jr) in j.iter_mut().enumerate() {
            for (cidx, v) in jr.iter_mut().enumerate() {
                *v = e.sensitivity[r][cidx] * col[cidx] * row[r];
            }
        }
        j
    }

    /// Damped Newton / Levenberg–Marquardt from scaled unknowns `a0` towards winding `m`.
    fn levenberg_marquardt(&self, setup: &Setup, a0: [f64; 3], m: i32) -> Attempt {
        self.lm_stage(
            setup,
            a0,
            m,
            [0.0; 3],
            MAX_ITERATIONS_PER_START,
            RESIDUAL_TOLERANCE,
        )
    }

    /// One Levenberg–Marquardt solve of r(a) − `offset` = 0 to `tolerance`.
    fn lm_stage(
        &self,
        setup: &Setup,
        a0: [f64; 3],
        m: i32,
        offset: [f64; 3],
        max_iterations: usize,
        tolerance: f64,
    ) -> Attempt {
        let shifted = |e: &EndPoint| {
            let r = Self::residual(setup, e, m);
            [r[0] - offset[0], r[1] - offset[1], r[2] - offset[2]]
        };
        let mut a = a0;
        let mut e = self.integrate(setup, &setup.coefficients(&a), setup.steps);
        let mut r = shifted(&e);
        let mut norm = norm3(&r);
        let mut lambda = 1e-3;
        let mut iterations = 0;
        while iterations < max_iterations {
            if norm < tolerance {
                break;
            }
            iterations += 1;
            let j = Self::jacobian(setup, &e);
            // Damped Newton first: J δ = −r (conditioning not squared), halving the step until
            // the residual norm drops.
            if let Some(newton) = solve3(&j, &[-r[0], -r[1], -r[2]]) {
                let mut scale = 1.0;
                let dn = norm3(&newton);
                if dn > NEWTON_STEP_LIMIT {
                    scale = NEWTON_STEP_LIMIT / dn;
                }
                let mut accepted = false;
                for _ in 0..8 {
                    let trial = [
                        a[0] + scale * newton[0],
                        a[1] + scale * newton[1],
                        a[2] + scale * newton[2],
                    ];
                    let et = self.integrate(setup, &setup.coefficients(&trial), setup.steps);
                    let rt = shifted(&et);
                    let nt = norm3(&rt);
                    if nt.is_finite() && nt < norm {
                        a = trial;
                        e = et;
                        r = rt;
                        norm = nt;
                        accepted = true;
                        break;
                    }
                    scale *= 0.5;
                }
                if accepted {
                    continue;
                }
            }
            // Normal equations JᵀJ δ = −Jᵀ r with Marquardt's diagonal scaling.
            let mut jtj = [[0.0; 3]; 3];
            for p in 0..3 {
                for q in 0..3 {
                    jtj[p][q] = (0..3).map(|k| j[k][p] * j[k][q]).sum();
                }
            }
            let trace = (jtj[0][0] + jtj[1][1] + jtj[2][2]).max(1e-300);
            let mut accepted = false;
            for _ in 0..12 {
                // Augmented least squares [J; √λ D] δ ≈ [−r; 0] by QR (JᵀJ's squared
                // conditioning would lose the step on stiff long paths).
                let mut aug = [[0.0; 3]; 6];
                let mut rhs = [0.0; 6];
                for p in 0..3 {
                    aug[p] = j[p];
                    rhs[p] = -r[p];
                    aug[3 + p][p] = libm::sqrt(lambda * (jtj[p][p] + 1e-9 * trace));
                }
                let Some(mut delta) = least_squares_6x3(aug, rhs) else {
                    lambda *= 10.0;
                    continue;
                };
                // Trust region in scaled units: at most a curvature change of ~κ_max scale.
                let dn = norm3(&delta);
                let limit = 2.0;
                if dn > limit {
                    for d in delta.iter_mut() {
                        *d *= limit / dn;
                    }
                }
                let trial = [a[0] + delta[0], a[1] + delta[1], a[2] + delta[2]];
                let et = self.integrate(setup, &setup.coefficients(&trial), setup.steps);
                let rt = shifted(&et);
                let nt = norm3(&rt);
                if nt.is_finite() && nt < norm {
                    a = trial;
                    e = et;
                    r = rt;
                    norm = nt;
                    lambda = (lambda * 0.2).max(1e-12);
                    accepted = true;
                    break;
                }
                lambda *= 8.0;
            }
            if !accepted {
                break;
            }
        }
        Attempt {
            scaled: a,
            residual: norm,
            energy: e.energy,
            iterations,
            // A stall within STALLED_TOLERANCE (far inside the replay tolerance) also counts: on
            // the longest paths rounding keeps the last digits of the residual from settling.
            converged: norm < tolerance || norm < STALLED_TOLERANCE,
        }
    }

    /// Levenberg–Marquardt from `guess` alone, towards `guess.winding` (no multi-start): for
    /// callers that prefer a fast failure to a cold solve.
    pub fn refine(
        &mut self,
        problem: &MinEnergyProblem,
        guess: &Coefficients,
        samples: usize,
        out: &mut Vec<PathSample>,
    ) -> Result<MinEnergyPath, MinEnergyFailure> {
        if samples < 2 {
            return Err(MinEnergyFailure::TooFewSamples(samples));
        }
        let setup = self.prepare(problem, samples)?;
        let c = [guess.c1, guess.c2, guess.c3];
        if !c.iter().all(|v| v.is_finite()) {
            return Err(MinEnergyFailure::Invalid(invalid(
                "min_energy.guess",
                format!("coefficients must be finite, got {c:?}"),
            )));
        }
        let att = self.levenberg_marquardt(&setup, setup.scaled(&c), guess.winding);
        if att.converged {
            let path = self.finish(&setup, &att, guess.winding, att.iterations, true);
            self.sample(&setup, &path.coefficients, samples, out);
            Ok(path)
        } else {
            let c = setup.coefficients(&att.scaled);
            Err(MinEnergyFailure::NoConvergence {
                best_residual: att.residual,
                best: Coefficients {
                    c1: c[0],
                    c2: c[1],
                    c3: c[2],
                    winding: guess.winding,
                },
                iterations: att.iterations,
            })
        }
    }

    /// Whether [`MinEnergySolver::solve`] falls back to the (costly) offset continuation when the
    /// multi-start fails (default on). The hybrid planner turns it off: it has the modified Dubins
    /// path to fall back on, and a guidance cycle should not spend tens of milliseconds here.
    pub fn set_continuation(&mut self, on: bool) {
        self.continuation = on;
    }

    /// [`replay`] of `samples` from `start` with the solver's k(κ) table (relative error below
    /// 1e-9) instead of a bank solve per evaluation: cheap enough to check every in-flight plan.
    pub fn replay(
        &self,
        start: (f64, f64, f64),
        samples: &[PathSample],
    ) -> crate::Result<ReplayCheck> {
        replay_with(|kappa| self.table.eval(kappa).0, start, samples)
    }

    /// Sets which of several converged windings is returned (default
    /// [`Preference::LeastEnergy`]).
    pub fn set_preference(&mut self, preference: Preference) {
        self.preference = preference;
    }

    /// Sets the multi-start budget: Levenberg–Marquardt runs from at most `screened_starts` of
    /// the screened guesses, stopping after `solutions_compared` converge (the preferred one is
    /// kept, see [`Preference`]). Defaults: [`SCREENED_STARTS`], [`SOLUTIONS_COMPARED`].
    pub fn set_budget(&mut self, screened_starts: usize, solutions_compared: usize) {
        self.screened_starts = screened_starts.max(1);
        self.solutions_compared = solutions_compared.max(1);
    }

    /// Solves `problem` and writes `samples` evenly spaced samples (τ = 0 … τ_f) into `out`
    /// (cleared first; its capacity is reused).
    ///
    /// A `warm_start` (typically the previous solution of a nearby problem) is tried first with its
    /// own winding. If it is absent or fails, the screened multi-start and then the offset
    /// continuation described in the module docs are tried.
    pub fn solve(
        &mut self,
        problem: &MinEnergyProblem,
        warm_start: Option<&Coefficients>,
        samples: usize,
        out: &mut Vec<PathSample>,
    ) -> Result<MinEnergyPath, MinEnergyFailure> {
        if samples < 2 {
            return Err(MinEnergyFailure::TooFewSamples(samples));
        }
        let setup = self.prepare(problem, samples)?;
        let mut total_iterations = 0;
        let mut best_failure: Option<(f64, [f64; 3], i32)> = None;
        let note_failure = |att: &Attempt, m: i32, best: &mut Option<(f64, [f64; 3], i32)>| {
            if best.map_or(true, |(r, _, _)| att.residual < r) {
                *best = Some((att.residual, att.scaled, m));
            }
        };

        if let Some(w) = warm_start {
            if [w.c1, w.c2, w.c3].iter().all(|v| v.is_finite()) {
                let a0 = setup.scaled(&[w.c1, w.c2, w.c3]);
                // A warm start that works converges in a few iterations; one that needs many has
                // lost its basin, and the cold stages are cheaper than grinding on.
                let att = self.lm_stage(
                    &setup,
                    a0,
                    w.winding,
                    [0.0; 3],
                    WARM_START_ITERATIONS,
                    RESIDUAL_TOLERANCE,
                );
                total_iterations += att.iterations;
                if att.converged {
                    let path = self.finish(&setup, &att, w.winding, total_iterations, true);
                    self.sample(&setup, &path.coefficients, samples, out);
                    return Ok(path);
                }
                note_failure(&att, w.winding, &mut best_failure);
            }
        }

        let (mut best, iterations, failure) = self.direct_starts(&setup);
        total_iterations += iterations;
        if let Some((att, m)) = failure {
            note_failure(&att, m, &mut best_failure);
        }
        if best.is_none() {
            let (found, iterations, failure) = self.multistart(&setup);
            best = found;
            total_iterations += iterations;
            if let Some((att, m)) = failure {
                note_failure(&att, m, &mut best_failure);
            }
        }
        let mut final_setup = setup;
        if best.is_none() && self.continuation {
            if let Some((att, m, s, iterations)) = self.distance_continuation(problem, samples) {
                total_iterations += iterations;
                best = Some((att, m));
                final_setup = s;
            }
        }
        let setup = final_setup;
        match best {
            Some((att, m)) => {
                let path = self.finish(&setup, &att, m, total_iterations, false);
                self.sample(&setup, &path.coefficients, samples, out);
                Ok(path)
            }
            None => {
                let (r, a, m) = best_failure.unwrap_or((f64::INFINITY, [0.0; 3], 0));
                let c = setup.coefficients(&a);
                Err(MinEnergyFailure::NoConvergence {
                    best_residual: r,
                    best: Coefficients {
                        c1: c[0],
                        c2: c[1],
                        c3: c[2],
                        winding: m,
                    },
                    iterations: total_iterations,
                })
            }
        }
    }

    /// Screened multi-start from the fixed candidate set; returns the converged attempt (if
    /// any), the iterations spent and the best failed attempt.
    #[allow(clippy::type_complexity)]
    fn multistart(&self, setup: &Setup) -> (Option<(Attempt, i32)>, usize, Option<(Attempt, i32)>) {
        let setup = *setup;
        let mut iterations = 0;
        let mut worst: Option<(Attempt, i32)> = None;
        let mut best: Option<(Attempt, i32)> = None;
        // Candidates: the law fitted to each CSC reference path that uses exactly τ_f (winding from
        // the reference), and a fixed grid of scaled constants (winding: nearest multiple of 2π to
        // the candidate's free end-point heading). Each is screened with one coarse integration
        // and Levenberg–Marquardt runs from the [`SCREENED_STARTS`] smallest screened residuals,
        // in that order, until one converges.
        let mut candidates = [([0.0; 3], 0i32, f64::INFINITY); CANDIDATES];
        let mut count = 0;
        let coarse = Setup {
            steps: (setup.steps / 4).max(MIN_STEPS / 2),
            ..setup
        };
        let mut push = |a: [f64; 3], m: Option<i32>, count: &mut usize| {
            let e = self.integrate(&coarse, &coarse.coefficients(&a), coarse.steps);
            let m = m.unwrap_or_else(|| libm::round(e.state[2] / TWO_PI) as i32);
            let r = norm3(&Self::residual(&coarse, &e, m));
            candidates[*count] = (a, m, if r.is_finite() { r } else { f64::INFINITY });
            *count += 1;
        };
        for word in CSC_WORDS {
            if let Some((a0, m)) = self.reference_guess(&setup, word) {
                push(a0, Some(m), &mut count);
            }
        }
        for a0 in grid_guesses() {
            push(a0, None, &mut count);
        }
        let list = &mut candidates[..count];
        list.sort_by(|p, q| p.2.total_cmp(&q.2));
        let mut found = 0;
        for &(a0, m, _) in list.iter().take(self.screened_starts) {
            let att = self.levenberg_marquardt(&setup, a0, m);
            iterations += att.iterations;
            if att.converged {
                if best
                    .as_ref()
                    .map_or(true, |(b, _): &(Attempt, i32)| att.energy < b.energy)
                {
                    best = Some((att, m));
                }
                found += 1;
                if found >= self.solutions_compared {
                    break;
                }
                continue;
            }
            keep_least_residual(&mut worst, att, m);
        }
        (best, iterations, worst)
    }

    /// Starts from the direct transcription (see [`Transcription`]) initialised on each CSC
    /// reference path that costs exactly τ_f: the law fitted to each transcribed optimum is
    /// polished by Levenberg–Marquardt, cheapest transcribed cost first.
    #[allow(clippy::type_complexity)]
    fn direct_starts(
        &mut self,
        setup: &Setup,
    ) -> (Option<(Attempt, i32)>, usize, Option<(Attempt, i32)>) {
        let r_min = setup.length;
        let length_estimate = setup.tau_f / self.perf.glide_slope;
        let nseg = libm::ceil(length_estimate / (DIRECT_SEGMENT_TURN * r_min));
        let nseg = if nseg.is_finite() {
            (nseg as usize).clamp(DIRECT_MIN_SEGMENTS, DIRECT_MAX_SEGMENTS)
        } else {
            DIRECT_MAX_SEGMENTS
        };
        if self.direct.segments != nseg {
            self.direct.resize(nseg);
        }
        const MOST: usize = 9;
        let intervals = libm::ceil(length_estimate / (SHOOTING_INTERVAL_RADII * r_min));
        let intervals = if intervals.is_finite() {
            (intervals as usize)
                .clamp(2, SHOOTING_INTERVALS_MAX)
                .min(setup.steps)
        } else {
            SHOOTING_INTERVALS_MAX
        };
        // References: the CSC words that can cost exactly τ_f, with their windings.
        let mut references = [((0.0, 0.0), 0.0, 0.0, 0.0, 0.0, 0i32); 4];
        let mut reference_count = 0;
        for word in CSC_WORDS {
            if let Some((r, t, p, q)) = self.reference_radius(setup, word) {
                let end = setup.start[2] + word.0 * t + word.1 * q;
                let m = libm::round(end / TWO_PI) as i32;
                references[reference_count] = (word, r, t, p, q, m);
                reference_count += 1;
            }
        }
        if reference_count == 0 {
            return (None, 0, None);
        }
        // Windings tried: the least-turning one (nearest multiple of 2π to the start heading)
        // and its neighbours, and each reference's own.
        let nearest = libm::round(setup.start[2] / TWO_PI) as i32;
        let mut windings = [0i32; MOST];
        let mut winding_count = 0;
        for m in [nearest, nearest - 1, nearest + 1]
            .into_iter()
            .chain(references[..reference_count].iter().map(|r| r.5))
        {
            if !windings[..winding_count].contains(&m) {
                windings[winding_count] = m;
                winding_count += 1;
            }
        }
        if self.preference == Preference::StayNearTarget {
            return self.direct_starts_near(
                setup,
                &references[..reference_count],
                &windings[..winding_count],
                length_estimate,
                intervals,
            );
        }
        let mut candidates = [(f64::INFINITY, 0i32, [0.0; 3]); MOST];
        let mut nodes = [[[0.0; 3]; SHOOTING_INTERVALS_MAX]; MOST];
        let mut count = 0;
        for pass in 0..winding_count + 1 {
            let Some((length, m)) = self.initialise_pass(
                setup,
                &references[..reference_count],
                &windings[..winding_count],
                pass,
                length_estimate,
            ) else {
                continue;
            };
            let Some((cost, fitted)) =
                self.transcribe(setup, length, &mut nodes[count][..intervals])
            else {
                continue;
            };
            candidates[count] = (cost, m, fitted);
            count += 1;
        }
        let mut order = [0usize; MOST];
        for (i, o) in order.iter_mut().enumerate() {
            *o = i;
        }
        order[..count].sort_by(|&p, &q| candidates[p].0.total_cmp(&candidates[q].0));
        let mut iterations = 0;
        let mut best: Option<(Attempt, i32)> = None;
        let mut worst: Option<(Attempt, i32)> = None;
        let mut found = 0;
        for &index in order[..count].iter() {
            let (cost, m, fitted) = candidates[index];
            // The transcribed cost Σ κ² h approximates 2 × the law's ½∫κ² ds closely (a few
            // per cent), and candidates come cheapest first: once one has converged, a
            // candidate whose transcription costs clearly more cannot win.
            if let Some((b, _)) = &best {
                if cost > PRUNE_FACTOR * 2.0 * b.energy {
                    break;
                }
            }
            let (att, its) = self.polish(setup, fitted, m, &mut nodes[index][..intervals]);
            iterations += its;
            if att.converged {
                if best.as_ref().map_or(true, |(b, _)| att.energy < b.energy) {
                    best = Some((att, m));
                }
                found += 1;
                if found >= self.solutions_compared {
                    break;
                }
            } else {
                keep_least_residual(&mut worst, att, m);
            }
        }
        (best, iterations, worst)
    }

    /// Transcribes from the initial path already set (SQP), fits the law to the optimum and
    /// writes the multiple-shooting interval starts into `nodes` (one per interval). Returns the
    /// transcribed cost and the fitted scaled constants, or `None` if the transcription fails
    /// or violates its constraints by more than 5 % of τ_f.
    fn transcribe(
        &mut self,
        setup: &Setup,
        length: f64,
        nodes: &mut [[f64; 3]],
    ) -> Option<(f64, [f64; 3])> {
        let res = self
            .direct
            .solve(&self.table, setup.start, setup.tau_f, length)?;
        if !(res.violation < 0.05 * setup.tau_f) {
            return None;
        }
        let c = self
            .direct
            .fit(setup.start, res.length, setup.max_curvature, setup.position)?;
        // Scale the transcription's τ to τ_f so the nodes sit on the RK4 grid.
        let grid = setup.tau_f / setup.steps as f64;
        let ratio = res.tau / setup.tau_f;
        let intervals = nodes.len();
        self.direct.states_at(
            &self.table,
            setup.start,
            res.length,
            |j| Self::interval_start(setup, j, intervals) as f64 * grid * ratio,
            nodes,
        );
        Some((res.cost, setup.scaled(&c)))
    }

    /// Stages 2 and 3 from a fitted candidate: lifted multiple shooting from the transcribed
    /// `nodes`, then the single-shooting polish. Returns the polish and the iterations spent.
    fn polish(
        &mut self,
        setup: &Setup,
        fitted: [f64; 3],
        m: i32,
        nodes: &mut [[f64; 3]],
    ) -> (Attempt, usize) {
        let mut dense = core::mem::take(&mut self.dense);
        let (shot, shooting_iterations) =
            self.multiple_shooting(setup, fitted, m, nodes, &mut dense);
        self.dense = dense;
        let att = self.levenberg_marquardt(setup, shot.unwrap_or(fitted), m);
        (att, shooting_iterations + att.iterations)
    }

    /// Sets the transcription's initial path for `pass` (0: the smooth Bézier start; k > 0:
    /// winding `windings[k − 1]` from the CSC reference whose winding is nearest, then the
    /// widest, the difference spread as a uniform extra turn rate). Returns (length, winding).
    fn initialise_pass(
        &mut self,
        setup: &Setup,
        references: &[CscReference],
        windings: &[i32],
        pass: usize,
        length_estimate: f64,
    ) -> Option<(f64, i32)> {
        let smooth = pass == 0;
        let m = if smooth { 0 } else { windings[pass - 1] };
        let &(word, r, t, p, q, own) = references.iter().min_by(|a, b| {
            (a.5 - m)
                .abs()
                .cmp(&(b.5 - m).abs())
                .then(b.1.total_cmp(&a.1))
        })?;
        Some(if smooth {
            self.direct
                .initialise_smooth(setup.start, length_estimate, 0)
        } else {
            self.direct
                .initialise(setup.start, word, r, t, p, q, m - own)
        })
    }

    /// [`Preference::StayNearTarget`]: the initial paths are ranked by their farthest point from
    /// the target (whole r_min), and each is transcribed and polished only when its turn comes,
    /// the first that converges winning (a transcription is a full SQP solve: ranking by the
    /// initial paths saves all but one or two of them).
    #[allow(clippy::type_complexity)]
    fn direct_starts_near(
        &mut self,
        setup: &Setup,
        references: &[CscReference],
        windings: &[i32],
        length_estimate: f64,
        intervals: usize,
    ) -> (Option<(Attempt, i32)>, usize, Option<(Attempt, i32)>) {
        const MOST: usize = 9;
        let mut ranked = [(i64::MAX, 0usize); MOST];
        let mut count = 0;
        for pass in 0..(windings.len() + 1).min(MOST) {
            if let Some((length, _)) =
                self.initialise_pass(setup, references, windings, pass, length_estimate)
            {
                let farthest = self.direct.farthest(setup.start, length);
                ranked[count] = (libm::floor(farthest / setup.length) as i64, pass);
                count += 1;
            }
        }
        ranked[..count].sort_unstable();
        let mut iterations = 0;
        let mut worst: Option<(Attempt, i32)> = None;
        let mut nodes = [[0.0; 3]; SHOOTING_INTERVALS_MAX];
        for &(_, pass) in &ranked[..count] {
            let Some((length, m)) =
                self.initialise_pass(setup, references, windings, pass, length_estimate)
            else {
                continue;
            };
            let Some((_, fitted)) = self.transcribe(setup, length, &mut nodes[..intervals]) else {
                continue;
            };
            let (att, its) = self.polish(setup, fitted, m, &mut nodes[..intervals]);
            iterations += its;
            if att.converged {
                return (Some((att, m)), iterations, worst);
            }
            keep_least_residual(&mut worst, att, m);
        }
        (None, iterations, worst)
    }

    /// Continuation in the offset: the start position is scaled by λ (heading and altitude
    /// margin η kept) from a short problem that the multi-start solves up to the real one, each
    /// stage warm-started from the previous (the family deforms continuously as the offset
    /// grows, while the screened guesses lose their basin at large offsets).
    fn distance_continuation(
        &mut self,
        problem: &MinEnergyProblem,
        samples: usize,
    ) -> Option<(Attempt, i32, Setup, usize)> {
        let tau_360 = problem.perf.tau_360();
        let full = self.prepare(problem, samples).ok()?;
        let margin = (problem.tau_f - self.tau_min_csc(&full)?) / tau_360;
        if !(margin > 0.0) {
            return None;
        }
        let at = |solver: &mut MinEnergySolver, lambda: f64| -> Option<Setup> {
            let mut p = *problem;
            p.start.0 *= lambda;
            p.start.1 *= lambda;
            let mut s = solver.prepare(&p, samples).ok()?;
            s.tau_f = solver.tau_min_csc(&s)? + margin * tau_360;
            if lambda >= 1.0 {
                s.tau_f = problem.tau_f;
            }
            Some(s)
        };
        let mut iterations = 0;
        let mut lambda = 0.0;
        let mut current: Option<(Attempt, i32, Setup)> = None;
        for first in [0.4, 0.25, 0.12] {
            let s = at(self, first)?;
            let (found, it, _) = self.multistart(&s);
            iterations += it;
            if let Some((att, m)) = found {
                current = Some((att, m, s));
                lambda = first;
                break;
            }
        }
        let (mut att, m, mut s) = current?;
        let mut step = 0.15;
        while lambda < 1.0 {
            let next = (lambda + step).min(1.0);
            let ns = at(self, next)?;
            let c = s.coefficients(&att.scaled);
            let trial = self.levenberg_marquardt(&ns, ns.scaled(&c), m);
            iterations += trial.iterations;
            if trial.converged {
                att = trial;
                s = ns;
                lambda = next;
                step = (step * 1.5).min(0.5);
            } else {
                step *= 0.5;
                if step < 0.01 {
                    return None;
                }
            }
        }
        Some((att, m, s, iterations))
    }

    fn finish(
        &self,
        setup: &Setup,
        att: &Attempt,
        m: i32,
        iterations: usize,
        warm: bool,
    ) -> MinEnergyPath {
        let c = setup.coefficients(&att.scaled);
        MinEnergyPath {
            coefficients: Coefficients {
                c1: c[0],
                c2: c[1],
                c3: c[2],
                winding: m,
            },
            iterations,
            residual: att.residual,
            control_energy: att.energy,
            steps: setup.steps,
            warm_started: warm,
        }
    }

    /// Integrates the solution once more and records `samples` evenly spaced samples.
    fn sample(
        &self,
        setup: &Setup,
        coefficients: &Coefficients,
        samples: usize,
        out: &mut Vec<PathSample>,
    ) {
        out.clear();
        let c = [coefficients.c1, coefficients.c2, coefficients.c3];
        let intervals = samples - 1;
        let sub = setup.steps / intervals;
        let h = setup.tau_f / setup.steps as f64;
        let mut a = setup.start;
        let kmax = setup.max_curvature;
        for i in 0..samples {
            let kappa = (-(c[0] * a[0] + c[1] * a[1] + c[2])).clamp(-kmax, kmax);
            out.push(PathSample {
                tau: setup.tau_f * i as f64 / intervals as f64,
                x: a[0],
                y: a[1],
                psi: a[2],
                curvature: kappa,
                bank: self.perf.bank_for_curvature(kappa),
            });
            if i < intervals {
                for _ in 0..sub {
                    a = self.rk4_state_step(&a, &c, h, kmax);
                }
            }
        }
    }
}

/// Largest damped-Newton step in scaled unknowns.
const NEWTON_STEP_LIMIT: f64 = 1.0;
/// The four CSC words as (first turn, second turn) directions, +1 = right (ψ increasing).
const CSC_WORDS: [(f64, f64); 4] = [(1.0, 1.0), (-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0)];

/// Points along a reference path used to fit the guidance law.
const REFERENCE_POINTS: usize = 48;

/// Segment lengths (t, p, q) of the CSC word `word` (turn signs: +1 right, −1 left) from `start`
/// to (0, 0, 0) at radius `r`, from the Dubins synthesis (corrected eqs. 85–90).
fn csc_segments(start: [f64; 3], r: f64, word: (f64, f64)) -> Option<(f64, f64, f64)> {
    use crate::planning::dubins::{Config, Setup, Word};
    let w = match word {
        (a, b) if a > 0.0 && b > 0.0 => Word::Rsr,
        (a, b) if a < 0.0 && b < 0.0 => Word::Lsl,
        (a, _) if a > 0.0 => Word::Rsl,
        _ => Word::Lsr,
    };
    let from = Config {
        x: start[0],
        y: start[1],
        psi: start[2],
    };
    Setup::new_unchecked(from, Config::ORIGIN)
        .segments(w, r)
        .map(|s| (s.t, s.p, s.q))
}

impl MinEnergySolver {
    /// Altitude cost of a CSC word at radius `r`: turns at k(1/r), the straight at k_G.
    fn csc_cost(&self, setup: &Setup, r: f64, word: (f64, f64)) -> Option<(f64, f64, f64, f64)> {
        let (t, p, q) = csc_segments(setup.start, r, word)?;
        let (k_turn, _) = self.table.eval(1.0 / r);
        Some((r * k_turn * (t + q) + self.perf.glide_slope * p, t, p, q))
    }

    /// Least CSC cost at r_min (an upper bound of the Dubins τ_min; enough to hold the altitude
    /// margin fixed during continuation).
    fn tau_min_csc(&self, setup: &Setup) -> Option<f64> {
        CSC_WORDS
            .iter()
            .filter_map(|w| self.csc_cost(setup, setup.length, *w).map(|c| c.0))
            .reduce(f64::min)
    }

    /// Initial guess from the CSC word `word` whose radius (≥ r_min) makes it cost exactly τ_f:
    /// the law's constants are the least-squares fit of −(c1 x + c2 y + c3) to the reference
    /// path's curvature at [`REFERENCE_POINTS`] points evenly spaced along it. Returns the scaled
    /// unknowns and the reference's winding.
    fn reference_guess(&self, setup: &Setup, word: (f64, f64)) -> Option<([f64; 3], i32)> {
        let (r, t, p, q) = self.reference_radius(setup, word)?;
        self.fit_reference(setup, word, r, t, p, q)
    }

    /// The radius r ≥ r_min at which the CSC word `word` costs exactly τ_f, with its segment
    /// lengths (t, p, q) there.
    fn reference_radius(&self, setup: &Setup, word: (f64, f64)) -> Option<(f64, f64, f64, f64)> {
        let r_min = setup.length;
        let tau_f = setup.tau_f;
        let (cost0, ..) = self.csc_cost(setup, r_min, word)?;
        if !(cost0 <= tau_f) {
            return None;
        }
        // Bracket on a geometric grid, then bisect in log r.
        let (mut lo, mut hi) = (r_min, r_min);
        let mut bracketed = false;
        for _ in 0..60 {
            hi = lo * 1.5;
            match self.csc_cost(setup, hi, word) {
                Some((c, ..)) if c >= tau_f => {
                    bracketed = true;
                    break;
                }
                Some(_) => lo = hi,
                None => break,
            }
        }
        if !bracketed {
            return None;
        }
        for _ in 0..40 {
            let mid = libm::sqrt(lo * hi);
            match self.csc_cost(setup, mid, word) {
                Some((c, ..)) if c < tau_f => lo = mid,
                _ => hi = mid,
            }
        }
        let r = lo;
        let (_, t, p, q) = self.csc_cost(setup, r, word)?;
        Some((r, t, p, q))
    }

    /// The law least-squares-fitted to the CSC path (`word`, radius `r`, segments t, p, q).
    fn fit_reference(
        &self,
        setup: &Setup,
        word: (f64, f64),
        r: f64,
        t: f64,
        p: f64,
        q: f64,
    ) -> Option<([f64; 3], i32)> {
        // Walk the reference and accumulate the normal equations of κ_i = −(c1 x + c2 y + c3).
        let total = r * (t + q) + p;
        if !(total > 0.0) {
            return None;
        }
        let [mut x, mut y, mut psi] = setup.start;
        let mut ata = [[0.0; 3]; 3];
        let mut atb = [0.0; 3];
        let ds = total / REFERENCE_POINTS as f64;
        // Segment boundaries in arc length.
        let (b1, b2) = (r * t, r * t + p);
        let mut s = 0.0;
        for _ in 0..REFERENCE_POINTS {
            // Advance by ds through the segments (exact arc and line geometry).
            let mut remaining = ds;
            while remaining > 0.0 {
                let (limit, kappa) = if s < b1 {
                    (b1, word.0 / r)
                } else if s < b2 {
                    (b2, 0.0)
                } else {
                    (total, word.1 / r)
                };
                let step = remaining.min(limit - s).max(0.0);
                let step = if step <= 0.0 { remaining } else { step };
                if kappa == 0.0 {
                    let (sn, cs) = libm::sincos(psi);
                    x += step * cs;
                    y += step * sn;
                } else {
                    let next = psi + kappa * step;
                    let (s0, c0) = libm::sincos(psi);
                    let (s1, c1) = libm::sincos(next);
                    x += (s1 - s0) / kappa;
                    y -= (c1 - c0) / kappa;
                    psi = next;
                }
                s += step;
                remaining -= step;
            }
            let kappa = if s - 0.5 * ds < b1 {
                word.0 / r
            } else if s - 0.5 * ds < b2 {
                0.0
            } else {
                word.1 / r
            };
            let row = [x, y, 1.0];
            for i in 0..3 {
                for j in 0..3 {
                    ata[i][j] += row[i] * row[j];
                }
                atb[i] -= row[i] * kappa;
            }
        }
        let c = solve3(&ata, &atb)?;
        let turned = setup.start[2] + word.0 * t + word.1 * q;
        let m = libm::round(turned / TWO_PI) as i32;
        Some((setup.scaled(&c), m))
    }
}

/// Number of screened candidates: 4 CSC fits and the grid.
const CANDIDATES: usize = 4 + GRID_A12.len() * GRID_A12.len() * GRID_A3.len();

/// Converged solutions compared (least control energy wins) before the multi-start stops.
pub const SOLUTIONS_COMPARED: usize = 2;

/// Candidates refined by Levenberg–Marquardt (best screened first).
pub const SCREENED_STARTS: usize = 8;

const GRID_A12: [f64; 5] = [-0.6, -0.2, 0.0, 0.2, 0.6];
const GRID_A3: [f64; 3] = [-0.3, 0.0, 0.3];

/// The fixed grid of scaled constants (each a curvature × r_min at the offset distance).
fn grid_guesses() -> impl Iterator<Item = [f64; 3]> {
    GRID_A12.into_iter().flat_map(|a1| {
        GRID_A12
            .into_iter()
            .flat_map(move |a2| GRID_A3.into_iter().map(move |a3| [a1, a2, a3]))
    })
}

#[inline]
fn norm3(v: &[f64; 3]) -> f64 {
    libm::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
}

/// Least-squares solution of the 6×3 system `a x ≈ b` by Householder QR; `None` when rank
/// deficient.
fn least_squares_6x3(mut a: [[f64; 3]; 6], mut b: [f64; 6]) -> Option<[f64; 3]> {
    for k in 0..3 {
        let norm = libm::sqrt((k..6).map(|i| a[i][k] * a[i][k]).sum::<f64>());
        if !(norm > 1e-300) {
            return None;
        }
        let alpha = if a[k][k] > 0.0 { -norm } else { norm };
        let mut v = [0.0; 6];
        for i in k..6 {
            v[i] = a[i][k];
        }
        v[k] -= alpha;
        let vv: f64 = (k..6).map(|i| v[i] * v[i]).sum();
        if vv > 0.0 {
            for col in k..3 {
                let dot: f64 = (k..6).map(|i| v[i] * a[i][col]).sum();
                let f = 2.0 * dot / vv;
                for i in k..6 {
                    a[i][col] -= f * v[i];
                }
            }
            let dot: f64 = (k..6).map(|i| v[i] * b[i]).sum();
            let f = 2.0 * dot / vv;
            for i in k..6 {
                b[i] -= f * v[i];
            }
        }
    }
    let mut x = [0.0; 3];
    for k in (0..3).rev() {
        let mut sum = b[k];
        for col in k + 1..3 {
            sum -= a[k][col] * x[col];
        }
        if !(libm::fabs(a[k][k]) > 1e-300) {
            return None;
        }
        x[k] = sum / a[k][k];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Solves the 3×3 system `m x = b` by Cramer's rule; `None` when singular.
fn solve3(m: &[[f64; 3]; 3], b: &[f64; 3]) -> Option<[f64; 3]> {
    let det = |a: &[[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(m);
    if !(d.is_finite() && libm::fabs(d) > 1e-300) {
        return None;
    }
    let mut x = [0.0; 3];
    for (col, xi) in x.iter_mut().enumerate() {
        let mut a = *m;
        for row in 0..3 {
            a[row][col] = b[row];
        }
        *xi = det(&a) / d;
    }
    if x.iter().all(|v| v.is_finite()) {
        Some(x)
    } else {
        None
    }
}

/// Solves `problem` with a fresh solver (convenience; a guidance loop should keep a
/// [`MinEnergySolver`] and pass warm starts).
pub fn solve(
    problem: &MinEnergyProblem,
    samples: usize,
    out: &mut Vec<PathSample>,
) -> Result<MinEnergyPath, MinEnergyFailure> {
    MinEnergySolver::new(problem.perf).solve(problem, None, samples, out)
}

/// Where a replay of sampled curvatures ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplayCheck {
    /// Final (x, y, ψ) of the replay; ψ continuous.
    pub end: (f64, f64, f64),
    /// Distance of the end from the target, metres.
    pub position_error: f64,
    /// |ψ_end| wrapped to (−π, π], radians.
    pub heading_error: f64,
}

impl ReplayCheck {
    /// Whether the replay ends within [`REPLAY_POSITION_TOLERANCE`] and
    /// [`REPLAY_HEADING_TOLERANCE`] of the target (0, 0, 0 mod 2π).
    pub fn reaches_target(&self) -> bool {
        self.position_error <= REPLAY_POSITION_TOLERANCE
            && self.heading_error <= REPLAY_HEADING_TOLERANCE
    }
}

/// Re-integrates the sampled curvature sequence independently of the solver: κ linear in τ
/// between samples, k(κ) from [`Performance::slope_for_curvature`] directly (no table), RK4 with
/// four sub-steps per sample interval. Starts at `start` and runs over the samples' τ.
pub fn replay(
    perf: &Performance,
    start: (f64, f64, f64),
    samples: &[PathSample],
) -> crate::Result<ReplayCheck> {
    replay_with(|kappa| perf.slope_for_curvature(kappa), start, samples)
}

/// [`replay`] with the glide slope k(κ) given by `slope` (the solver passes its table).
fn replay_with(
    slope: impl Fn(f64) -> f64,
    start: (f64, f64, f64),
    samples: &[PathSample],
) -> crate::Result<ReplayCheck> {
    if samples.len() < 2 {
        return Err(invalid(
            "min_energy.samples",
            format!("replay needs at least 2 samples, got {}", samples.len()),
        ));
    }
    for (i, s) in samples.iter().enumerate() {
        if !(s.tau.is_finite() && s.curvature.is_finite()) {
            return Err(invalid(
                "min_energy.samples",
                format!("sample {i} has a non-finite τ or curvature"),
            ));
        }
    }
    let rhs = |psi: f64, kappa: f64| {
        let k = slope(kappa);
        let (sn, cs) = libm::sincos(psi);
        [cs / k, sn / k, kappa / k]
    };
    let (mut x, mut y, mut psi) = start;
    const SUB: usize = 4;
    for w in samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let h = (b.tau - a.tau) / SUB as f64;
        let kappa_at = |f: f64| a.curvature + (b.curvature - a.curvature) * f;
        for j in 0..SUB {
            let f0 = j as f64 / SUB as f64;
            let fm = (j as f64 + 0.5) / SUB as f64;
            let f1 = (j as f64 + 1.0) / SUB as f64;
            let k1 = rhs(psi, kappa_at(f0));
            let k2 = rhs(psi + 0.5 * h * k1[2], kappa_at(fm));
            let k3 = rhs(psi + 0.5 * h * k2[2], kappa_at(fm));
            let k4 = rhs(psi + h * k3[2], kappa_at(f1));
            x += h / 6.0 * (k1[0] + 2.0 * (k2[0] + k3[0]) + k4[0]);
            y += h / 6.0 * (k1[1] + 2.0 * (k2[1] + k3[1]) + k4[1]);
            psi += h / 6.0 * (k1[2] + 2.0 * (k2[2] + k3[2]) + k4[2]);
        }
    }
    Ok(ReplayCheck {
        end: (x, y, psi),
        position_error: libm::hypot(x, y),
        heading_error: libm::fabs(wrap_pi(psi)),
    })
}

/// Fewest segments of the direct transcription.
pub const DIRECT_MIN_SEGMENTS: usize = 48;

/// Most segments of the direct transcription.
pub const DIRECT_MAX_SEGMENTS: usize = 320;

/// Target segment length of the direct transcription as a fraction of r_min (so a segment turns
/// at most about this many radians at full curvature).
const DIRECT_SEGMENT_TURN: f64 = 1.0;

/// SQP iterations allowed for one direct transcription.
const DIRECT_ITERATIONS: usize = 30;

/// Weight of the quadratic penalty on |κ| > κ_max relative to the ∫κ² ds cost.
const DIRECT_PENALTY: f64 = 1.0e3;

/// (S, dS/dd, d²S/dd²) of the chord factor S(d) = sin(d/2)/(d/2), given sin and cos of d/2:
/// an arc of length h turning by d has chord h S(d) along its mean heading.
#[inline]
fn chord_factor(d: f64, sin_half: f64, cos_half: f64) -> (f64, f64, f64) {
    let u = 0.5 * d;
    let u2 = u * u;
    let (s, ds, dds) = if libm::fabs(u) < 1e-2 {
        (
            1.0 - u2 / 6.0 + u2 * u2 / 120.0,
            u * (-1.0 / 3.0 + u2 / 30.0 - u2 * u2 / 840.0),
            -1.0 / 3.0 + u2 / 10.0 - u2 * u2 / 168.0,
        )
    } else {
        let (sn, cs) = (sin_half, cos_half);
        (
            sn / u,
            (u * cs - sn) / u2,
            -sn / u - 2.0 * cs / u2 + 2.0 * sn / (u2 * u),
        )
    };
    (s, 0.5 * ds, 0.25 * dds)
}

/// The chord factor S(d) alone.
#[inline]
fn chord(d: f64) -> f64 {
    let (sn, cs) = libm::sincos(0.5 * d);
    chord_factor(d, sn, cs).0
}

/// sin and cos of half a node heading (each segment's mean heading and half turn follow from
/// its two nodes' by the addition formulas: one `sincos` per node instead of two per segment).
#[inline]
fn half_angle(psi: f64) -> (f64, f64) {
    libm::sincos(0.5 * psi)
}

/// Values, gradients and Lagrangian Hessian of one transcription segment with respect to its
/// (ψ_start, ψ_end, L).
#[derive(Debug, Clone, Copy, Default)]
struct SegmentTerms {
    /// Cost, x chord, y chord, altitude.
    value: [f64; 4],
    /// Gradients of the four values.
    grad: [[f64; 3]; 4],
    /// Hessian of cost + Σ λ_k (x, y, altitude)_k.
    hess: [[f64; 3]; 3],
}

/// Workspace of the direct transcription (buffers reused across solves).
///
/// Unknowns: the headings ψ_1 … ψ_{N−1} at the interior nodes of N segments of equal horizontal
/// length h = L / N and the length L itself (ψ_0 is the start heading, ψ_N = 2π m). Each
/// segment is a circular arc (curvature κ_i = (ψ_i − ψ_{i−1}) / h), so the end point is exact for
/// piecewise-constant curvature. The problem
///
/// ```text
///     min Σ κ_i² h + ρ Σ h (|κ_i| − κ_max)₊²
///     s.t. x_0 + Σ h S(Δψ_i) cos ψ̄_i = 0,  y_0 + Σ h S(Δψ_i) sin ψ̄_i = 0,  Σ h k(κ_i) = τ_f
/// ```
///
/// is solved by SQP with the exact Lagrangian Hessian: tridiagonal in ψ with one dense row and
/// column for L, so each iteration is O(N) (LDLᵀ of the tridiagonal block, Schur complements
/// for L and the three multipliers).
#[derive(Debug, Clone, Default)]
struct Transcription {
    segments: usize,
    psi: Vec<f64>,
    trial: Vec<f64>,
    diag: Vec<f64>,
    off: Vec<f64>,
    arrow: Vec<f64>,
    factor_d: Vec<f64>,
    factor_l: Vec<f64>,
    /// ∇J, ∇x, ∇y, ∇τ over (ψ_1 … ψ_{N−1}, L).
    grads: [Vec<f64>; 4],
    /// H⁻¹ applied to each gradient.
    solved: [Vec<f64>; 4],
    /// H⁻¹ arrow (the L column).
    arrow_solved: Vec<f64>,
    step: Vec<f64>,
}

/// Result of a direct transcription.
#[derive(Debug, Clone, Copy)]
struct DirectResult {
    length: f64,
    /// Altitude the transcribed path loses (τ_f up to the remaining violation).
    tau: f64,
    cost: f64,
    violation: f64,
}

impl Transcription {
    /// Reserves room for the largest transcription ([`DIRECT_MAX_SEGMENTS`]), so that no later
    /// [`Transcription::resize`] allocates.
    fn reserve_max(&mut self) {
        let n = DIRECT_MAX_SEGMENTS + 1;
        for v in [
            &mut self.psi,
            &mut self.trial,
            &mut self.diag,
            &mut self.off,
            &mut self.arrow,
            &mut self.factor_d,
            &mut self.factor_l,
            &mut self.arrow_solved,
            &mut self.step,
        ]
        .into_iter()
        .chain(self.grads.iter_mut())
        .chain(self.solved.iter_mut())
        {
            v.reserve_exact(n.saturating_sub(v.len()));
        }
    }

    fn resize(&mut self, segments: usize) {
        self.segments = segments;
        let n = segments - 1;
        for v in [
            &mut self.diag,
            &mut self.off,
            &mut self.arrow,
            &mut self.factor_d,
            &mut self.factor_l,
            &mut self.arrow_solved,
        ] {
            v.clear();
            v.resize(n, 0.0);
        }
        for v in self.grads.iter_mut().chain(self.solved.iter_mut()) {
            v.clear();
            v.resize(n + 1, 0.0);
        }
        self.step.clear();
        self.step.resize(n + 1, 0.0);
        self.psi.resize(segments + 1, 0.0);
        self.trial.resize(segments + 1, 0.0);
    }

    /// One segment turning by d = b − a over h = L / N.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn segment(
        table: &SlopeTable,
        (a, (sa, ca)): (f64, (f64, f64)),
        (b, (sb, cb)): (f64, (f64, f64)),
        length: f64,
        segments: usize,
        lambda: &[f64; 3],
        derivatives: bool,
    ) -> SegmentTerms {
        let n = segments as f64;
        let h = length / n;
        let d = b - a;
        let kappa = d / h;
        let kmax = table.max_curvature;
        let (sf, dsf, ddsf) = chord_factor(d, sb * ca - cb * sa, cb * ca + sb * sa);
        let (sm, cm) = (sa * cb + ca * sb, ca * cb - sa * sb);
        let (k, dk, ddk) = table.eval2(kappa);
        // Cost d²/h plus the penalty ρ e²/h with e = |d| − h κ_max.
        let e = libm::fabs(d) - h * kmax;
        let sign = if d < 0.0 { -1.0 } else { 1.0 };
        let rho = DIRECT_PENALTY;
        let mut cost = d * d / h;
        if e > 0.0 {
            cost += rho * e * e / h;
        }
        let value = [cost, h * sf * cm, h * sf * sm, h * k];
        let mut out = SegmentTerms {
            value,
            ..SegmentTerms::default()
        };
        if !derivatives {
            return out;
        }
        // Derivatives in (d, m, h).
        let mut g = [[0.0; 3]; 4];
        let mut hs = [[[0.0; 3]; 3]; 4];
        g[0] = [2.0 * d / h, 0.0, -d * d / (h * h)];
        hs[0][0][0] = 2.0 / h;
        hs[0][0][2] = -2.0 * d / (h * h);
        hs[0][2][2] = 2.0 * d * d / (h * h * h);
        if e > 0.0 {
            g[0][0] += 2.0 * rho * e * sign / h;
            g[0][2] += rho * (-2.0 * e * kmax / h - e * e / (h * h));
            hs[0][0][0] += 2.0 * rho / h;
            hs[0][0][2] += -2.0 * rho * sign * (kmax / h + e / (h * h));
            hs[0][2][2] += rho
                * (2.0 * kmax * kmax / h + 4.0 * e * kmax / (h * h) + 2.0 * e * e / (h * h * h));
        }
        g[1] = [h * dsf * cm, -h * sf * sm, sf * cm];
        hs[1][0][0] = h * ddsf * cm;
        hs[1][0][1] = -h * dsf * sm;
        hs[1][1][1] = -h * sf * cm;
        hs[1][0][2] = dsf * cm;
        hs[1][1][2] = -sf * sm;
        g[2] = [h * dsf * sm, h * sf * cm, sf * sm];
        hs[2][0][0] = h * ddsf * sm;
        hs[2][0][1] = h * dsf * cm;
        hs[2][1][1] = -h * sf * sm;
        hs[2][0][2] = dsf * sm;
        hs[2][1][2] = sf * cm;
        g[3] = [dk, 0.0, k - kappa * dk];
        hs[3][0][0] = ddk / h;
        hs[3][0][2] = -kappa * ddk / h;
        hs[3][2][2] = kappa * kappa * ddk / h;
        // Lagrangian Hessian in (d, m, h), symmetrised.
        let weights = [1.0, lambda[0], lambda[1], lambda[2]];
        let mut hl = [[0.0; 3]; 3];
        for (w, hq) in weights.iter().zip(hs.iter()) {
            for p in 0..3 {
                for q in p..3 {
                    hl[p][q] += w * hq[p][q];
                }
            }
        }
        for p in 0..3 {
            for q in 0..p {
                hl[p][q] = hl[q][p];
            }
        }
        // (a, b, L) from (d, m, h): d = b − a, m = (a + b)/2, h = L/N.
        let inv_n = 1.0 / n;
        for (gi, go) in g.iter().zip(out.grad.iter_mut()) {
            *go = [-gi[0] + 0.5 * gi[1], gi[0] + 0.5 * gi[1], gi[2] * inv_n];
        }
        let (dd, dm, mm) = (hl[0][0], hl[0][1], hl[1][1]);
        let (dh, mh, hh) = (hl[0][2], hl[1][2], hl[2][2]);
        let aa = dd - dm + 0.25 * mm;
        let bb = dd + dm + 0.25 * mm;
        let ab = -dd + 0.25 * mm;
        let al = (-dh + 0.5 * mh) * inv_n;
        let bl = (dh + 0.5 * mh) * inv_n;
        let ll = hh * inv_n * inv_n;
        out.hess = [[aa, ab, al], [ab, bb, bl], [al, bl, ll]];
        out
    }

    /// Totals (cost, x, y, τ) of `psi` with length `length` (no derivatives).
    fn totals(&self, table: &SlopeTable, psi: &[f64], length: f64, start: [f64; 3]) -> [f64; 4] {
        let mut t = [0.0, start[0], start[1], 0.0];
        let mut previous = half_angle(psi[0]);
        for i in 1..=self.segments {
            let current = half_angle(psi[i]);
            let s = Self::segment(
                table,
                (psi[i - 1], previous),
                (psi[i], current),
                length,
                self.segments,
                &[0.0; 3],
                false,
            );
            previous = current;
            for q in 0..4 {
                t[q] += s.value[q];
            }
        }
        t
    }

    /// Assembles gradients and the Lagrangian Hessian at the current iterate; returns the totals
    /// and the Hessian's L–L entry.
    fn assemble(
        &mut self,
        table: &SlopeTable,
        length: f64,
        start: [f64; 3],
        lambda: &[f64; 3],
    ) -> ([f64; 4], f64) {
        let nseg = self.segments;
        let n = nseg - 1;
        for v in [&mut self.diag, &mut self.off, &mut self.arrow] {
            v.iter_mut().for_each(|x| *x = 0.0);
        }
        for g in self.grads.iter_mut() {
            g.iter_mut().for_each(|x| *x = 0.0);
        }
        let mut beta = 0.0;
        let mut t = [0.0, start[0], start[1], 0.0];
        let mut previous = half_angle(self.psi[0]);
        for i in 1..=nseg {
            let current = half_angle(self.psi[i]);
            let s = Self::segment(
                table,
                (self.psi[i - 1], previous),
                (self.psi[i], current),
                length,
                nseg,
                lambda,
                true,
            );
            previous = current;
            for q in 0..4 {
                t[q] += s.value[q];
            }
            let ia = if i >= 2 { Some(i - 2) } else { None };
            let ib = if i < nseg { Some(i - 1) } else { None };
            if let Some(a) = ia {
                self.diag[a] += s.hess[0][0];
                self.arrow[a] += s.hess[0][2];
                for q in 0..4 {
                    self.grads[q][a] += s.grad[q][0];
                }
            }
            if let Some(b) = ib {
                self.diag[b] += s.hess[1][1];
                self.arrow[b] += s.hess[1][2];
                for q in 0..4 {
                    self.grads[q][b] += s.grad[q][1];
                }
            }
            if let (Some(a), Some(_)) = (ia, ib) {
                self.off[a] += s.hess[0][1];
            }
            beta += s.hess[2][2];
            for q in 0..4 {
                self.grads[q][n] += s.grad[q][2];
            }
        }
        (t, beta)
    }

    /// LDLᵀ of the tridiagonal block plus `shift` × its scale; false when not positive definite.
    fn factor(&mut self, shift: f64, scale: f64) -> bool {
        let n = self.segments - 1;
        for k in 0..n {
            let dk = self.diag[k] + shift * scale;
            let (l, d) = if k == 0 {
                (0.0, dk)
            } else {
                let l = self.off[k - 1] / self.factor_d[k - 1];
                (l, dk - l * self.off[k - 1])
            };
            if !(d > 1e-12 * scale) {
                return false;
            }
            self.factor_l[k] = l;
            self.factor_d[k] = d;
        }
        true
    }

    /// Solves the tridiagonal block for `rhs` in place (first n entries).
    fn tri_solve(factor_l: &[f64], factor_d: &[f64], x: &mut [f64]) {
        let n = factor_d.len();
        for k in 1..n {
            x[k] -= factor_l[k] * x[k - 1];
        }
        for k in 0..n {
            x[k] /= factor_d[k];
        }
        for k in (0..n.saturating_sub(1)).rev() {
            x[k] -= factor_l[k + 1] * x[k + 1];
        }
    }

    /// Initial headings from the CSC path (`word`, radius r, arcs t, q, straight p) plus
    /// `extra` full turns spread evenly; returns the total length and winding.
    #[allow(clippy::too_many_arguments)]
    fn initialise(
        &mut self,
        start: [f64; 3],
        word: (f64, f64),
        r: f64,
        t: f64,
        p: f64,
        q: f64,
        extra: i32,
    ) -> (f64, i32) {
        let total = r * (t + q) + p;
        let end = start[2] + word.0 * t + word.1 * q;
        let m = libm::round(end / TWO_PI) as i32 + extra;
        let ramp = TWO_PI * m as f64 - end;
        let nseg = self.segments;
        for j in 0..=nseg {
            let s = total * j as f64 / nseg as f64;
            let base = if s < r * t {
                start[2] + word.0 * s / r
            } else if s < r * t + p {
                start[2] + word.0 * t
            } else {
                start[2] + word.0 * t + word.1 * (s - r * t - p) / r
            };
            self.psi[j] = base + ramp * j as f64 / nseg as f64;
        }
        self.psi[0] = start[2];
        self.psi[nseg] = TWO_PI * m as f64;
        (total, m)
    }

    /// Initial headings from a cubic Bézier curve from the start (tangent ψ_0) to the target
    /// (tangent along x) whose equal arms are sized so its length is `length` when it can be,
    /// sampled at equal arc length; plus `extra` full turns spread evenly. Returns the curve's
    /// length and winding.
    fn initialise_smooth(&mut self, start: [f64; 3], length: f64, extra: i32) -> (f64, i32) {
        const FINE: usize = 512;
        let (s0, c0) = libm::sincos(start[2]);
        let point = |arm: f64, u: f64| -> ([f64; 2], [f64; 2]) {
            let p0 = [start[0], start[1]];
            let p1 = [start[0] + arm * c0, start[1] + arm * s0];
            let p2 = [-arm, 0.0];
            let p3 = [0.0, 0.0];
            let v = 1.0 - u;
            let b = [v * v * v, 3.0 * v * v * u, 3.0 * v * u * u, u * u * u];
            let db = [
                -3.0 * v * v,
                3.0 * v * (v - 2.0 * u),
                3.0 * u * (2.0 * v - u),
                3.0 * u * u,
            ];
            let mut pt = [0.0; 2];
            let mut d = [0.0; 2];
            for (k, q) in [p0, p1, p2, p3].iter().enumerate() {
                pt[0] += b[k] * q[0];
                pt[1] += b[k] * q[1];
                d[0] += db[k] * q[0];
                d[1] += db[k] * q[1];
            }
            (pt, d)
        };
        let curve_length = |arm: f64| -> f64 {
            let mut total = 0.0;
            let mut prev = point(arm, 0.0).0;
            for i in 1..=FINE {
                let p = point(arm, i as f64 / FINE as f64).0;
                total += libm::hypot(p[0] - prev[0], p[1] - prev[1]);
                prev = p;
            }
            total
        };
        let distance = libm::hypot(start[0], start[1]);
        let (mut lo, mut hi) = (0.05 * distance.max(1.0), length.max(distance));
        // 18 halvings size the arms to a few parts per million of the length: plenty for a
        // starting path that the SQP reshapes anyway (each halving is a 512-point length sum).
        for _ in 0..18 {
            let mid = 0.5 * (lo + hi);
            if curve_length(mid) < length {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let arm = 0.5 * (lo + hi);
        let total = curve_length(arm);
        let nseg = self.segments;
        // Walk the fine polyline, emitting unwrapped headings at equal arc length.
        let mut psi = start[2];
        let heading = |d: [f64; 2], near: f64| -> f64 {
            let a = libm::atan2(d[1], d[0]);
            a + TWO_PI * libm::round((near - a) / TWO_PI)
        };
        let mut walked = 0.0;
        let mut prev = point(arm, 0.0).0;
        let mut j = 1;
        self.psi[0] = start[2];
        for i in 1..=FINE {
            let u = i as f64 / FINE as f64;
            let (p, d) = point(arm, u);
            let step = libm::hypot(p[0] - prev[0], p[1] - prev[1]);
            if d[0] != 0.0 || d[1] != 0.0 {
                psi = heading(d, psi);
            }
            walked += step;
            prev = p;
            while j < nseg && walked >= total * j as f64 / nseg as f64 {
                self.psi[j] = psi;
                j += 1;
            }
        }
        while j < nseg {
            self.psi[j] = psi;
            j += 1;
        }
        let m = libm::round(psi / TWO_PI) as i32 + extra;
        let end = TWO_PI * m as f64;
        let drift = end - psi;
        for (k, v) in self.psi.iter_mut().enumerate().take(nseg).skip(1) {
            *v += drift * k as f64 / nseg as f64;
        }
        self.psi[nseg] = end;
        (total, m)
    }

    /// SQP from the current headings and `length`.
    fn solve(
        &mut self,
        table: &SlopeTable,
        start: [f64; 3],
        tau_f: f64,
        mut length: f64,
    ) -> Option<DirectResult> {
        let nseg = self.segments;
        let n = nseg - 1;
        let mut lambda = [0.0; 3];
        let mut merit_weight = 0.0f64;
        // The shift that made the last Hessian positive definite: the next factorisation starts
        // a decade below it instead of at zero.
        let mut last_shift = 0.0f64;
        let mut totals = [0.0; 4];
        for _ in 0..DIRECT_ITERATIONS {
            let (t, beta) = self.assemble(table, length, start, &lambda);
            totals = t;
            let c = [t[1], t[2], t[3] - tau_f];
            let h = length / nseg as f64;
            let scale = 4.0 / h;
            // Factor with increasing shift until positive definite (incl. the L Schur term).
            let mut shift = if last_shift >= 1e-3 {
                0.1 * last_shift
            } else {
                0.0
            };
            let mut schur_l = 0.0;
            let mut ok = false;
            for _ in 0..12 {
                if self.factor(shift, scale) {
                    self.arrow_solved.copy_from_slice(&self.arrow);
                    Self::tri_solve(&self.factor_l, &self.factor_d, &mut self.arrow_solved);
                    let beta_shifted = beta + shift * scale / (nseg as f64 * nseg as f64);
                    let uw: f64 = self
                        .arrow
                        .iter()
                        .zip(self.arrow_solved.iter())
                        .map(|(u, w)| u * w)
                        .sum();
                    schur_l = beta_shifted - uw;
                    if schur_l > 1e-14 * scale / (nseg as f64 * nseg as f64) {
                        ok = true;
                        break;
                    }
                }
                shift = if shift == 0.0 { 1e-4 } else { shift * 10.0 };
            }
            if !ok {
                return None;
            }
            last_shift = shift;
            for q in 0..4 {
                let (src, dst) = (&self.grads[q], &mut self.solved[q]);
                dst.copy_from_slice(src);
                Self::tri_solve(&self.factor_l, &self.factor_d, &mut dst[..n]);
                let uv: f64 = self
                    .arrow
                    .iter()
                    .zip(dst[..n].iter())
                    .map(|(u, v)| u * v)
                    .sum();
                let dl = (src[n] - uv) / schur_l;
                for k in 0..n {
                    dst[k] -= self.arrow_solved[k] * dl;
                }
                dst[n] = dl;
            }
            // Multipliers: (A H⁻¹ Aᵀ) λ = c − A H⁻¹ ∇J.
            let dot = |a: &[f64], b: &[f64]| a.iter().zip(b.iter()).map(|(x, y)| x * y).sum();
            let mut s = [[0.0; 3]; 3];
            let mut rhs = [0.0; 3];
            for k in 0..3 {
                for l in 0..3 {
                    s[k][l] = dot(&self.grads[k + 1], &self.solved[l + 1]);
                }
                rhs[k] = c[k] - dot(&self.grads[k + 1], &self.solved[0]);
            }
            let new_lambda = solve3(&s, &rhs)?;
            for k in 0..=n {
                self.step[k] = -(self.solved[0][k]
                    + new_lambda[0] * self.solved[1][k]
                    + new_lambda[1] * self.solved[2][k]
                    + new_lambda[2] * self.solved[3][k]);
            }
            // Step limits: 1 rad of heading, 20 % of the length.
            let max_psi = self.step[..n]
                .iter()
                .fold(0.0f64, |a, v| a.max(libm::fabs(*v)));
            let mut alpha = 1.0f64;
            if max_psi > 1.0 {
                alpha = 1.0 / max_psi;
            }
            if libm::fabs(self.step[n]) * alpha > 0.2 * length {
                alpha = 0.2 * length / libm::fabs(self.step[n]);
            }
            let violation = libm::fabs(c[0]) + libm::fabs(c[1]) + libm::fabs(c[2]);
            if max_psi < 1e-4 && violation < 1e-5 * length.max(1.0) {
                lambda = new_lambda;
                break;
            }
            let lmax = new_lambda.iter().fold(0.0f64, |a, v| a.max(libm::fabs(*v)));
            merit_weight = merit_weight.max(1.5 * lmax + 1e-9);
            let merit0 = t[0] + merit_weight * violation;
            let slope = dot(&self.grads[0], &self.step) - merit_weight * violation;
            let mut accepted = false;
            for _ in 0..20 {
                self.trial.copy_from_slice(&self.psi);
                for k in 0..n {
                    self.trial[k + 1] += alpha * self.step[k];
                }
                let trial_length = length + alpha * self.step[n];
                if trial_length > 0.0 {
                    let tt = self.totals(table, &self.trial, trial_length, start);
                    let v = libm::fabs(tt[1]) + libm::fabs(tt[2]) + libm::fabs(tt[3] - tau_f);
                    let merit = tt[0] + merit_weight * v;
                    if merit.is_finite() && merit <= merit0 + 1e-4 * alpha * slope.min(0.0) {
                        core::mem::swap(&mut self.psi, &mut self.trial);
                        length = trial_length;
                        accepted = true;
                        break;
                    }
                }
                alpha *= 0.5;
            }
            if !accepted {
                break;
            }
            lambda = new_lambda;
        }
        let _ = lambda;
        let violation =
            libm::fabs(totals[1]) + libm::fabs(totals[2]) + libm::fabs(totals[3] - tau_f);
        Some(DirectResult {
            length,
            tau: totals[3],
            cost: totals[0],
            violation,
        })
    }

    /// States (x, y, ψ) of the transcribed path at the start of each multiple-shooting interval
    /// (altitude lost `tau_of(j)`, ascending), linear between the transcription's nodes.
    /// Farthest point from the target of the current headings' path of total `length` (the
    /// chord of each constant-curvature segment; no τ bookkeeping).
    fn farthest(&self, start: [f64; 3], length: f64) -> f64 {
        let h = length / self.segments as f64;
        let (mut x, mut y) = (start[0], start[1]);
        let mut far = libm::hypot(x, y);
        for i in 1..=self.segments {
            let (a, b) = (self.psi[i - 1], self.psi[i]);
            let sf = chord(b - a);
            let (sn, cs) = libm::sincos(0.5 * (a + b));
            x += h * sf * cs;
            y += h * sf * sn;
            far = far.max(libm::hypot(x, y));
        }
        far
    }

    fn states_at(
        &self,
        table: &SlopeTable,
        start: [f64; 3],
        length: f64,
        tau_of: impl Fn(usize) -> f64,
        out: &mut [[f64; 3]],
    ) {
        let nseg = self.segments;
        let h = length / nseg as f64;
        let mut node = [start[0], start[1], self.psi[0]];
        let mut tau = 0.0;
        let mut i = 1;
        let mut next = node;
        let mut next_tau = 0.0;
        let advance =
            |node: &mut [f64; 3], tau: &mut f64, next: &mut [f64; 3], nt: &mut f64, i: usize| {
                *node = *next;
                *tau = *nt;
                let (a, b) = (self.psi[i - 1], self.psi[i]);
                let d = b - a;
                let sf = chord(d);
                let (sn, cs) = libm::sincos(0.5 * (a + b));
                let (k, _, _) = table.eval2(d / h);
                *next = [node[0] + h * sf * cs, node[1] + h * sf * sn, b];
                *nt = *tau + h * k;
            };
        advance(&mut node, &mut tau, &mut next, &mut next_tau, i);
        for (j, o) in out.iter_mut().enumerate() {
            let target = tau_of(j);
            while next_tau < target && i < nseg {
                i += 1;
                advance(&mut node, &mut tau, &mut next, &mut next_tau, i);
            }
            let f = if next_tau > tau {
                ((target - tau) / (next_tau - tau)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            for r in 0..3 {
                o[r] = node[r] + f * (next[r] - node[r]);
            }
        }
        out[0] = start;
    }

    /// Least-squares fit of κ = −(c1 x + c2 y + c3) on the unsaturated segments (positions at
    /// arc midpoints); returns the coefficients.
    fn fit(
        &self,
        start: [f64; 3],
        length: f64,
        kmax: f64,
        position_scale: f64,
    ) -> Option<[f64; 3]> {
        let nseg = self.segments;
        let h = length / nseg as f64;
        let (mut x, mut y) = (start[0], start[1]);
        let mut ata = [[0.0; 3]; 3];
        let mut atb = [0.0; 3];
        let mut used = 0;
        for i in 1..=nseg {
            let (a, b) = (self.psi[i - 1], self.psi[i]);
            let d = b - a;
            let kappa = d / h;
            if libm::fabs(kappa) < 0.97 * kmax {
                let sf = chord(0.5 * d);
                let (sn, cs) = libm::sincos(a + 0.25 * d);
                let (xm, ym) = (x + 0.5 * h * sf * cs, y + 0.5 * h * sf * sn);
                let row = [xm / position_scale, ym / position_scale, 1.0];
                for p in 0..3 {
                    for q in 0..3 {
                        ata[p][q] += row[p] * row[q];
                    }
                    atb[p] -= row[p] * kappa;
                }
                used += 1;
            }
            let sf = chord(d);
            let (sn, cs) = libm::sincos(0.5 * (a + b));
            x += h * sf * cs;
            y += h * sf * sn;
        }
        if used < 6 {
            return None;
        }
        let c = solve3(&ata, &atb)?;
        Some([c[0] / position_scale, c[1] / position_scale, c[2]])
    }
}

/// A CSC reference path costing exactly τ_f: (word's turn signs, radius, first turn, straight,
/// last turn, winding).
type CscReference = ((f64, f64), f64, f64, f64, f64, i32);

/// A candidate is skipped once one has converged if its transcribed cost exceeds this factor
/// times the converged path's ∫κ² ds.
const PRUNE_FACTOR: f64 = 1.3;

/// Most multiple-shooting intervals.
const SHOOTING_INTERVALS_MAX: usize = 48;

/// Horizontal path length of one multiple-shooting interval, in minimum turn radii.
const SHOOTING_INTERVAL_RADII: f64 = 6.0;

/// Newton iterations of the multiple-shooting stage.
const SHOOTING_ITERATIONS: usize = 15;

/// Step halvings of the multiple-shooting line search (each is a full shot with sensitivities;
/// a direction that needs more is not worth following).
const SHOOTING_LINE_SEARCH: usize = 6;

/// Multiple-shooting residual norm (scaled metres) at which the single-shooting polish takes over.
const SHOOTING_TOLERANCE: f64 = 1e-7;

/// Per-interval end state, state transition Φ and coefficient sensitivity G (columns in scaled
/// unknowns) of the multiple-shooting stage.
type IntervalEnds = (
    [[f64; 3]; SHOOTING_INTERVALS_MAX],
    [[[f64; 3]; 3]; SHOOTING_INTERVALS_MAX],
    [[[f64; 3]; 3]; SHOOTING_INTERVALS_MAX],
);

impl MinEnergySolver {
    /// Right-hand side with sensitivities to the interval's initial state (columns 0–2) and to
    /// the coefficients (columns 3–5); layout: x, y, ψ, then ∂x/∂·, ∂y/∂·, ∂ψ/∂· (6 each).
    #[inline]
    fn derivative6(&self, a: &[f64; 21], c: &[f64; 3], max_curvature: f64) -> [f64; 21] {
        let (x, y) = (a[0], a[1]);
        let LawPoint {
            inside,
            kappa,
            g,
            dg,
            dh,
            sn,
            cs,
        } = self.law_point(x, y, a[2], c, max_curvature);
        let mut d = [0.0; 21];
        d[0] = cs * g;
        d[1] = sn * g;
        d[2] = kappa * g;
        let e = [0.0, 0.0, 0.0, x, y, 1.0];
        for j in 0..6 {
            let w = if inside {
                -(c[0] * a[3 + j] + c[1] * a[9 + j] + e[j])
            } else {
                0.0
            };
            let s_psi = a[15 + j];
            d[3 + j] = -sn * g * s_psi + cs * dg * w;
            d[9 + j] = cs * g * s_psi + sn * dg * w;
            d[15 + j] = dh * w;
        }
        d
    }

    /// RK4 over steps [from, to) of the solve grid from `state`: end state, Φ, and G in scaled
    /// unknowns.
    fn integrate_interval(
        &self,
        setup: &Setup,
        state: [f64; 3],
        c: &[f64; 3],
        steps: usize,
    ) -> ([f64; 3], [[f64; 3]; 3], [[f64; 3]; 3]) {
        let mut a = [0.0; 21];
        a[..3].copy_from_slice(&state);
        a[3] = 1.0;
        a[9 + 1] = 1.0;
        a[15 + 2] = 1.0;
        let h = setup.tau_f / setup.steps as f64;
        let kmax = setup.max_curvature;
        for _ in 0..steps {
            let k1 = self.derivative6(&a, c, kmax);
            let mut t = [0.0; 21];
            for i in 0..21 {
                t[i] = a[i] + 0.5 * h * k1[i];
            }
            let k2 = self.derivative6(&t, c, kmax);
            for i in 0..21 {
                t[i] = a[i] + 0.5 * h * k2[i];
            }
            let k3 = self.derivative6(&t, c, kmax);
            for i in 0..21 {
                t[i] = a[i] + h * k3[i];
            }
            let k4 = self.derivative6(&t, c, kmax);
            for i in 0..21 {
                a[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
            }
        }
        let s12 = 1.0 / (setup.length * setup.position);
        let col = [s12, s12, 1.0 / setup.length];
        let mut phi = [[0.0; 3]; 3];
        let mut g = [[0.0; 3]; 3];
        for r in 0..3 {
            for j in 0..3 {
                phi[r][j] = a[3 + 6 * r + j];
                g[r][j] = a[3 + 6 * r + 3 + j] * col[j];
            }
        }
        ([a[0], a[1], a[2]], phi, g)
    }

    /// RK4 step index at which interval `j` of `count` starts.
    #[inline]
    fn interval_start(setup: &Setup, j: usize, count: usize) -> usize {
        j * setup.steps / count
    }

    /// Evaluates every interval from its node; returns the scaled residual norm (defects and end
    /// condition).
    fn shoot_all(
        &self,
        setup: &Setup,
        a: &[f64; 3],
        m: i32,
        nodes: &[[f64; 3]],
        ends: &mut IntervalEnds,
    ) -> f64 {
        let count = nodes.len();
        let c = setup.coefficients(a);
        let mut sum = 0.0;
        for j in 0..count {
            let steps =
                Self::interval_start(setup, j + 1, count) - Self::interval_start(setup, j, count);
            let (f, phi, g) = self.integrate_interval(setup, nodes[j], &c, steps);
            ends.0[j] = f;
            ends.1[j] = phi;
            ends.2[j] = g;
            let target = if j + 1 < count {
                nodes[j + 1]
            } else {
                [0.0, 0.0, TWO_PI * m as f64]
            };
            let dx = f[0] - target[0];
            let dy = f[1] - target[1];
            let dpsi = setup.length * (f[2] - target[2]);
            sum += dx * dx + dy * dy + dpsi * dpsi;
        }
        let norm = libm::sqrt(sum);
        if norm.is_finite() {
            norm
        } else {
            f64::INFINITY
        }
    }

    /// Lifted Newton on the multiple-shooting formulation: the law's constants `a0` (scaled) are
    /// shared by all intervals, the interval start states `nodes` (nodes[0] = the start, fixed)
    /// are unknowns too, and the condensed step is one 3×3 solve. Returns the scaled constants
    /// when the defects and the end condition vanish.
    fn multiple_shooting(
        &self,
        setup: &Setup,
        a0: [f64; 3],
        m: i32,
        nodes: &mut [[f64; 3]],
        dense: &mut Vec<f64>,
    ) -> (Option<[f64; 3]>, usize) {
        let count = nodes.len();
        let mut ends: IntervalEnds = (
            [[0.0; 3]; SHOOTING_INTERVALS_MAX],
            [[[0.0; 3]; 3]; SHOOTING_INTERVALS_MAX],
            [[[0.0; 3]; 3]; SHOOTING_INTERVALS_MAX],
        );
        let mut trial_ends = ends;
        let mut a = a0;
        let mut norm = self.shoot_all(setup, &a, m, nodes, &mut ends);
        let mut node_step = [[0.0; 3]; SHOOTING_INTERVALS_MAX];
        let mut trial_nodes = [[0.0; 3]; SHOOTING_INTERVALS_MAX];
        for iteration in 0..SHOOTING_ITERATIONS {
            if norm < SHOOTING_TOLERANCE {
                return (Some(a), iteration);
            }
            let mut accepted = false;
            // The condensed step is cheap but cancels catastrophically when the law is very
            // unstable (products of Φ grow to 1e12 on long paths); the pivoted dense solve of the
            // whole lifted system is the fallback.
            for method in 0..2 {
                let delta = if method == 0 {
                    Self::condensed_step(setup, m, nodes, &ends, &mut node_step)
                } else {
                    Self::dense_step(setup, m, nodes, &ends, &mut node_step, dense)
                };
                let Some(delta) = delta else {
                    continue;
                };
                let mut scale = 1.0;
                let dn = norm3(&delta);
                if dn > 2.0 * NEWTON_STEP_LIMIT {
                    scale = 2.0 * NEWTON_STEP_LIMIT / dn;
                }
                for _ in 0..SHOOTING_LINE_SEARCH {
                    let ta = [
                        a[0] + scale * delta[0],
                        a[1] + scale * delta[1],
                        a[2] + scale * delta[2],
                    ];
                    trial_nodes[0] = nodes[0];
                    for i in 1..count {
                        for r in 0..3 {
                            trial_nodes[i][r] = nodes[i][r] + scale * node_step[i][r];
                        }
                    }
                    let tn = self.shoot_all(setup, &ta, m, &trial_nodes[..count], &mut trial_ends);
                    if tn < norm {
                        a = ta;
                        nodes.copy_from_slice(&trial_nodes[..count]);
                        core::mem::swap(&mut ends, &mut trial_ends);
                        norm = tn;
                        accepted = true;
                        break;
                    }
                    scale *= 0.5;
                }
                if accepted {
                    break;
                }
            }
            if !accepted {
                return (None, iteration + 1);
            }
        }
        (
            (norm < SHOOTING_TOLERANCE).then_some(a),
            SHOOTING_ITERATIONS,
        )
    }

    /// Condensed lifted-Newton step: δs_{j+1} = d_j + Φ_j δs_j + G_j δa with δs_0 = 0, i.e.
    /// δs_j = α_j + B_j δa, and the end condition solved for δa (3×3). Writes δs_j into
    /// `node_step`; returns δa.
    fn condensed_step(
        setup: &Setup,
        m: i32,
        nodes: &[[f64; 3]],
        ends: &IntervalEnds,
        node_step: &mut [[f64; 3]; SHOOTING_INTERVALS_MAX],
    ) -> Option<[f64; 3]> {
        let count = nodes.len();
        let mut alpha = [[0.0; 3]; SHOOTING_INTERVALS_MAX];
        let mut beta = [[[0.0; 3]; 3]; SHOOTING_INTERVALS_MAX];
        for j in 0..count {
            let (f, phi, g) = (ends.0[j], ends.1[j], ends.2[j]);
            let target = if j + 1 < count {
                nodes[j + 1]
            } else {
                [0.0, 0.0, TWO_PI * m as f64]
            };
            let mut na = [0.0; 3];
            let mut nb = [[0.0; 3]; 3];
            for r in 0..3 {
                na[r] = f[r] - target[r];
                for k in 0..3 {
                    na[r] += phi[r][k] * alpha[j][k];
                }
                for q in 0..3 {
                    nb[r][q] = g[r][q];
                    for k in 0..3 {
                        nb[r][q] += phi[r][k] * beta[j][k][q];
                    }
                }
            }
            if j + 1 < count {
                alpha[j + 1] = na;
                beta[j + 1] = nb;
            } else {
                // End condition: na + nb δa = 0 (heading row scaled like the residual).
                for q in 0..3 {
                    nb[2][q] *= setup.length;
                }
                na[2] *= setup.length;
                let delta = solve3(&nb, &[-na[0], -na[1], -na[2]])?;
                node_step[0] = [0.0; 3];
                for i in 1..count {
                    for r in 0..3 {
                        let mut ds = alpha[i][r];
                        for q in 0..3 {
                            ds += beta[i][r][q] * delta[q];
                        }
                        node_step[i][r] = ds;
                    }
                }
                return Some(delta);
            }
        }
        None
    }

    /// The same Newton step from the whole lifted system (unknowns δs_1 … δs_{M−1}, δa; 3M
    /// equations), solved by Gaussian elimination with partial pivoting in `dense` (reused).
    fn dense_step(
        setup: &Setup,
        m: i32,
        nodes: &[[f64; 3]],
        ends: &IntervalEnds,
        node_step: &mut [[f64; 3]; SHOOTING_INTERVALS_MAX],
        dense: &mut Vec<f64>,
    ) -> Option<[f64; 3]> {
        let count = nodes.len();
        let n = 3 * count;
        let width = n + 1;
        dense.clear();
        dense.resize(n * width, 0.0);
        let row_scale = [1.0, 1.0, setup.length];
        let a_col = 3 * (count - 1);
        for j in 0..count {
            let (f, phi, g) = (ends.0[j], ends.1[j], ends.2[j]);
            let target = if j + 1 < count {
                nodes[j + 1]
            } else {
                [0.0, 0.0, TWO_PI * m as f64]
            };
            for r in 0..3 {
                let row = &mut dense[(3 * j + r) * width..(3 * j + r + 1) * width];
                let w = row_scale[r];
                if j >= 1 {
                    for k in 0..3 {
                        row[3 * (j - 1) + k] = phi[r][k] * w;
                    }
                }
                if j + 1 < count {
                    row[3 * j + r] = -w;
                }
                for q in 0..3 {
                    row[a_col + q] = g[r][q] * w;
                }
                row[n] = -(f[r] - target[r]) * w;
            }
        }
        // Forward elimination with partial pivoting.
        for col in 0..n {
            let mut pivot = col;
            let mut best = libm::fabs(dense[col * width + col]);
            for r in col + 1..n {
                let v = libm::fabs(dense[r * width + col]);
                if v > best {
                    best = v;
                    pivot = r;
                }
            }
            if !(best > 1e-300) {
                return None;
            }
            if pivot != col {
                for k in col..width {
                    dense.swap(col * width + k, pivot * width + k);
                }
            }
            let p = dense[col * width + col];
            for r in col + 1..n {
                let factor = dense[r * width + col] / p;
                if factor != 0.0 {
                    for k in col..width {
                        dense[r * width + k] -= factor * dense[col * width + k];
                    }
                }
            }
        }
        for col in (0..n).rev() {
            let mut sum = dense[col * width + n];
            for k in col + 1..n {
                sum -= dense[col * width + k] * dense[k * width + n];
            }
            dense[col * width + n] = sum / dense[col * width + col];
        }
        let x = |i: usize| dense[i * width + n];
        if !(0..n).all(|i| x(i).is_finite()) {
            return None;
        }
        node_step[0] = [0.0; 3];
        for i in 1..count {
            for r in 0..3 {
                node_step[i][r] = x(3 * (i - 1) + r);
            }
        }
        Some([x(a_col), x(a_col + 1), x(a_col + 2)])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::canopy::Preset;

    #[test]
    fn slope_table_matches_newton_inversion() {
        for p in Preset::ALL {
            let c = p.canopy();
            let perf = c.performance(1.0);
            let t = SlopeTable::new(&perf);
            for i in 0..=1000 {
                let kappa = perf.max_curvature()
                    * (i as f64 / 1000.0)
                    * if i % 2 == 0 { 1.0 } else { -1.0 };
                let exact = perf.slope_for_curvature(kappa);
                let (k, _) = t.eval(kappa);
                assert!(
                    (k / exact - 1.0).abs() < 1e-9,
                    "{p:?} κ {kappa}: {k} vs {exact}"
                );
            }
            // Derivative against a central difference of the exact k.
            let kappa = 0.6 * perf.max_curvature();
            let h = 1e-7 * perf.max_curvature();
            let fd = (perf.slope_for_curvature(kappa + h) - perf.slope_for_curvature(kappa - h))
                / (2.0 * h);
            let (_, dk) = t.eval(kappa);
            assert!((dk - fd).abs() < 1e-5 * fd.abs().max(1e-9), "{dk} vs {fd}");
        }
    }

    #[test]
    fn variational_jacobian_matches_finite_differences() {
        let perf = Preset::Parafoil1.canopy().performance(1.225);
        let problem = MinEnergyProblem {
            start: (-300.0, 200.0, 1.0),
            tau_f: 500.0,
            perf,
        };
        let mut solver = MinEnergySolver::new(perf);
        let setup = solver.prepare(&problem, 2).unwrap();
        let a = [0.1, 0.3, -0.2];
        let e = solver.integrate(&setup, &setup.coefficients(&a), setup.steps);
        let j = MinEnergySolver::jacobian(&setup, &e);
        for col in 0..3 {
            let h = 1e-6;
            let mut ap = a;
            ap[col] += h;
            let mut am = a;
            am[col] -= h;
            let ep = solver.integrate(&setup, &setup.coefficients(&ap), setup.steps);
            let em = solver.integrate(&setup, &setup.coefficients(&am), setup.steps);
            let rp = MinEnergySolver::residual(&setup, &ep, 0);
            let rm = MinEnergySolver::residual(&setup, &em, 0);
            for row in 0..3 {
                let fd = (rp[row] - rm[row]) / (2.0 * h);
                assert!(
                    (j[row][col] - fd).abs() < 1e-4 * (1.0 + fd.abs()),
                    "J[{row}][{col}] {} vs {fd}",
                    j[row][col]
                );
            }
        }
    }

    /// The transcription's assembled gradients and Lagrangian Hessian against central
    /// differences of its totals.
    #[test]
    fn transcription_derivatives_match_finite_differences() {
        let perf = Preset::Parafoil1.canopy().performance(1.225);
        let table = SlopeTable::new(&perf);
        let mut t = Transcription::default();
        let nseg = 12;
        t.resize(nseg);
        for (j, v) in t.psi.iter_mut().enumerate() {
            // Some segments above κ_max so the penalty is exercised too.
            *v = 0.3 + 0.9 * libm::sin(0.7 * j as f64) + 0.05 * (j * j) as f64;
        }
        let start = [-300.0, 150.0, t.psi[0]];
        let length = 240.0;
        for lambda in [
            [0.0, 0.0, 0.0],
            [0.002, 0.0, 0.0],
            [0.0, -0.001, 0.0],
            [0.0, 0.0, 0.003],
        ] {
            let (totals, beta) = t.assemble(&table, length, start, &lambda);
            let lagrangian = |t: &Transcription, psi: &[f64], len: f64| {
                let v = t.totals(&table, psi, len, start);
                v[0] + lambda[0] * v[1] + lambda[1] * v[2] + lambda[2] * v[3]
            };
            let base = t.psi.clone();
            let n = nseg - 1;
            let h = 1e-6;
            for k in 0..=n {
                let shifted = |delta: f64| {
                    let mut psi = base.clone();
                    let mut len = length;
                    if k < n {
                        psi[k + 1] += delta;
                    } else {
                        len += delta;
                    }
                    (psi, len)
                };
                let (pp, lp) = shifted(h);
                let (pm, lm) = shifted(-h);
                let vp = t.totals(&table, &pp, lp, start);
                let vm = t.totals(&table, &pm, lm, start);
                for q in 0..4 {
                    let fd = (vp[q] - vm[q]) / (2.0 * h);
                    let g = t.grads[q][k];
                    assert!(
                        (g - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                        "∇{q}[{k}] {g} vs {fd}"
                    );
                }
                // Second differences of the Lagrangian (a larger step: rounding): diagonal (and
                // L–L) entries.
                let h2 = 1e-4;
                let (pp, lp) = shifted(h2);
                let (pm, lm) = shifted(-h2);
                let d2 = (lagrangian(&t, &pp, lp) - 2.0 * lagrangian(&t, &base, length)
                    + lagrangian(&t, &pm, lm))
                    / (h2 * h2);
                let exact = if k < n { t.diag[k] } else { beta };
                assert!(
                    (exact - d2).abs() < 2e-3 * (1.0 + d2.abs()),
                    "λ {lambda:?}: H[{k}][{k}] {exact} vs {d2}"
                );
            }
            assert!(totals[0] > 0.0);
        }
    }

    /// The condensed and the dense multiple-shooting steps solve the same linear system.
    #[test]
    fn condensed_and_dense_shooting_steps_agree() {
        let perf = Preset::Parafoil1.canopy().performance(1.225);
        let problem = MinEnergyProblem {
            start: (-400.0, 250.0, 1.0),
            tau_f: 450.0,
            perf,
        };
        let mut solver = MinEnergySolver::new(perf);
        let setup = solver.prepare(&problem, 2).unwrap();
        let a = [0.1, 0.3, -0.2];
        let count = 5;
        let mut nodes = [[0.0; 3]; 5];
        // Nodes near (not on) the trajectory so the defects are non-zero.
        let c = setup.coefficients(&a);
        let mut state = setup.start;
        for j in 0..count {
            nodes[j] = [
                state[0] + 3.0 * j as f64,
                state[1] - 2.0 * j as f64,
                state[2] + 0.01,
            ];
            let steps = MinEnergySolver::interval_start(&setup, j + 1, count)
                - MinEnergySolver::interval_start(&setup, j, count);
            state = solver.integrate_interval(&setup, state, &c, steps).0;
        }
        nodes[0] = setup.start;
        let mut ends: IntervalEnds = (
            [[0.0; 3]; SHOOTING_INTERVALS_MAX],
            [[[0.0; 3]; 3]; SHOOTING_INTERVALS_MAX],
            [[[0.0; 3]; 3]; SHOOTING_INTERVALS_MAX],
        );
        let norm = solver.shoot_all(&setup, &a, 0, &nodes, &mut ends);
        assert!(norm > 1.0);
        let mut step_c = [[0.0; 3]; SHOOTING_INTERVALS_MAX];
        let mut step_d = [[0.0; 3]; SHOOTING_INTERVALS_MAX];
        let mut dense = Vec::new();
        let dc = MinEnergySolver::condensed_step(&setup, 0, &nodes, &ends, &mut step_c).unwrap();
        let dd =
            MinEnergySolver::dense_step(&setup, 0, &nodes, &ends, &mut step_d, &mut dense).unwrap();
        for q in 0..3 {
            assert!(
                (dc[q] - dd[q]).abs() < 1e-8 * (1.0 + dc[q].abs()),
                "{dc:?} {dd:?}"
            );
        }
        for j in 0..count {
            for r in 0..3 {
                let (x, y) = (step_c[j][r], step_d[j][r]);
                assert!(
                    (x - y).abs() < 1e-6 * (1.0 + x.abs()),
                    "node {j}: {x} vs {y}"
                );
            }
        }
    }
}
