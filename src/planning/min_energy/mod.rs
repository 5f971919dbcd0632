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
//! One file per stage: `integration.rs` (table, RK4, Jacobian), `transcription.rs` (stage 1),
//! `shooting.rs` (stage 2), `polish.rs` (stage 3), `candidates.rs` (initial paths, the choice
//! among windings, fallbacks), `settings.rs` (every tunable), `status.rs`, `replay.rs`.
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

mod candidates;
mod integration;
mod linalg;
mod polish;
mod problem;
mod replay;
mod settings;
mod shooting;
mod status;
#[cfg(test)]
mod tests;
mod transcription;

pub use problem::{Coefficients, MinEnergyPath, MinEnergyProblem};
pub use replay::{replay, ReplayCheck};
pub use settings::{
    Preference, DIRECT_MAX_SEGMENTS, DIRECT_MIN_SEGMENTS, MAX_ITERATIONS_PER_START, MAX_STEPS,
    MIN_STEPS, REPLAY_HEADING_TOLERANCE, REPLAY_MAX_SUBSTEPS, REPLAY_POSITION_TOLERANCE,
    REPLAY_SUBSTEP_TURN, RESIDUAL_TOLERANCE, SCREENED_STARTS, SLOPE_TABLE_NODES,
    SOLUTIONS_COMPARED, STALLED_TOLERANCE, STEP_TURN_FRACTION, WARM_START_ITERATIONS,
};
pub use status::MinEnergyFailure;

use crate::model::canopy::Performance;
use integration::SlopeTable;
use polish::Attempt;
use problem::{raw_steps, Setup};
use replay::replay_with;
use settings::SHOOTING_INTERVALS_MAX;
use transcription::Transcription;

/// One sample of a planned path: the reference point the tracking controller follows
/// ([`crate::planning::reference::ReferencePoint`]; ψ is continuous and ends at 2π · winding).
pub use crate::planning::reference::ReferencePoint as PathSample;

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
    pub(crate) fn reserve_for_flight(&mut self) {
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

    /// Validates, refreshes the table if `problem.perf` changed, and sets the grid:
    /// [`MinEnergySolver::steps_for`] steps, whatever the sample count (the samples are read off
    /// the solved steps, see [`MinEnergySolver::sample`]). Rounding the steps up to a multiple of
    /// the sample intervals, as this once did, made a 400-sample reference of a P1 path needing
    /// 131 steps integrate 399 in every Levenberg–Marquardt iteration.
    fn prepare(&mut self, problem: &MinEnergyProblem) -> Result<Setup, MinEnergyFailure> {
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
            steps: Self::steps_for(problem),
            length,
            position: libm::hypot(x, y).max(length),
            max_curvature: problem.perf.max_curvature(),
        })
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
        let setup = self.prepare(problem)?;
        let mut total_iterations = 0;
        let mut best_failure: Option<(f64, [f64; 3], i32)> = None;
        let note_failure = |att: &Attempt, m: i32, best: &mut Option<(f64, [f64; 3], i32)>| {
            if best.is_none_or(|(r, _, _)| att.residual < r) {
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
            if let Some((att, m, s, iterations)) = self.distance_continuation(problem) {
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

    /// Writes `samples` evenly spaced samples (τ = 0 … τ_f) of the solved path: the solver's own
    /// RK4 steps (the same grid and arithmetic as the solve, so the last sample is the solved end
    /// point), with the RK4 dense output between steps (cubic Hermite interpolation of the states
    /// and rates at the step ends, fourth order like the steps themselves).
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
        let steps = setup.steps;
        let h = setup.tau_f / steps as f64;
        let kmax = setup.max_curvature;
        // The step `step` … `step` + 1 that holds the next sample: its end states and rates.
        let mut step = 0;
        let mut a = setup.start;
        let mut rate_a = self.state_rate(&a, &c, kmax);
        let mut b = self.rk4_state_step(&a, &c, h, kmax);
        let mut rate_b = self.state_rate(&b, &c, kmax);
        let mut bank = f64::NAN;
        for i in 0..samples {
            // Sample i sits i·steps/intervals steps along: `whole` steps and a fraction θ.
            let whole = i * steps / intervals;
            let fraction = i * steps % intervals;
            while step < whole {
                step += 1;
                a = b;
                rate_a = rate_b;
                if step < steps {
                    b = self.rk4_state_step(&a, &c, h, kmax);
                    rate_b = self.state_rate(&b, &c, kmax);
                }
            }
            let p = if fraction == 0 {
                a
            } else {
                hermite(
                    &a,
                    &rate_a,
                    &b,
                    &rate_b,
                    h,
                    fraction as f64 / intervals as f64,
                )
            };
            let kappa = (-(c[0] * p[0] + c[1] * p[1] + c[2])).clamp(-kmax, kmax);
            bank = self.perf.bank_for_curvature_from(kappa, bank);
            out.push(PathSample {
                tau: setup.tau_f * i as f64 / intervals as f64,
                x: p[0],
                y: p[1],
                psi: p[2],
                curvature: kappa,
                bank,
            });
        }
    }
}

/// Cubic Hermite interpolation a fraction `theta` into a step of length `h` from state `a` (rate
/// `rate_a`) to state `b` (rate `rate_b`).
fn hermite(
    a: &[f64; 3],
    rate_a: &[f64; 3],
    b: &[f64; 3],
    rate_b: &[f64; 3],
    h: f64,
    theta: f64,
) -> [f64; 3] {
    let t2 = theta * theta;
    let t3 = t2 * theta;
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = t3 - 2.0 * t2 + theta;
    let h01 = 3.0 * t2 - 2.0 * t3;
    let h11 = t3 - t2;
    let mut p = [0.0; 3];
    for k in 0..3 {
        p[k] = h00 * a[k] + h10 * h * rate_a[k] + h01 * b[k] + h11 * h * rate_b[k];
    }
    p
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
