//! Stage 3, the single-shooting polish: damped Newton with a Levenberg–Marquardt fallback (QR on
//! [J; √λ D]) on the full RK4 grid, so the returned constants are those of the integrated law;
//! and [`MinEnergySolver::refine`] from a given guess.

use super::integration::EndPoint;
use super::linalg::{least_squares_6x3, norm3, solve3};
use super::problem::{Coefficients, MinEnergyPath, MinEnergyProblem, Setup};
use super::settings::{
    MAX_ITERATIONS_PER_START, NEWTON_STEP_LIMIT, RESIDUAL_TOLERANCE, STALLED_TOLERANCE,
};
use super::status::MinEnergyFailure;
use super::{MinEnergySolver, PathSample};
use crate::error::invalid;

/// Outcome of one Levenberg–Marquardt run.
#[derive(Debug, Clone, Copy)]
pub(super) struct Attempt {
    pub(super) scaled: [f64; 3],
    pub(super) residual: f64,
    pub(super) energy: f64,
    pub(super) iterations: usize,
    pub(super) converged: bool,
}

impl MinEnergySolver {
    /// Damped Newton / Levenberg–Marquardt from scaled unknowns `a0` towards winding `m`.
    pub(super) fn levenberg_marquardt(&self, setup: &Setup, a0: [f64; 3], m: i32) -> Attempt {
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
    pub(super) fn lm_stage(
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
        let setup = self.prepare(problem)?;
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

    /// Stages 2 and 3 from a fitted candidate: lifted multiple shooting from the transcribed
    /// `nodes`, then the single-shooting polish. Returns the polish and the iterations spent.
    pub(super) fn polish(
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
}
