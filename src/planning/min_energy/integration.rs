//! Integration of the reduced model under the law (eqs. 32–34 with κ as the control and the
//! glide slope k(κ) of eq. 18): the k(κ) cubic-Hermite table, fixed-step RK4 with the variational
//! equations (the exact Jacobian of the discrete map), the end-point residual.

use super::problem::{Coefficients, MinEnergyProblem, Setup};
use super::settings::{MAX_STEPS, SLOPE_TABLE_NODES};
use super::status::MinEnergyFailure;
use super::MinEnergySolver;
use crate::frames::TWO_PI;
use crate::model::canopy::Performance;

/// k(κ) and dk/dκ from a cubic-Hermite table in u = |κ|/κ_max ∈ [0, 1].
#[derive(Debug, Clone, Copy)]
pub(super) struct SlopeTable {
    pub(super) max_curvature: f64,
    pub(super) value: [f64; SLOPE_TABLE_NODES],
    /// dk/du at the nodes.
    pub(super) slope: [f64; SLOPE_TABLE_NODES],
}

impl SlopeTable {
    pub(super) fn new(perf: &Performance) -> SlopeTable {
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
    pub(super) fn eval(&self, kappa: f64) -> (f64, f64) {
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
    pub(super) fn eval2(&self, kappa: f64) -> (f64, f64, f64) {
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
    pub(super) fn cell(&self, s: f64) -> (f64, f64, f64) {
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
pub(super) struct LawPoint {
    pub(super) inside: bool,
    pub(super) kappa: f64,
    pub(super) g: f64,
    pub(super) dg: f64,
    pub(super) dh: f64,
    pub(super) sn: f64,
    pub(super) cs: f64,
}

/// Augmented RK4 state: x, y, ψ, the 3×3 sensitivity ∂(x, y, ψ)/∂(c1, c2, c3) row by row, and
/// the accumulated ½∫κ² ds.
pub(super) type Augmented = [f64; 13];

/// The end of one integration.
#[derive(Debug, Clone, Copy)]
pub(super) struct EndPoint {
    pub(super) state: [f64; 3],
    pub(super) sensitivity: [[f64; 3]; 3],
    pub(super) energy: f64,
}

impl MinEnergySolver {
    /// The law and the reduced model at one state, shared by the right-hand sides: the
    /// commanded curvature κ = sat(−(c1 x + c2 y + c3)) (eqs. 71–72), whether it is unsaturated,
    /// g = 1/k(κ) (horizontal metres per metre of τ), dg/dκ, d(κ g)/dκ and sincos ψ.
    #[inline(always)]
    pub(super) fn law_point(
        &self,
        x: f64,
        y: f64,
        psi: f64,
        c: &[f64; 3],
        max_curvature: f64,
    ) -> LawPoint {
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
    pub(super) fn derivative(&self, a: &Augmented, c: &[f64; 3], max_curvature: f64) -> Augmented {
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

    /// The state's rate d(x, y, ψ)/dτ under the law with constants `c` (the state part of
    /// [`MinEnergySolver::derivative`]).
    #[inline]
    pub(super) fn state_rate(&self, s: &[f64; 3], c: &[f64; 3], kmax: f64) -> [f64; 3] {
        let raw = -(c[0] * s[0] + c[1] * s[1] + c[2]);
        let kappa = raw.clamp(-kmax, kmax);
        let (k, _) = self.table.eval(kappa);
        let g = 1.0 / k;
        let (sn, cs) = libm::sincos(s[2]);
        [cs * g, sn * g, kappa * g]
    }

    /// One RK4 step of the state alone (bit-identical to the state part of
    /// [`MinEnergySolver::rk4_step`]: the state derivatives do not depend on the sensitivities).
    #[inline]
    pub(super) fn rk4_state_step(&self, a: &[f64; 3], c: &[f64; 3], h: f64, kmax: f64) -> [f64; 3] {
        let f = |s: &[f64; 3]| self.state_rate(s, c, kmax);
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
    pub(super) fn rk4_step(&self, a: &Augmented, c: &[f64; 3], h: f64, kmax: f64) -> Augmented {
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

    pub(super) fn integrate(&self, setup: &Setup, c: &[f64; 3], steps: usize) -> EndPoint {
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
        let setup = self.prepare(problem)?;
        let c = [coefficients.c1, coefficients.c2, coefficients.c3];
        let e = self.integrate(&setup, &c, steps.clamp(1, MAX_STEPS * 16));
        Ok((e.state[0], e.state[1], e.state[2]))
    }

    /// Scaled residual vector for winding `m`.
    #[inline]
    pub(super) fn residual(setup: &Setup, e: &EndPoint, m: i32) -> [f64; 3] {
        [
            e.state[0],
            e.state[1],
            setup.length * (e.state[2] - TWO_PI * m as f64),
        ]
    }

    /// Jacobian of the scaled residual with respect to the scaled unknowns.
    #[inline]
    pub(super) fn jacobian(setup: &Setup, e: &EndPoint) -> [[f64; 3]; 3] {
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
}
