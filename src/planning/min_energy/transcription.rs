//! Stage 1, the direct transcription: the path as N equal-length circular arcs, min Σ κ² h
//! subject to the end conditions, by SQP with the exact (tridiagonal + one dense row)
//! Lagrangian Hessian; the law least-squares fitted to the transcribed curvature.

use super::integration::SlopeTable;
use super::linalg::solve3;
use super::problem::Setup;
use super::settings::{DIRECT_ITERATIONS, DIRECT_MAX_SEGMENTS, DIRECT_PENALTY};
use super::MinEnergySolver;
use crate::frames::TWO_PI;

impl MinEnergySolver {
    /// Transcribes from the initial path already set (SQP), fits the law to the optimum and
    /// writes the multiple-shooting interval starts into `nodes` (one per interval). Returns the
    /// transcribed cost and the fitted scaled constants, or `None` if the transcription fails
    /// or violates its constraints by more than 5 % of τ_f.
    pub(super) fn transcribe(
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
}

/// (S, dS/dd, d²S/dd²) of the chord factor S(d) = sin(d/2)/(d/2), given sin and cos of d/2:
/// an arc of length h turning by d has chord h S(d) along its mean heading.
#[inline]
pub(super) fn chord_factor(d: f64, sin_half: f64, cos_half: f64) -> (f64, f64, f64) {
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
pub(super) fn chord(d: f64) -> f64 {
    let (sn, cs) = libm::sincos(0.5 * d);
    chord_factor(d, sn, cs).0
}

/// sin and cos of half a node heading (each segment's mean heading and half turn follow from
/// its two nodes' by the addition formulas: one `sincos` per node instead of two per segment).
#[inline]
pub(super) fn half_angle(psi: f64) -> (f64, f64) {
    libm::sincos(0.5 * psi)
}

/// Values, gradients and Lagrangian Hessian of one transcription segment with respect to its
/// (ψ_start, ψ_end, L).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct SegmentTerms {
    /// Cost, x chord, y chord, altitude.
    pub(super) value: [f64; 4],
    /// Gradients of the four values.
    pub(super) grad: [[f64; 3]; 4],
    /// Hessian of cost + Σ λ_k (x, y, altitude)_k.
    pub(super) hess: [[f64; 3]; 3],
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
pub(super) struct Transcription {
    pub(super) segments: usize,
    pub(super) psi: Vec<f64>,
    pub(super) trial: Vec<f64>,
    pub(super) diag: Vec<f64>,
    pub(super) off: Vec<f64>,
    pub(super) arrow: Vec<f64>,
    pub(super) factor_d: Vec<f64>,
    pub(super) factor_l: Vec<f64>,
    /// ∇J, ∇x, ∇y, ∇τ over (ψ_1 … ψ_{N−1}, L).
    pub(super) grads: [Vec<f64>; 4],
    /// H⁻¹ applied to each gradient.
    pub(super) solved: [Vec<f64>; 4],
    /// H⁻¹ arrow (the L column).
    pub(super) arrow_solved: Vec<f64>,
    pub(super) step: Vec<f64>,
}

/// Result of a direct transcription.
#[derive(Debug, Clone, Copy)]
pub(super) struct DirectResult {
    pub(super) length: f64,
    /// Altitude the transcribed path loses (τ_f up to the remaining violation).
    pub(super) tau: f64,
    pub(super) cost: f64,
    pub(super) violation: f64,
}

impl Transcription {
    /// Reserves room for the largest transcription ([`DIRECT_MAX_SEGMENTS`]), so that no later
    /// [`Transcription::resize`] allocates.
    pub(super) fn reserve_max(&mut self) {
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

    pub(super) fn resize(&mut self, segments: usize) {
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
    pub(super) fn segment(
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
    pub(super) fn totals(
        &self,
        table: &SlopeTable,
        psi: &[f64],
        length: f64,
        start: [f64; 3],
    ) -> [f64; 4] {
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
    pub(super) fn assemble(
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
    pub(super) fn factor(&mut self, shift: f64, scale: f64) -> bool {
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
    pub(super) fn tri_solve(factor_l: &[f64], factor_d: &[f64], x: &mut [f64]) {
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
    pub(super) fn initialise(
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
    pub(super) fn initialise_smooth(
        &mut self,
        start: [f64; 3],
        length: f64,
        extra: i32,
    ) -> (f64, i32) {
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
    pub(super) fn solve(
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
    pub(super) fn farthest(&self, start: [f64; 3], length: f64) -> f64 {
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

    pub(super) fn states_at(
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
    pub(super) fn fit(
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
