//! The fixed-time problem (paper Sec. III.D, eqs. 38–40: reach the target at τ = τ_f) and the
//! law's constants (eqs. 71–72, κ = sat(−(c1 x + c2 y + c3))), with the per-solve scales
//! ([`Setup`]).

use super::settings::{MAX_STEPS, STEP_TURN_FRACTION};
use crate::error::{check_finite, check_positive, invalid};
use crate::model::canopy::Performance;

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

pub(super) fn raw_steps(problem: &MinEnergyProblem) -> f64 {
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

/// Per-solve constants: scales and integration grid.
#[derive(Debug, Clone, Copy)]
pub(super) struct Setup {
    pub(super) start: [f64; 3],
    pub(super) tau_f: f64,
    pub(super) steps: usize,
    /// Length scale for the heading residual and the curvature unknowns: r_min.
    pub(super) length: f64,
    /// Position scale of the c1, c2 unknowns: max(offset, r_min).
    pub(super) position: f64,
    pub(super) max_curvature: f64,
}

impl Setup {
    /// Scaled unknowns → coefficients.
    #[inline]
    pub(super) fn coefficients(&self, a: &[f64; 3]) -> [f64; 3] {
        let s12 = 1.0 / (self.length * self.position);
        [a[0] * s12, a[1] * s12, a[2] / self.length]
    }

    #[inline]
    pub(super) fn scaled(&self, c: &[f64; 3]) -> [f64; 3] {
        let s12 = self.length * self.position;
        [c[0] * s12, c[1] * s12, c[2] * self.length]
    }
}
