//! Energy management (paper Sec. IV): with a large altitude margin (η > 5) fly a Dubins path to a
//! loiter circle and circle there until η ≤ 5. The circle is centred three minimum-turn diameters
//! from the target on the ±45° line of the quadrant the canopy is in (wind-fixed planning frame),
//! with the radius of a turn at the planning limit (80 % of ψ̇max). Losing the excess height near
//! the target, late, keeps the canopy close to it and makes wind and canopy errors cost less.

use glam::DVec2;

use core::f64::consts::FRAC_PI_2;

use crate::frames::{wrap_two_pi, TWO_PI};
use crate::model::canopy::Performance;
use crate::planning::dubins::{self, Config, WordPath};
use crate::planning::reference::{Reference, ReferencePoint};
use crate::planning::sampling::{push_arc, push_word_path};

/// Entry points tried around the circle (each with both turn directions).
const ENTRY_POINTS: usize = 24;

/// The loiter circle for a canopy at `start`: (centre, radius).
pub fn loiter_circle(perf: &Performance, start: Config) -> (DVec2, f64) {
    let r = perf.min_radius;
    let sx = if start.x < 0.0 { -1.0 } else { 1.0 };
    let sy = if start.y < 0.0 { -1.0 } else { 1.0 };
    let offset = 3.0 * 2.0 * r * core::f64::consts::FRAC_1_SQRT_2;
    (DVec2::new(sx * offset, sy * offset), r)
}

/// Why no energy-management reference was made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LoiterFailure {
    /// No Dubins path reaches the loiter circle.
    NoPath,
    /// The path onto the circle needs more height than is left.
    NotEnoughHeight {
        /// Height the path onto the circle loses, m.
        needs_m: f64,
        /// Height left, m.
        left_m: f64,
    },
}

impl core::fmt::Display for LoiterFailure {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            LoiterFailure::NoPath => write!(f, "no Dubins path onto the loiter circle"),
            LoiterFailure::NotEnoughHeight { needs_m, left_m } => write!(
                f,
                "the loiter circle needs {needs_m:.1} m, only {left_m:.1} m left"
            ),
        }
    }
}

/// Plans the energy-management reference from `start` with `tau_f` to lose: the least-τ Dubins
/// path onto the loiter circle (over 24 tangential entry points, both directions), then loiter
/// turns at the planning limit until τ_f.
pub fn plan(
    perf: &Performance,
    start: Config,
    tau_f: f64,
    samples: usize,
    out: &mut Reference,
) -> Result<(), LoiterFailure> {
    let (centre, r) = loiter_circle(perf, start);
    let turn_slope = perf.turn_slope(perf.max_bank);
    let mut best: Option<(WordPath, f64)> = None;
    for k in 0..ENTRY_POINTS {
        let theta = TWO_PI * k as f64 / ENTRY_POINTS as f64;
        let p = centre + DVec2::new(libm::cos(theta), libm::sin(theta)) * r;
        for direction in [1.0, -1.0] {
            // Right turn (ψ increasing): the centre lies 90° right of the heading, so the
            // position angle about the centre is ψ − 90°, i.e. ψ = θ + 90°; left: ψ = θ − 90°.
            let psi = wrap_two_pi(theta + direction * FRAC_PI_2);
            let goal = Config {
                x: p.x,
                y: p.y,
                psi,
            };
            if let Ok(path) =
                dubins::min_altitude_path(start, goal, r, turn_slope, perf.glide_slope)
            {
                if best.as_ref().is_none_or(|(b, _)| path.tau < b.tau) {
                    best = Some((path, direction));
                }
            }
        }
    }
    let Some((path, direction)) = best else {
        return Err(LoiterFailure::NoPath);
    };
    if path.tau > tau_f {
        return Err(LoiterFailure::NotEnoughHeight {
            needs_m: path.tau,
            left_m: tau_f,
        });
    }
    out.points.clear();
    let n = samples.max(4);
    // Share the samples between the approach and the loiter in proportion to their τ.
    let n_path = ((n as f64 * path.tau / tau_f) as usize).clamp(2, n - 2);
    push_word_path(perf, &path, 0.0, n_path, false, out);
    if tau_f > path.tau {
        let mut entry = path.end();
        // Continue the unwrapped heading of the approach.
        if let Some(last) = out.points.last() {
            entry.psi = last.psi;
        }
        // The entry joint: curvature switches to the loiter's.
        let curvature = direction / r;
        out.points.push(ReferencePoint {
            curvature,
            bank: perf.bank_for_curvature(curvature),
            ..*out.points.last().unwrap_or(&ReferencePoint::default())
        });
        push_arc(
            perf,
            entry,
            curvature,
            turn_slope,
            path.tau,
            tau_f,
            n - n_path + 1,
            out,
        );
    }
    Ok(())
}
