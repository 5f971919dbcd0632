//! An independent replay of a sampled path (κ linear between samples, k(κ) without the table):
//! the check that a plan reaches the target.

use super::settings::{REPLAY_HEADING_TOLERANCE, REPLAY_POSITION_TOLERANCE};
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
/// four sub-steps per sample interval. Starts at `start` and runs over the samples' τ.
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
