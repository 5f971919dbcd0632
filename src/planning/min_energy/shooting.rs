//! Stage 2, lifted multiple shooting: interval start states and the shared constants solved by
//! Newton on the defects, condensed (3×3) where the recursion is well conditioned, dense
//! (pivoted elimination of the 3M-unknown system) where it is not.

use super::integration::LawPoint;
use super::linalg::{norm3, solve3};
use super::problem::Setup;
use super::settings::{
    NEWTON_STEP_LIMIT, SHOOTING_INTERVALS_MAX, SHOOTING_ITERATIONS, SHOOTING_LINE_SEARCH,
    SHOOTING_TOLERANCE,
};
use super::MinEnergySolver;
use crate::frames::TWO_PI;

/// Per-interval end state, state transition Φ and coefficient sensitivity G (columns in scaled
/// unknowns) of the multiple-shooting stage.
pub(super) type IntervalEnds = (
    [[f64; 3]; SHOOTING_INTERVALS_MAX],
    [[[f64; 3]; 3]; SHOOTING_INTERVALS_MAX],
    [[[f64; 3]; 3]; SHOOTING_INTERVALS_MAX],
);

impl MinEnergySolver {
    /// Right-hand side with sensitivities to the interval's initial state (columns 0–2) and to
    /// the coefficients (columns 3–5); layout: x, y, ψ, then ∂x/∂·, ∂y/∂·, ∂ψ/∂· (6 each).
    #[inline]
    pub(super) fn derivative6(&self, a: &[f64; 21], c: &[f64; 3], max_curvature: f64) -> [f64; 21] {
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
    pub(super) fn integrate_interval(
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
    pub(super) fn interval_start(setup: &Setup, j: usize, count: usize) -> usize {
        j * setup.steps / count
    }

    /// Evaluates every interval from its node; returns the scaled residual norm (defects and end
    /// condition).
    pub(super) fn shoot_all(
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
    pub(super) fn multiple_shooting(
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
    pub(super) fn condensed_step(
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
    pub(super) fn dense_step(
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
