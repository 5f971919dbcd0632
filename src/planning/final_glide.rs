//! The final glide (beyond the paper; [`crate::guidance::variant::Additions::lateral_final_glide`]):
//! every plan that ends on the target (all but homing and energy management) ends
//! [`FINAL_GLIDE_TIME_CONSTANTS`] bank time constants above the ground, short of the target by
//! the straight glide over that height, and the reference then runs wings level along the
//! final heading to the target.
//!
//! Why: every Dubins word ends in its turn onto the final heading (Sec. III.B), and modified
//! Dubins and the periodic replans of lateral control keep that turn to the last metre, so the
//! canopy touches down banked: faster and sinking faster (eqs. 18–20: V ∝ 1/√cos σ), and with the
//! bank's lag (eq. 7) short of the heading. With brake the landing flare already ends every plan
//! with a straight float ([`crate::model::flare`]); this is the same end without the brake.
//!
//! The glide is planned in the wind-fixed frame like any straight segment: the drift of eq. 30
//! counts the trim glide's wind over its height, so the glide's start lies its air distance short
//! of the target along +x (the final heading), and a plan from the start moved that far along +x
//! to the origin, with the glide's height less to lose, is the path to it.

use crate::model::canopy::Performance;
use crate::planning::dubins::Config;
use crate::planning::reference::{Reference, ReferencePoint};

/// Bank time constants τ_σ of straight glide that end every plan with
/// [`crate::guidance::variant::Additions::lateral_final_glide`]. With the bank feed-forward
/// (`bank_feed_forward`), which commands wings level τ_σ before the path ends, at touchdown the
/// bank's lag (eq. 7) has left e^−2.5 ≈ 8 % of the last turn's bank. Chosen on seed 3 of the
/// experiment among 1.5, 2 and 3 (lateral only, with `turn_drift`): the five P1 cells'
/// sink at touchdown 4.13–4.18 m/s without → 4.01–4.06 m/s at each (`paper` 4.05–4.10), their
/// summed mean miss 15.29 m → 15.64 / 15.65 / 15.74 m at 1.5 / 2 / 3, P2's 18.97 m → 20.55 /
/// 21.44 / 22.52 m (no replan in the glide, and Parafoil 2's τ_σ is 2 s).
pub const FINAL_GLIDE_TIME_CONSTANTS: f64 = 1.5;

/// A straight glide at the planning model's trim glide that ends every plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinalGlide {
    /// Height (τ) the glide loses, m.
    pub height: f64,
    /// Horizontal distance it flies over the air, m: `height` / k_G.
    pub distance: f64,
}

impl FinalGlide {
    /// The glide of `seconds` at the straight glide of `perf` (sink rate V_G sin γ_G); `None`
    /// when that is not a positive finite height and distance.
    pub fn of(perf: &Performance, seconds: f64) -> Option<FinalGlide> {
        let height = seconds * perf.straight_sink_rate();
        let distance = height / perf.glide_slope;
        (height > 0.0 && height.is_finite() && distance > 0.0 && distance.is_finite())
            .then_some(FinalGlide { height, distance })
    }

    /// Where the path to the glide starts from and how much it has to lose: `start` moved the
    /// glide's distance along +x and `tau_f` less its height, so that a plan from there to the
    /// origin, moved back, ends where the glide starts. `None` when `tau_f` is not above the
    /// glide's height (no room for it: the plan goes to the target as the paper's do).
    pub fn path_start(&self, start: Config, tau_f: f64) -> Option<(Config, f64)> {
        (tau_f > self.height).then_some((
            Config {
                x: start.x + self.distance,
                ..start
            },
            tau_f - self.height,
        ))
    }

    /// Turns `reference`, planned from [`FinalGlide::path_start`], into the whole plan: moves it
    /// back by the glide's distance along x and appends the glide, wings level on the path's
    /// last heading, to `tau_f` (its last sample repeated with zero curvature and bank, so the
    /// linear interpolation of [`Reference`] steps to wings level where the path ends).
    /// Allocation-free within the reference's capacity (two samples more than the path's).
    pub fn append_to(&self, reference: &mut Reference, tau_f: f64) {
        for point in reference.points.iter_mut() {
            point.x -= self.distance;
        }
        let Some(&last) = reference.points.last() else {
            return;
        };
        let level = ReferencePoint {
            curvature: 0.0,
            bank: 0.0,
            ..last
        };
        let (sin, cos) = libm::sincos(last.psi);
        reference.points.push(level);
        reference.points.push(ReferencePoint {
            tau: tau_f,
            x: last.x + cos * self.distance,
            y: last.y + sin * self.distance,
            ..level
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::canopy::Preset;

    fn perf() -> Performance {
        let c = Preset::Parafoil1.canopy();
        c.performance(c.reference_density)
    }

    #[test]
    fn the_glide_is_its_time_at_the_trim_sink_rate_and_glide() {
        let p = perf();
        let g = FinalGlide::of(&p, 3.0).unwrap();
        let sink = p.straight_airspeed * p.cos_glide_angle * p.glide_slope;
        assert_eq!(p.straight_sink_rate(), sink);
        assert!((g.height - 3.0 * sink).abs() < 1e-12);
        // Horizontal speed × time: the air distance of 3 s of straight glide.
        let horizontal = p.straight_airspeed * p.cos_glide_angle;
        assert!((g.distance - 3.0 * horizontal).abs() < 1e-9);
        assert!(FinalGlide::of(&p, 0.0).is_none());
        assert!(FinalGlide::of(&p, f64::NAN).is_none());
    }

    #[test]
    fn the_path_goes_to_the_glide_start_and_the_glide_to_the_target() {
        let p = perf();
        let g = FinalGlide::of(&p, 3.0).unwrap();
        let start = Config {
            x: -200.0,
            y: 50.0,
            psi: 1.0,
        };
        let (moved, tau) = g.path_start(start, 150.0).unwrap();
        assert_eq!(
            (moved.x, moved.y, moved.psi),
            (-200.0 + g.distance, 50.0, 1.0)
        );
        assert!((tau - (150.0 - g.height)).abs() < 1e-12);
        assert!(g.path_start(start, g.height).is_none());

        // A path from the moved start ending at the origin on heading 2π (one loop unwrapped).
        let mut r = Reference::with_capacity(4);
        r.points.push(ReferencePoint {
            tau: 0.0,
            x: moved.x,
            y: moved.y,
            psi: 1.0,
            curvature: 0.01,
            bank: 0.2,
        });
        r.points.push(ReferencePoint {
            tau,
            x: 0.0,
            y: 0.0,
            psi: core::f64::consts::TAU,
            curvature: 0.01,
            bank: 0.2,
        });
        g.append_to(&mut r, 150.0);
        assert_eq!(r.points.len(), 4);
        assert_eq!((r.points[0].x, r.points[0].y), (-200.0, 50.0));
        assert!((r.points[1].x + g.distance).abs() < 1e-12);
        // Wings level from the path's end, at the same τ, to the target at τ_f.
        assert_eq!(
            (r.points[2].tau, r.points[2].curvature, r.points[2].bank),
            (tau, 0.0, 0.0)
        );
        let end = r.points[3];
        assert_eq!((end.tau, end.curvature, end.bank), (150.0, 0.0, 0.0));
        assert!(end.x.abs() < 1e-9 && end.y.abs() < 1e-9);
        let mid = r.at_tau(0.5 * (tau + 150.0)).unwrap();
        assert_eq!(mid.curvature, 0.0);
        assert!((mid.x + 0.5 * g.distance).abs() < 1e-9);
        let before = r.at_tau(tau - 1e-6).unwrap();
        assert!((before.curvature - 0.01).abs() < 1e-9);
    }
}
