//! [`Additions::strong_wind_reserve`]: an energy reserve kept while the wind can stop the canopy
//! (the "altitude reserve"; Sec. III.C reads η as the margin a plan has left).
//!
//! Into a wind near the airspeed the brake has no along-track authority left: it changes the
//! sink rate, and the ground range (V_h − W) h / ḣ of a canopy that barely makes way changes
//! with it by next to nothing. A plan that spends all its energy and turns out short cannot be
//! made good then: the canopy hovers downwind of the target until the wind drops near the
//! ground. One that turns out long can: a turn off the wind drifts it back. So while the a
//! priori wind anywhere below the canopy reaches [`STRONG_WIND_RATIO`] of the straight glide's
//! horizontal airspeed V_h, every plan is made for τ_f − Δ (eq. 65's τ_f less a reserve):
//!
//! Δ = [`RESERVE_GAIN`] · (U / V_h) · (h − h_floor),
//! U = |Ŵ̃| + [`FACTOR_SPEED_WEIGHT`] · V_h · (|a − 1| + |s − 1|),
//!
//! U the model error the filter finds as a speed (the booked wind-error estimate, and the
//! airspeed and sink-rate factors of [`Additions::performance_estimate`] as the speeds they are
//! off by), h_floor = max([`RESERVE_FLOOR_M`], τ_360). A speed error U held over the time to go
//! h / ḣ moves the wind-fixed target by U h / ḣ, which is (U / V_h) h of energy height at the
//! glide slope: the reserve is [`RESERVE_GAIN`] of what the error the filter sees would cost
//! were it as large again. It is zero where the filter sees none (no cost in the cells without a
//! model error) and below h_floor (the last turn and the final approach are planned to the
//! target); it is at most what the altitude margin affords (η − Δ / τ_360 ≥
//! [`RESERVE_ETA_FLOOR`]: a target in reach stays in reach), and none during energy management.
//! The reference keeps the plan's true τ_f (its τ runs with the energy lost), so it ends with Δ
//! left; a replan is due, at the rate limit, when that is more than [`RESERVE_SPEND_M`] above
//! the reserve wanted now (as the canopy descends, or when its margin falls), and each replan
//! spends the difference in the plan's turns.

use super::PaperGuidance;
use crate::planning::dubins::Margin;
use crate::planning::hybrid::PlanKind;
use crate::wind::profile::WindProfile;

/// The wind (a priori, somewhere below the canopy) over the straight glide's horizontal
/// airspeed from which the reserve is kept. Chosen on seed 3 (0.8 / 0.9 / 1.0: p1-all lat+lon
/// 2.97 / 2.88 / 2.88 m, p1-mass 0.640 / 0.615 / 0.632 m).
pub const STRONG_WIND_RATIO: f64 = 0.9;
/// Fraction of the model error's cost over the rest of the descent kept in reserve. Chosen on
/// seed 3 among 0.10 / 0.15 / 0.25 with the factors left out of U (p1-wind lat+lon 1.26 / 1.18 /
/// 1.21 m).
pub const RESERVE_GAIN: f64 = 0.15;
/// Weight of the performance factors' deviations as speeds in U (seed 3, 1 / 2 / 3: p1-mass
/// lat+lon 0.657 / 0.615 / 0.647 m).
pub const FACTOR_SPEED_WEIGHT: f64 = 2.0;
/// Lowest height at which a reserve is kept, m (or τ_360 when that is higher: Parafoil 2's last
/// turn takes ~290 m, and spending a reserve below it cost P2 1 m of mean on seed 3).
pub const RESERVE_FLOOR_M: f64 = 30.0;
/// A reserve below this is none, m (no plan for less).
pub const RESERVE_MIN_M: f64 = 2.0;
/// The least altitude margin η a reserve may leave the plan: a target in reach stays in reach
/// (seed 3, 0 / 0.1 / 0.25: p1-all lat+lon 2.86 / 2.91 / 2.96 m, p1-wind 1.22 / 1.25 / 1.26 m).
pub const RESERVE_ETA_FLOOR: f64 = 0.0;
/// Energy left at the end of the current reference above the reserve wanted now that calls for
/// a replan, m.
pub const RESERVE_SPEND_M: f64 = 2.0;

/// Running maximum of the a priori wind speed at the profile's levels, lowest first: with the
/// wind linear between levels, its speed is convex there, so the maximum below a height is the
/// larger of the levels' below it and the speed at the height itself.
pub(super) fn max_wind_at_levels(wind: &WindProfile) -> Vec<f64> {
    let mut max = 0.0_f64;
    wind.wind_heights()
        .iter()
        .map(|&h| {
            max = max.max(wind.wind(h).length());
            max
        })
        .collect()
}

impl PaperGuidance {
    /// The strongest a priori wind between the ground and `h`, m/s.
    fn max_wind_below(&self, h: f64) -> f64 {
        let heights = self.wind.wind_heights();
        let below = heights.partition_point(|&z| z <= h);
        let levels = if below == 0 {
            0.0
        } else {
            self.max_wind_at_levels[below - 1]
        };
        levels.max(self.wind.wind(h).length())
    }

    /// Δ at height `h` with energy height `tau_f` and the altitude margin `margin` of the start
    /// for it (module docs; no margin, no reserve); 0 without
    /// [`Additions::strong_wind_reserve`].
    pub(super) fn strong_wind_reserve(&self, h: f64, tau_f: f64, margin: Option<&Margin>) -> f64 {
        if !self.additions.strong_wind_reserve {
            return 0.0;
        }
        let perf = &self.planner.performance;
        let floor = RESERVE_FLOOR_M.max(perf.tau_360());
        let v = perf.straight_airspeed * libm::cos(perf.glide_angle(0.0));
        if !(h > floor && v > 0.0) || self.max_wind_below(h) < STRONG_WIND_RATIO * v {
            return 0.0;
        }
        let (a, s) = self.performance_factors;
        let factors = FACTOR_SPEED_WEIGHT * v * (libm::fabs(a - 1.0) + libm::fabs(s - 1.0));
        let error = self.booked_wind_error().length() + factors;
        // Only what the energy height affords: η of the plan made for τ_f − Δ is η − Δ / τ_360
        // (eq. 65), kept at RESERVE_ETA_FLOOR or above (a plan pushed below zero would be the
        // short Dubins or homing plan, and the heading relaxation, the reserve is there to
        // avoid); none for energy management, whose loiter burns the excess anyway.
        let Some(margin) = margin else {
            return 0.0;
        };
        if margin.eta.is_nan() || margin.eta > self.settings.energy_management_margin {
            return 0.0;
        }
        let affordable = (margin.eta - RESERVE_ETA_FLOOR) * margin.tau_360;
        let reserve = (RESERVE_GAIN * error / v * (h - floor))
            .min(0.5 * tau_f)
            .min(affordable);
        if reserve >= RESERVE_MIN_M {
            reserve
        } else {
            0.0
        }
    }

    /// Whether the current plan keeps more than [`RESERVE_SPEND_M`] of energy beyond the
    /// reserve wanted at height `h` (energy height `energy`, altitude margin `margin`): as the
    /// canopy descends, or when its margin falls and the reserve is needed as height.
    pub(super) fn reserve_to_spend(&self, h: f64, energy: f64, margin: Option<&Margin>) -> bool {
        self.plan_reserve > RESERVE_SPEND_M
            && self.plan.kind != PlanKind::EnergyManagement
            && self.plan_reserve - self.strong_wind_reserve(h, energy, margin) > RESERVE_SPEND_M
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::guidance::paper::PaperGuidanceConfig;
    use crate::guidance::variant::{Additions, PaperSettings};
    use crate::planning::dubins::Config;
    use crate::scenario::canopy::Preset;
    use crate::wind::profile::WindLevel;
    use glam::DVec2;

    /// Toward-vectors at 0, 100, 200 and 400 m: speeds 4, 11, 6 and 7 m/s.
    fn peaked_profile() -> WindProfile {
        let level = |h: f64, north: f64, east: f64| WindLevel {
            height_agl: h,
            toward: DVec2::new(north, east),
        };
        WindProfile::new(
            vec![
                level(0.0, 4.0, 0.0),
                level(100.0, 0.0, 11.0),
                level(200.0, 6.0, 0.0),
                level(400.0, 0.0, 7.0),
            ],
            Vec::new(),
            0.0,
        )
        .unwrap()
    }

    fn guidance(wind: WindProfile, on: bool) -> PaperGuidance {
        let mut additions = Additions::ADAPTIVE;
        additions.strong_wind_reserve = on;
        PaperGuidance::new(PaperGuidanceConfig {
            canopy: Preset::Parafoil1.canopy(),
            wind,
            final_heading: 0.0,
            settings: PaperSettings::with_additions(additions),
            longitudinal_control: true,
        })
        .unwrap()
    }

    #[test]
    fn the_strongest_wind_below_is_the_levels_or_the_height_itself() {
        let wind = peaked_profile();
        assert_eq!(max_wind_at_levels(&wind), vec![4.0, 11.0, 11.0, 11.0]);
        let g = guidance(wind.clone(), true);
        assert_eq!(g.max_wind_below(0.0), 4.0);
        // Halfway to the 100 m level: |(2, 5.5)|, above the ground's 4 m/s.
        let mid = libm::hypot(2.0, 5.5);
        assert!((g.max_wind_below(50.0) - mid).abs() < 1e-12);
        // Above 100 m the 11 m/s level holds it; a dense scan of the profile agrees everywhere.
        for i in 0..=100 {
            let h = 5.0 * i as f64;
            let scan = (0..=i * 50)
                .map(|j| wind.wind(0.1 * j as f64).length())
                .fold(0.0, f64::max);
            assert!((g.max_wind_below(h) - scan).abs() < 1e-9, "{h}");
        }
    }

    /// A start from which the plan for `tau_f` has margin η with P1 in `g`'s planning
    /// performance: τ_f = τ_min + η τ_360 of a start 250 m south-west heading north.
    fn margin_with_eta(g: &PaperGuidance, eta: f64) -> (Margin, f64) {
        let start = Config {
            x: -250.0,
            y: -120.0,
            psi: 0.0,
        };
        let m = g.planner.margin(start, 300.0).unwrap();
        let tau_f = m.tau_min + eta * m.tau_360;
        let m = g.planner.margin(start, tau_f).unwrap();
        assert!((m.eta - eta).abs() < 1e-9);
        (m, tau_f)
    }

    #[test]
    fn the_reserve_is_the_gain_of_the_model_errors_cost_in_a_strong_wind_only() {
        // P1 (V_h ≈ 8.4 m/s) in 11 m/s somewhere below 100 m.
        let mut g = guidance(peaked_profile(), true);
        g.set_planning_performance(300.0);
        let (ample, _) = margin_with_eta(&g, 3.0);
        let m = Some(&ample);
        // No model error found: no reserve.
        assert_eq!(g.strong_wind_reserve(300.0, 290.0, m), 0.0);
        // Airspeed 4 % and sink rate 2 % off: U = 2 V_h (0.04 + 0.02).
        g.performance_factors = (1.04, 0.98);
        let perf = g.planner.performance;
        let v = perf.straight_airspeed * libm::cos(perf.glide_angle(0.0));
        let floor = RESERVE_FLOOR_M.max(perf.tau_360());
        let u = FACTOR_SPEED_WEIGHT * v * 0.06;
        let expected = RESERVE_GAIN * u / v * (300.0 - floor);
        assert!(expected > RESERVE_MIN_M, "{expected}");
        assert!((g.strong_wind_reserve(300.0, 290.0, m) - expected).abs() < 1e-9);
        // At most half the energy height; none at or below the floor, none below the minimum.
        assert_eq!(g.strong_wind_reserve(300.0, 6.0, m), 3.0);
        assert_eq!(g.strong_wind_reserve(floor, floor, m), 0.0);
        let just_above = floor + 0.5 * RESERVE_MIN_M / (RESERVE_GAIN * u / v);
        assert_eq!(g.strong_wind_reserve(just_above, just_above, m), 0.0);
        // Only what η affords (a plan in reach stays in reach), none without a margin, none
        // for energy management.
        let (tight, tau_f) = margin_with_eta(&g, 0.05);
        let affordable = (0.05 - RESERVE_ETA_FLOOR) * tight.tau_360;
        assert!(
            affordable > RESERVE_MIN_M && affordable < expected,
            "{affordable}"
        );
        let capped = g.strong_wind_reserve(300.0, tau_f, Some(&tight));
        assert!(
            (capped - affordable).abs() < 1e-9,
            "{capped} vs {affordable}"
        );
        let (out_of_reach, _) = margin_with_eta(&g, -0.1);
        assert_eq!(
            g.strong_wind_reserve(300.0, 290.0, Some(&out_of_reach)),
            0.0
        );
        assert_eq!(g.strong_wind_reserve(300.0, 290.0, None), 0.0);
        let (loiter, _) = margin_with_eta(&g, 6.0);
        assert_eq!(g.strong_wind_reserve(300.0, 290.0, Some(&loiter)), 0.0);
        // The switch off: none.
        let mut off = guidance(peaked_profile(), false);
        off.set_planning_performance(300.0);
        off.performance_factors = (1.04, 0.98);
        assert_eq!(off.strong_wind_reserve(300.0, 290.0, m), 0.0);
        // A light wind below, a strong one above: at 150 m (over the floor) the strongest
        // wind below is 0.7 V_h, so none; at 300 m, with 1.2 V_h at 250 m below it, the reserve.
        let level = |h: f64, speed: f64| WindLevel {
            height_agl: h,
            toward: DVec2::new(speed, 0.0),
        };
        let layered = WindProfile::new(
            vec![
                level(0.0, 0.7 * v),
                level(200.0, 0.7 * v),
                level(250.0, 1.2 * v),
            ],
            Vec::new(),
            0.0,
        )
        .unwrap();
        let mut high = guidance(layered, true);
        high.set_planning_performance(300.0);
        high.performance_factors = (1.04, 0.98);
        assert!(150.0 > floor);
        assert_eq!(high.strong_wind_reserve(150.0, 150.0, m), 0.0);
        assert!(high.strong_wind_reserve(300.0, 290.0, m) > RESERVE_MIN_M);
    }

    #[test]
    fn a_plan_with_more_reserve_than_wanted_now_is_due_for_a_replan() {
        let mut g = guidance(peaked_profile(), true);
        g.set_planning_performance(300.0);
        g.performance_factors = (1.04, 0.98);
        let (ample, _) = margin_with_eta(&g, 3.0);
        let m = Some(&ample);
        let now = g.strong_wind_reserve(200.0, 195.0, m);
        assert!(now > RESERVE_MIN_M);
        g.plan_reserve = now + 0.5 * RESERVE_SPEND_M;
        assert!(!g.reserve_to_spend(200.0, 195.0, m));
        g.plan_reserve = now + 2.0 * RESERVE_SPEND_M;
        assert!(g.reserve_to_spend(200.0, 195.0, m));
        // The margin has fallen: the reserve is wanted as height.
        let (tight, _) = margin_with_eta(&g, 0.0);
        g.plan_reserve = now;
        assert!(g.reserve_to_spend(200.0, 195.0, Some(&tight)));
        // An energy-management plan spends its excess in its loiter, not in replans.
        g.plan.kind = PlanKind::EnergyManagement;
        assert!(!g.reserve_to_spend(200.0, 195.0, Some(&tight)));
        // A plan made without a reserve is never due on its account.
        g.plan.kind = PlanKind::MinimumControlEnergy;
        g.plan_reserve = 0.0;
        assert!(!g.reserve_to_spend(200.0, 195.0, m));
    }
}
