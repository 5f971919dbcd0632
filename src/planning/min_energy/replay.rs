//! An independent replay of a sampled path (κ linear between samples, k(κ) without the table):
//! the check that a plan reaches the target.

use super::settings::{
    REPLAY_HEADING_TOLERANCE, REPLAY_MAX_SUBSTEPS, REPLAY_POSITION_TOLERANCE, REPLAY_SUBSTEP_TURN,
};
use super::PathSample;
use crate::error::invalid;
use crate::frames::wrap_pi;
use crate::model::canopy::Performance;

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
/// as many sub-steps per sample interval as keep each sub-step's turn within
/// [`REPLAY_SUBSTEP_TURN`] (at most [`REPLAY_MAX_SUBSTEPS`]). Starts at `start` and runs over the
/// samples' τ.
pub fn replay(
    perf: &Performance,
    start: (f64, f64, f64),
    samples: &[PathSample],
) -> crate::Result<ReplayCheck> {
    replay_with(|kappa| perf.slope_for_curvature(kappa), start, samples)
}

/// [`replay`] with the glide slope k(κ) given by `slope` (the solver passes its table).
pub(super) fn replay_with(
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
    let rhs = |psi: f64, kappa: f64, k: f64| {
        let (sn, cs) = libm::sincos(psi);
        [cs / k, sn / k, kappa / k]
    };
    let (mut x, mut y, mut psi) = start;
    // k(κ) at the interval's ends is shared with the neighbours, and RK4's two midpoint stages
    // share theirs: one table evaluation per sub-step.
    let mut slope_a = slope(samples[0].curvature);
    for w in samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let slope_b = slope(b.curvature);
        // dψ/dτ = κ/k(κ) grows with |κ|, and κ is linear in τ: its largest value over the
        // interval is at an end.
        let rate = (libm::fabs(a.curvature) / slope_a).max(libm::fabs(b.curvature) / slope_b);
        let turn = (b.tau - a.tau) * rate;
        let sub = if turn.is_finite() {
            (libm::ceil(turn / REPLAY_SUBSTEP_TURN) as usize).clamp(1, REPLAY_MAX_SUBSTEPS)
        } else {
            REPLAY_MAX_SUBSTEPS
        };
        let h = (b.tau - a.tau) / sub as f64;
        let kappa_at = |f: f64| a.curvature + (b.curvature - a.curvature) * f;
        let mut slope_0 = slope_a;
        for j in 0..sub {
            let fm = (j as f64 + 0.5) / sub as f64;
            let (kappa_0, kappa_m) = (kappa_at(j as f64 / sub as f64), kappa_at(fm));
            let kappa_1 = kappa_at((j as f64 + 1.0) / sub as f64);
            let slope_m = slope(kappa_m);
            let slope_1 = if j + 1 == sub {
                slope_b
            } else {
                slope(kappa_1)
            };
            let k1 = rhs(psi, kappa_0, slope_0);
            let k2 = rhs(psi + 0.5 * h * k1[2], kappa_m, slope_m);
            let k3 = rhs(psi + 0.5 * h * k2[2], kappa_m, slope_m);
            let k4 = rhs(psi + h * k3[2], kappa_1, slope_1);
            x += h / 6.0 * (k1[0] + 2.0 * (k2[0] + k3[0]) + k4[0]);
            y += h / 6.0 * (k1[1] + 2.0 * (k2[1] + k3[1]) + k4[1]);
            psi += h / 6.0 * (k1[2] + 2.0 * (k2[2] + k3[2]) + k4[2]);
            slope_0 = slope_1;
        }
        slope_a = slope_b;
    }
    Ok(ReplayCheck {
        end: (x, y, psi),
        position_error: libm::hypot(x, y),
        heading_error: libm::fabs(wrap_pi(psi)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::canopy::Preset;

    /// Two full turns at the canopy's full curvature, where κ linear between samples is exact and
    /// the replay's only error is its RK4 sub-steps: it must close the circle to within a hundredth
    /// of the position tolerance, whether the turn is sampled coarsely (sub-stepped) or finely.
    #[test]
    fn replay_of_a_full_curvature_circle_closes() {
        let perf = Preset::Parafoil1.canopy().performance(1.225);
        let kappa = perf.max_curvature();
        let k = perf.slope_for_curvature(kappa);
        // Altitude of two turns: path 4π r at k metres of height per metre.
        let tau_f = 4.0 * core::f64::consts::PI / kappa * k;
        for count in [9, 40, 4000] {
            let samples: Vec<PathSample> = (0..count)
                .map(|i| {
                    let tau = tau_f * i as f64 / (count - 1) as f64;
                    PathSample {
                        tau,
                        curvature: kappa,
                        psi: kappa * tau / k,
                        ..PathSample::default()
                    }
                })
                .collect();
            let check = replay(&perf, (0.0, 0.0, 0.0), &samples).unwrap();
            assert!(
                check.position_error < REPLAY_POSITION_TOLERANCE / 100.0,
                "{count} samples: {} m",
                check.position_error
            );
            assert!(check.heading_error < 1e-9, "{}", check.heading_error);
        }
    }
}
