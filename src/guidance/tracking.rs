//! Trajectory tracking control (paper Sec. V, eqs. 98–104): PD on the cross-track error with the
//! reference bank as feed-forward, P on the along-track error through the longitudinal control.
//!
//! ## Gains from the canopy's parameters (no hand tuning per canopy)
//! Small-angle cross-track dynamics of a canopy at airspeed V: ė_x ≈ V sin e_ψ, ė_ψ ≈ (g/V) σ, so
//! ë_x ≈ g σ — independent of V. With σ = σ* + k_p e_x + k_d ė_x (sign as eq. 103 with the paper's
//! e_xtrack) the loop is ë + g k_d ė + g k_p e = 0: natural frequency ω² = g k_p, damping
//! 2ζω = g k_d. The bank lag τ_σ (eq. 7) and the bank-rate limit bound how fast that loop may be:
//! we place ω = 1 / (2 τ_σ + σ_ref/σ̇max) with ζ = 0.8, where σ_ref is the planning bank and
//! σ_ref/σ̇max the time to reach it at the rate limit. Parafoil 1: ω ≈ 0.36 rad/s; Parafoil 2:
//! ω ≈ 0.14 rad/s.
//!
//! **With eq. 102** (the paper's equilibrium estimate of ė_x, [`TrackingGains::for_equilibrium_rate`])
//! a wind error W̃ the guidance does not know leaves a steady cross-track offset: to hold the
//! track the canopy crabs by e_ψ with V sin e_ψ = W̃_cross, eq. 102 then reads ė_x = −W̃_cross
//! although the canopy is not drifting, and eq. 103 balances k_p e_x = k_d W̃_cross, so
//! e_x = (k_d/k_p) W̃_cross = (2ζ/ω) W̃_cross. The paper gives no gains; our rule bounds that
//! offset: keep ω (it is set by the lag) and lower ζ until the offset at the paper's wind-error
//! bound W̃ = 0.2 V0 (Sec. VI) is a quarter of the planning turn radius,
//! ζ = ω (R_min/4) / (2 · 0.2 V0), but not below ζ = 0.5 (16 % overshoot; less damping rings in
//! the bank lag) nor above 0.8. The bound is therefore e_x ≤ max(R_min/4, 2·0.5·0.2 V0/ω):
//! Parafoil 1 ζ = 0.5, e_x ≤ 5.1 m (was 8.2 m at ζ = 0.8); Parafoil 2 ζ ≈ 0.58, e_x ≤ 30 m
//! (was 41 m). With eq. 101 (measured velocity) there is no such offset and ζ stays 0.8.
//!
//! Along track, ε changes the glide ratio by dL/D/dε (the nominal brake curve's slope at trim):
//! the along-track error grows by ΔL/D metres per metre of height lost. Closing an error over a
//! height H_c needs ε = −e_a / (H_c · dL/D/dε); we take H_c = τ_360 / 12 (the height a 30° turn
//! costs at the planning bank), so faster-sinking, slower-turning canopies correct over more
//! height, and below H_c the height left instead: what is still off there must be closed by
//! touchdown (the end game: the gain rises as the ground comes up, the brake saturates). Positive ε
//! is more brake, which in our calibration *raises* L/D (see `model::aero`), so a canopy ahead of
//! its reference (e_a > 0, excess energy) gets less brake: ε = −k_a e_a. The paper writes
//! ε_com = k_p,lon e_atrack with its own sign of ε.
//!
//! **In wind** the wind-fixed position is the ground position less the drift D(h) of eq. 30,
//! which assumes the nominal sink rate. Brake lowers the sink rate, so the canopy spends longer in
//! the wind than D(h) books: per metre of height its wind-fixed position moves by
//! V_h/ḣ + W (1/ḣ − 1/ḣ_nom). The along-track sensitivity to ε is therefore
//! S = dL/D/dε + W_a · d(1/ḣ)/dε, with W_a the a priori wind along the reference heading
//! (negative into a headwind): into a headwind of about the canopy's own speed, brake stops
//! buying distance and beyond it loses distance. The gain is the regularised inverse
//! k_a = S / (H_c (S² + S_0²)), S_0 = dL/D/dε / 4: ≈ 1/(H_c S) while the brake has authority,
//! fading to zero (instead of reversing violently) where S crosses zero, and reversing sign only
//! when the headwind really makes less brake the way to go further. d(1/ḣ)/dε scales with √ρ
//! (ḣ ∝ 1/√ρ at a fixed brake).
use glam::DVec2;

use crate::frames::{wrap_pi, GRAVITY};
use crate::model::aero::Aerodynamics;
use crate::model::canopy::{Canopy, Performance};
use crate::planning::reference::ReferencePoint;

/// The paper's wind-error bound as a fraction of V0 (Sec. VI, eq. 107): the size of error the
/// eq. 102 gain rule bounds the cross-track offset for.
pub const PAPER_WIND_ERROR_FRACTION: f64 = 0.2;

/// Controller gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingGains {
    /// k_p (lateral), rad of bank per metre of cross-track error.
    pub cross_track: f64,
    /// k_d, rad of bank per m/s of cross-track error rate.
    pub cross_track_rate: f64,
    /// k_p,lon in calm air, brake fraction per metre of along-track error (1 / (H_c dL/D/dε)).
    pub along_track: f64,
    /// H_c, the height over which an along-track error is closed, m.
    pub correction_height: f64,
    /// dL/D/dε at trim (positive: brake raises L/D, [`crate::model::aero::BrakeModel`]).
    pub glide_ratio_slope: f64,
    /// d(1/ḣ)/dε at trim and the reference density, s/m per unit brake.
    pub inverse_sink_slope: f64,
    /// The reference density of `inverse_sink_slope`, kg/m³.
    pub reference_density: f64,
}

impl TrackingGains {
    /// Gains from the canopy's parameters by the rule in the module documentation, for a
    /// cross-track rate from eq. 101 (measured velocity): ζ = 0.8.
    pub(crate) fn for_canopy(canopy: &Canopy, perf: &Performance) -> Self {
        Self::with_damping(canopy, perf, 0.8)
    }

    /// Gains for the paper's eq. 102 (cross-track rate from the equilibrium glide): the damping
    /// lowered so that the steady offset (2ζ/ω)·W̃_cross at the paper's wind-error bound is at
    /// most a quarter of the planning turn radius, ζ in [0.5, 0.8] (module documentation).
    pub fn for_equilibrium_rate(canopy: &Canopy, perf: &Performance) -> Self {
        let omega = Self::natural_frequency(canopy, perf);
        let bound = 0.25 * perf.min_radius;
        let wind_error = PAPER_WIND_ERROR_FRACTION * canopy.airspeed;
        let damping = (omega * bound / (2.0 * wind_error)).clamp(0.5, 0.8);
        Self::with_damping(
            canopy,
            perf,
            if damping.is_finite() { damping } else { 0.8 },
        )
    }

    /// The steady cross-track offset eq. 102 leaves under a crosswind error `wind_error`, m:
    /// (k_d / k_p) · W̃_cross.
    pub fn equilibrium_rate_offset(&self, wind_error: f64) -> f64 {
        self.cross_track_rate / self.cross_track * wind_error
    }

    /// These gains with the damping term moved `weight` of the way from `equilibrium`'s toward
    /// these (0: `equilibrium`'s k_d, 1: these): the gains for a cross-track rate blended as
    /// [`tracking_errors_blended`] blends it. k_p and the along-track gains are these.
    pub(crate) fn blended_damping(&self, equilibrium: &TrackingGains, weight: f64) -> Self {
        let mut gains = *self;
        gains.cross_track_rate =
            (1.0 - weight) * equilibrium.cross_track_rate + weight * self.cross_track_rate;
        gains
    }

    /// ω = 1 / (2 τ_σ + σ_ref/σ̇max) (module documentation).
    fn natural_frequency(canopy: &Canopy, perf: &Performance) -> f64 {
        let rate_time = perf.max_bank / canopy.max_bank_rate;
        1.0 / (2.0 * canopy.bank_time_constant + rate_time)
    }

    /// Gains with natural frequency by the lag rule and damping ζ = `damping`.
    fn with_damping(canopy: &Canopy, perf: &Performance, damping: f64) -> Self {
        let omega = Self::natural_frequency(canopy, perf);
        let aero = Aerodynamics::for_canopy(canopy);
        let h = 1e-3;
        let (lo, hi) = (canopy.trim_brake - h, canopy.trim_brake + h);
        let ld_slope = (aero.lift_to_drag(hi) - aero.lift_to_drag(lo)) / (2.0 * h);
        let rho = canopy.reference_density;
        let inverse_sink = |brake: f64| {
            let (v, gamma) = aero.equilibrium_glide(brake, rho, canopy.mass, canopy.area);
            1.0 / (-v * libm::sin(gamma))
        };
        let inverse_sink_slope = (inverse_sink(hi) - inverse_sink(lo)) / (2.0 * h);
        let correction_height = perf.tau_360() / 12.0;
        Self {
            cross_track: omega * omega / GRAVITY,
            cross_track_rate: 2.0 * damping * omega / GRAVITY,
            along_track: if ld_slope.abs() > 1e-6 {
                1.0 / (correction_height * ld_slope)
            } else {
                0.0
            },
            correction_height,
            glide_ratio_slope: ld_slope,
            inverse_sink_slope: if inverse_sink_slope.is_finite() {
                inverse_sink_slope
            } else {
                0.0
            },
            reference_density: rho,
        }
    }

    /// k_a in a wind of `along_wind` m/s along the reference heading (negative: headwind) at
    /// density `rho` and height `height` AGL: the regularised inverse of the sensitivity S, over
    /// the correction height H_c or the height left when that is less (module documentation).
    pub(crate) fn along_track_gain(&self, along_wind: f64, rho: f64, height: f64) -> f64 {
        let scale = libm::sqrt((rho / self.reference_density).max(0.0));
        let s = self.glide_ratio_slope + along_wind * self.inverse_sink_slope * scale;
        let s0 = 0.25 * self.glide_ratio_slope.abs();
        let d = self.correction_height.min(height.max(1.0)) * (s * s + s0 * s0);
        if d > 0.0 && d.is_finite() {
            s / d
        } else {
            0.0
        }
    }
}

/// Tracking errors against one reference point (eqs. 99–102).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackingErrors {
    /// e_atrack, m: positive when ahead of the reference along its heading.
    pub along_track: f64,
    /// e_xtrack, m (eq. 100): positive when left of the reference (y is to the right).
    pub cross_track: f64,
    /// ė_xtrack, m/s (eq. 102).
    pub cross_track_rate: f64,
    /// e_3 = ψ − ψ*, wrapped to (−π, π].
    pub heading: f64,
}

impl TrackingErrors {
    /// Distance to the reference point, m.
    pub(crate) fn magnitude(&self) -> f64 {
        libm::hypot(self.along_track, self.cross_track)
    }
}

/// Errors of the wind-fixed position `position` and heading `psi` against `reference`, with the
/// equilibrium-glide horizontal speed `horizontal_speed` = V_T cos γ_T (eq. 102).
///
/// When `velocity` (the wind-fixed velocity: measured ground velocity minus the a priori wind) is
/// known, the cross-track rate comes from eq. 101 with it — that is what the canopy really does,
/// wind error included, so a steady unknown crosswind leaves no steady cross-track offset. With no
/// velocity measurement (`None`) it falls back to the paper's equilibrium estimate, eq. 102.
pub(crate) fn tracking_errors(
    position: DVec2,
    psi: f64,
    reference: &ReferencePoint,
    horizontal_speed: f64,
    velocity: Option<DVec2>,
) -> TrackingErrors {
    let e1 = position.x - reference.x;
    let e2 = position.y - reference.y;
    let e3 = wrap_pi(psi - reference.psi);
    let (s, c) = (libm::sin(reference.psi), libm::cos(reference.psi));
    let along = e1 * c + e2 * s;
    let cross = e1 * s - e2 * c;
    let psi_rate = reference.curvature * horizontal_speed;
    let rate = match velocity {
        // Eq. 101: (ẋ − ẋ*) sin ψ* − (ẏ − ẏ*) cos ψ*, where the reference's own term vanishes.
        Some(v) => v.x * s - v.y * c,
        None => -horizontal_speed * libm::sin(e3),
    };
    TrackingErrors {
        along_track: along,
        cross_track: cross,
        cross_track_rate: rate + along * psi_rate,
        heading: e3,
    }
}

/// The weight of eq. 101 in a blended cross-track rate: how significant the model error a
/// filter finds is, the larger of |W̃| / (`sigmas` σ_W) and |s| / (`sigmas` σ_s) (the wind
/// error's and the airspeed factor's sizes against `sigmas` of their own 1σ), at most 1. A ratio
/// that is not a number (a zero σ) counts as significant, 1, as a gate `size ≥ sigmas σ` would
/// find it.
pub(crate) fn significance_weight(
    wind_error: f64,
    wind_sigma: f64,
    airspeed_factor: f64,
    airspeed_sigma: f64,
    sigmas: f64,
) -> f64 {
    let ratio = |size: f64, sigma: f64| {
        let r = libm::fabs(size) / (sigmas * sigma);
        if r.is_nan() {
            1.0
        } else {
            r.min(1.0)
        }
    };
    ratio(wind_error, wind_sigma).max(ratio(airspeed_factor, airspeed_sigma))
}

/// Errors as [`tracking_errors`], with the cross-track rate `weight` of the way from eq. 102's
/// (0, the equilibrium glide along the measured heading) to eq. 101's on the wind-fixed velocity
/// `velocity` (1). `weight` is clamped to [0, 1]; 0 and 1 give [`tracking_errors`]'s rates. A
/// weight that is not a number, or a velocity that is not finite, gives eq. 102 (the paper's,
/// which reads no velocity).
pub(crate) fn tracking_errors_blended(
    position: DVec2,
    psi: f64,
    reference: &ReferencePoint,
    horizontal_speed: f64,
    velocity: DVec2,
    weight: f64,
) -> TrackingErrors {
    let equilibrium = tracking_errors(position, psi, reference, horizontal_speed, None);
    let weight = if weight.is_finite() {
        weight.clamp(0.0, 1.0)
    } else {
        0.0
    };
    if weight == 0.0 || !(velocity.x.is_finite() && velocity.y.is_finite()) {
        return equilibrium;
    }
    let measured = tracking_errors(position, psi, reference, horizontal_speed, Some(velocity));
    TrackingErrors {
        // (1 − w)·a + w·b: exactly a at 0 and b at 1.
        cross_track_rate: (1.0 - weight) * equilibrium.cross_track_rate
            + weight * measured.cross_track_rate,
        ..measured
    }
}

/// Bank command, eq. 103: σ_com = σ* + k_p e_xtrack + k_d ė_xtrack, limited to ±`max_bank`.
///
/// Heading capture: eq. 103 is a small-angle law. Beyond 90° of heading error the cross-track
/// dynamics reverse (ė_x ≈ −V sin e_ψ: flying back along the track the rate term sees nothing,
/// and the position term pushes the wrong way), which happens after a replan that asks for a
/// reversal (homing, a new Dubins start). There the command is a full turn the short way toward
/// the reference heading; at 90° the PD command is already near saturation, so the switch is mild.
pub(crate) fn bank_command(
    gains: &TrackingGains,
    reference_bank: f64,
    e: &TrackingErrors,
    max_bank: f64,
) -> f64 {
    if e.heading.abs() > core::f64::consts::FRAC_PI_2 {
        return -max_bank.copysign(e.heading);
    }
    let sigma = reference_bank
        + gains.cross_track * e.cross_track
        + gains.cross_track_rate * e.cross_track_rate;
    sigma.clamp(-max_bank, max_bank)
}

/// Longitudinal command, eq. 104 with our sign of ε (module docs) and the calm-air gain, limited
/// to `[lo, hi]`.
pub fn longitudinal_command(gains: &TrackingGains, e: &TrackingErrors, lo: f64, hi: f64) -> f64 {
    longitudinal_command_with_gain(gains.along_track, e, lo, hi)
}

/// Longitudinal command ε = −k_a e_a (eq. 104, our sign) with the gain `gain` (e.g. from
/// [`TrackingGains::along_track_gain`]), limited to `[lo, hi]`.
pub(crate) fn longitudinal_command_with_gain(
    gain: f64,
    e: &TrackingErrors,
    lo: f64,
    hi: f64,
) -> f64 {
    (-gain * e.along_track).clamp(lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::canopy::Preset;

    #[test]
    fn signs_steer_back_to_the_track() {
        let reference = ReferencePoint {
            x: 0.0,
            y: 0.0,
            psi: 0.0,
            ..Default::default()
        };
        // 5 m right of a northbound track (y is to the right): cross-track negative → bank left.
        let e = tracking_errors(DVec2::new(0.0, 5.0), 0.0, &reference, 9.0, None);
        assert!(e.cross_track < 0.0);
        let c = Preset::Parafoil1.canopy();
        let perf = c.performance(1.2);
        let g = TrackingGains::for_canopy(&c, &perf);
        assert!(bank_command(&g, 0.0, &e, 0.5) < 0.0);
        // Heading right of the reference: the rate term banks left too.
        let e = tracking_errors(DVec2::ZERO, 0.2, &reference, 9.0, None);
        assert!(bank_command(&g, 0.0, &e, 0.5) < 0.0);
        // Drifting right (measured velocity): bank left as well.
        let e = tracking_errors(
            DVec2::ZERO,
            0.0,
            &reference,
            9.0,
            Some(DVec2::new(9.0, 1.0)),
        );
        assert!(bank_command(&g, 0.0, &e, 0.5) < 0.0);
        // Ahead of the reference: less brake.
        let e = tracking_errors(DVec2::new(10.0, 0.0), 0.0, &reference, 9.0, None);
        assert!(e.along_track > 0.0 && longitudinal_command(&g, &e, -0.2, 0.2) < 0.0);
    }

    #[test]
    fn gains_scale_with_the_canopy() {
        let p1 = Preset::Parafoil1.canopy();
        let p2 = Preset::Parafoil2.canopy();
        let g1 = TrackingGains::for_canopy(&p1, &p1.performance(1.2));
        let g2 = TrackingGains::for_canopy(&p2, &p2.performance(1.2));
        assert!(g1.cross_track > g2.cross_track && g1.along_track > g2.along_track);
        assert!(g1.cross_track.is_finite() && g2.along_track > 0.0);
    }

    #[test]
    fn equilibrium_rate_gains_bound_the_steady_offset() {
        for p in [Preset::Parafoil1, Preset::Parafoil2] {
            let c = p.canopy();
            let perf = c.performance(1.2);
            let measured = TrackingGains::for_canopy(&c, &perf);
            let paper = TrackingGains::for_equilibrium_rate(&c, &perf);
            let w = PAPER_WIND_ERROR_FRACTION * c.airspeed;
            let (before, after) = (
                measured.equilibrium_rate_offset(w),
                paper.equilibrium_rate_offset(w),
            );
            // Same natural frequency (k_p), less damping (k_d), a smaller offset.
            assert_eq!(paper.cross_track, measured.cross_track);
            assert!(paper.cross_track_rate < measured.cross_track_rate);
            assert!(after < before, "{p:?}: {after} vs {before}");
            // The bound: a quarter of the turn radius, unless the ζ = 0.5 floor holds it.
            let omega = libm::sqrt(paper.cross_track * GRAVITY);
            let floor = 2.0 * 0.5 * w / omega;
            assert!(after <= (0.25 * perf.min_radius).max(floor) * (1.0 + 1e-12));
            // Steady state of eq. 103 with eq. 102: k_p e + k_d (−W̃) = 0 at e = the offset.
            let e = TrackingErrors {
                cross_track: after,
                cross_track_rate: -w,
                ..Default::default()
            };
            assert!(bank_command(&paper, 0.0, &e, 1.0).abs() < 1e-12);
            println!("{p:?}: offset at 0.2 V0 {before:.2} → {after:.2} m");
        }
    }

    #[test]
    fn a_blended_rate_runs_from_eq_102_to_eq_101() {
        let reference = ReferencePoint {
            x: 0.0,
            y: 0.0,
            psi: 0.3,
            curvature: 0.01,
            ..Default::default()
        };
        let (position, psi, speed) = (DVec2::new(2.0, -3.0), 0.35, 8.4);
        let velocity = DVec2::new(7.0, 4.5);
        let eq102 = tracking_errors(position, psi, &reference, speed, None);
        let eq101 = tracking_errors(position, psi, &reference, speed, Some(velocity));
        assert_ne!(eq102.cross_track_rate, eq101.cross_track_rate);
        let at = |w| tracking_errors_blended(position, psi, &reference, speed, velocity, w);
        // The ends are the two equations bit for bit; nonsense weights are eq. 102.
        assert_eq!(at(0.0), eq102);
        assert_eq!(at(1.0), eq101);
        assert_eq!(at(-1.0), eq102);
        assert_eq!(at(f64::NAN), eq102);
        assert_eq!(at(7.0), eq101);
        let no_velocity =
            tracking_errors_blended(position, psi, &reference, speed, DVec2::NAN, 0.5);
        assert_eq!(no_velocity, eq102);
        // Between them, linear in the weight; the position and heading errors are the same.
        let half = at(0.25);
        let expected =
            eq102.cross_track_rate + 0.25 * (eq101.cross_track_rate - eq102.cross_track_rate);
        assert!((half.cross_track_rate - expected).abs() < 1e-12);
        assert_eq!(
            (half.along_track, half.cross_track, half.heading),
            (eq101.along_track, eq101.cross_track, eq101.heading)
        );
        // The damping follows the same weight: ζ = 0.5 (eq. 102's, Parafoil 1) to 0.8.
        let c = Preset::Parafoil1.canopy();
        let perf = c.performance(1.2);
        let (measured, paper) = (
            TrackingGains::for_canopy(&c, &perf),
            TrackingGains::for_equilibrium_rate(&c, &perf),
        );
        assert_eq!(measured.blended_damping(&paper, 0.0), paper);
        assert_eq!(measured.blended_damping(&paper, 1.0), measured);
        let mid = measured.blended_damping(&paper, 0.5);
        assert_eq!(mid.cross_track, measured.cross_track);
        let expected = 0.5 * (paper.cross_track_rate + measured.cross_track_rate);
        assert!((mid.cross_track_rate - expected).abs() < 1e-15);
    }

    #[test]
    fn the_blend_weight_is_the_larger_significance_capped_at_one() {
        // Wind error 0.3 m/s against σ 0.5 (2σ = 1.0): 0.3; airspeed factor 1 % against σ 2 %
        // (2σ = 4 %): 0.25. The larger counts; each in proportion; past 2σ 1.
        let w = |wind: f64, s: f64| significance_weight(wind, 0.5, s, 0.02, 2.0);
        assert!((w(0.3, 0.01) - 0.3).abs() < 1e-15);
        assert!((w(0.1, 0.01) - 0.25).abs() < 1e-15);
        assert!((w(0.1, -0.03) - 0.75).abs() < 1e-15);
        assert_eq!(w(0.0, 0.0), 0.0);
        assert_eq!(w(1.5, 0.0), 1.0);
        assert_eq!(w(0.0, 0.09), 1.0);
        // A zero σ: significant, as the gate's `size ≥ 2σ` finds it (0 ≥ 0).
        assert_eq!(significance_weight(0.0, 0.0, 0.0, 0.02, 2.0), 1.0);
        assert_eq!(significance_weight(0.1, 0.5, 0.0, 0.0, 2.0), 1.0);
    }

    #[test]
    fn a_headwind_takes_the_brake_authority_away() {
        let c = Preset::Parafoil1.canopy();
        let g = TrackingGains::for_canopy(&c, &c.performance(1.2));
        let rho = c.reference_density;
        // Brake lowers the sink rate.
        assert!(g.inverse_sink_slope > 0.0);
        // Calm: close to the plain inverse 1/(H_c dL/D/dε) (regularisation: factor 1/(1 + 1/16)).
        let calm = g.along_track_gain(0.0, rho, 1e3);
        assert!((calm * (1.0 + 1.0 / 16.0) - g.along_track).abs() < 1e-9 * g.along_track);
        // A tailwind adds authority (smaller gain), a headwind removes it; where the sensitivity
        // crosses zero the gain is zero, and beyond it changes sign.
        assert!(g.along_track_gain(3.0, rho, 1e3) < calm);
        let zero = -g.glide_ratio_slope / g.inverse_sink_slope;
        assert!(g.along_track_gain(zero, rho, 1e3).abs() < 1e-12);
        assert!(g.along_track_gain(zero - 5.0, rho, 1e3) < 0.0);
        // Near the ground the error is closed over the height left: a larger gain.
        assert!(g.along_track_gain(0.0, rho, 0.5 * g.correction_height) > 1.9 * calm);
    }
}
