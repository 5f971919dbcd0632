//! The paper guidance's own configuration: its Sec. IV/VI settings and one named switch per
//! departure from the published algorithm, so that `paper` (every switch off) is the algorithm
//! of Secs. IV–VI and `adaptive` (every switch on) is ours. The scenario layer maps its JSON
//! document onto these types (`crate::api`); the guidance never sees the document.
//!
//! Readings the paper forces on us (kept in both variants, each stated where it is made):
//! - Tracking gains (Sec. V gives none): the rule in [`crate::guidance::tracking`]; with eq. 102
//!   the damping is lowered so that the steady cross-track offset eq. 102 leaves under the
//!   paper's wind-error bound is bounded ([`crate::guidance::tracking::TrackingGains`]).
//! - Bank command limit: the full ψ̇max of Table 2 (Sec. VI plans at 80 % "to allow sufficient
//!   control margin for the tracking controller", so the controller may use the rest).
//! - Longitudinal sign: ε = −k e_a with our brake model's direction (Sec. V, eq. 104 and
//!   `crate::model::aero`).
//! - Planning density: the density halfway down (Sec. II gives V_G(ρ) but not the ρ to plan at).
//! - Reference indexing by τ = height lost (Sec. II.B); the target configuration at τ_f.

use crate::error::{check_range, Error, Result};
use crate::planning::final_glide::FINAL_GLIDE_TIME_CONSTANTS;
use crate::planning::hybrid::{short_dubins_window, Planner, STRETCHED_DUBINS_MARGIN};

/// One switch per departure of `adaptive` from the published algorithm (README, "Departures
/// from the paper"). `false` everywhere is the paper ([`Additions::PAPER`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Additions {
    /// Estimate the wind error W̃ (eq. 36) from the measured ground velocity (60 s low-pass)
    /// and book it ahead into the wind-fixed position of eq. 30 (paper: a priori wind only).
    pub wind_error_estimate: bool,
    /// With lateral control only, replan at the rate limit (0.2 Hz) while more than τ_360 of
    /// height is left (paper: replan only on the 10 m tracking-error threshold, Sec. VI).
    pub periodic_replanning: bool,
    /// When a plan would be homing (η < 0), give up the final heading for one the planner can
    /// still fly (paper Sec. IV step 4d: track directly toward the target).
    pub final_heading_relaxation: bool,
    /// Cross-track rate from eq. 101 on the measured ground velocity (paper: eq. 102, the
    /// equilibrium-glide estimate, no velocity measurement).
    pub measured_cross_track_rate: bool,
    /// Modified Dubins also tries the short-middle branch of LRL/RLR after the six words
    /// (paper Sec. III.F: the six words only).
    pub short_middle_ccc: bool,
    /// Minimum-control-energy plans prefer the winding that stays nearest the target (paper
    /// Sec. III.D–E: the least control energy).
    pub stay_near_min_energy: bool,
    /// Bank feed-forward at the current density and τ_σ ahead along the reference (paper
    /// eq. 103: σ* of the reference as planned).
    pub bank_feed_forward: bool,
    /// Plan and index the reference in energy height h + ΔV²/2g (paper: τ = height).
    pub energy_height: bool,
    /// η's τ_360 at the planning limit (80 % of ψ̇max) instead of eq. 65's "one full turn at
    /// maximum turn rate" (ψ̇max of Table 2).
    pub eta_at_planning_rate: bool,
    /// With [`Additions::wind_error_estimate`]: book the estimate over the whole remaining
    /// descent (eq. 30's drift integral for a wind error that persists), not at most τ_360's;
    /// the booked estimate follows the estimate no faster than moves the booked position at V0.
    pub wind_error_full_horizon: bool,
    /// With [`Additions::wind_error_estimate`]: estimate W̃ with the Kalman filter of
    /// [`crate::guidance::wind_estimate`] (W̃, the airspeed factor and the navigation's two angle
    /// errors), not the 60 s low-pass.
    pub wind_error_kalman: bool,
    /// With [`Additions::final_heading_relaxation`]: try the reachable final headings nearest
    /// the required one first (otherwise: most η first, which in a strong wind is often
    /// downwind).
    pub relaxation_nearest_heading: bool,
    /// With [`Additions::wind_error_kalman`] and [`Additions::wind_error_full_horizon`]: book
    /// an estimate smaller than [`WIND_ERROR_GATE_SIGMAS`] times the filter's own 1σ only in
    /// proportion to its size over that (W̃ |W̃| / (2σ)), an estimate that large in full; else
    /// every estimate in full, which with no wind error books the navigation's noise over the
    /// whole descent.
    pub wind_error_gate: bool,
    /// With [`Additions::measured_cross_track_rate`] and [`Additions::wind_error_kalman`]: the
    /// cross-track rate from eq. 101 (measured ground velocity) only while the wind-error
    /// estimate is at least [`WIND_ERROR_GATE_SIGMAS`] of the filter's σ, else eq. 102 (the
    /// paper's): with no wind error to take out, the GPS velocity's noise and latency only add
    /// noise to the rate.
    pub cross_track_rate_gate: bool,
    /// In the last seconds, keep the heading the canopy would land on within
    /// [`crate::guidance::landing_fence::LANDING_HEADING_LIMIT`] of the required final heading
    /// (a bank that would carry it further is cut back, one that would bring it back is
    /// commanded; [`crate::guidance::landing_fence`]); else the tracker's or homing's bank
    /// whatever the heading it lands on (paper Sec. IV step 4d homes when η < 0).
    pub landing_heading_fence: bool,
    /// With [`Additions::stay_near_min_energy`] and [`Additions::wind_error_kalman`]: after
    /// [`STAY_NEAR_LEARNING_S`] of flight, plan the stay-near winding only while the filter finds
    /// a wind or airspeed error (at least [`WIND_ERROR_GATE_SIGMAS`] of its σ), else the
    /// least-energy one (the paper's); else the stay-near winding throughout. The stay-near
    /// winding is a hedge against errors the plan does not know; with none found it costs.
    pub stay_near_gate: bool,
    /// With [`Additions::wind_error_kalman`] (and so [`Additions::wind_error_estimate`]): the
    /// filter's vertical channel estimates the canopy's sink-rate factor from the measured
    /// heights (its prior coupled to the airspeed factor, [`crate::guidance::wind_estimate`]),
    /// and each plan is made with the canopy it finds (`Performance::scaled`: the drift of
    /// eq. 30 over the time to go it gives, the glide and the turn radius), in proportion while
    /// the sink-rate factor is within 2σ ([`WIND_ERROR_GATE_SIGMAS`]), nominal for the first
    /// [`PERFORMANCE_LEARNING_S`]; a change of more than 1 % replans while a full turn's height
    /// is left. Else the nominal canopy throughout (the paper).
    pub performance_estimate: bool,
    /// With [`Additions::cross_track_rate_gate`] (and so eq. 101 and the filter, which needs
    /// [`Additions::wind_error_estimate`]): instead of switching from eq. 102 to eq. 101 when the
    /// wind-error estimate reaches [`WIND_ERROR_GATE_SIGMAS`] of the filter's σ, weigh them by
    /// how significant the model error the filter finds is, w = min(1, max(|W̃| / 2σ,
    /// |s| / 2σ_s)) (the wind error's and the airspeed factor's: a significant airspeed factor
    /// alone gives w = 1 where the gate stays closed; the proportional rule is
    /// [`Additions::wind_error_gate`]'s), and the damping ζ with the same weight, from eq. 102's
    /// (lowered to bound its steady offset, [`crate::guidance::tracking`]) to eq. 101's 0.8; the
    /// bank's response to the measured velocity is then w·k_d(w). Else the gate switches the rate alone and ζ stays 0.8 on the cycles eq. 102 gives
    /// the rate, though there the navigation's heading error (Table 3's 2°) enters the rate as
    /// V δψ and the bank through k_d.
    pub cross_track_rate_blend: bool,
    /// When η is just below zero (−[`crate::planning::hybrid::SHORT_DUBINS_MARGIN`] ≤ η < 0
    /// with brake, at most a fifth of a full turn's altitude missing; a twentieth,
    /// [`crate::planning::hybrid::SHORT_DUBINS_MARGIN_LATERAL`], with lateral control only), fly the least-altitude Dubins path
    /// onto the required final heading with its τ compressed onto the altitude left
    /// ([`crate::planning::hybrid::PlanKind::ShortDubins`]): the canopy lands a few metres short,
    /// into the wind, and with brake the along-track control makes part of it good. Else such a
    /// plan homes (paper Sec. IV step 4d) and, with [`Additions::final_heading_relaxation`],
    /// gives up the final heading for one still in reach, landing on the target but off the
    /// wind.
    pub short_dubins_approach: bool,
    /// Below [`LATE_PLAN_HOLD_TURNS`] of a full turn's height (τ_360), a new plan that would be
    /// homing is not adopted: the canopy keeps flying the plan it has, which ends on the target
    /// at its final heading (the required one unless relaxed; the paper keeps the last good trajectory only when
    /// planning fails, Sec. IV, and homes when η < 0, step 4d). So near the ground a tracking
    /// error over the threshold, or a reference used up, no longer turns the canopy straight at
    /// the target across the wind.
    pub late_plan_hold: bool,
    /// With brake (lateral-longitudinal control): pull full brake a few seconds above the
    /// ground, at a height within [`crate::model::flare::FLARE_WINDOW`] of
    /// [`crate::model::flare::flare_height`] timed so that the float ends on the target, and
    /// plan every path to end at the flare height, short of the target by the float
    /// (`guidance/paper/flare.rs`); else the tracker's brake to touchdown (the paper has no
    /// flare). With lateral control only the brake is not the guidance's and there is no flare.
    pub landing_flare: bool,
    /// Where for 0 ≤ η ≤ 5 modified Dubins finds no radius and minimum control energy does not
    /// converge, and the altitude left is at most 1 + [`crate::planning::hybrid::STRETCHED_DUBINS_MARGIN`]
    /// times the least-altitude path's, fly that path with its τ stretched onto the altitude
    /// left ([`crate::planning::hybrid::PlanKind::StretchedDubins`]); else the last good plan
    /// is kept (Sec. IV) and tried again at the next replan.
    pub stretched_dubins_fallback: bool,
    /// With [`Additions::landing_heading_fence`] and brake (lateral-longitudinal control): the
    /// fence's miss budget is the larger of
    /// [`crate::guidance::landing_fence::LANDING_FENCE_MISS_BUDGET`] and
    /// [`crate::guidance::landing_fence::LANDING_FENCE_BUDGET_RADII`] turn radii at the
    /// planning limit, instead of the fixed metres alone: a large canopy turns slowly, so the
    /// fence's window is long and the same correction costs more metres (V δ t / 2).
    pub landing_fence_radius_budget: bool,
    /// With lateral control only: every plan but homing and energy management ends
    /// [`crate::planning::final_glide::FINAL_GLIDE_TIME_CONSTANTS`] (1.5) bank time constants of
    /// straight glide above the ground, short of the target by that glide, and the reference
    /// runs wings level along the final heading from there ([`crate::planning::final_glide`]);
    /// replans stop at its height. Else every plan ends in its turn onto the final heading at
    /// the target (Sec. III.B), so the canopy touches down banked. With brake the flare
    /// ([`Additions::landing_flare`]) ends the plans in its own straight float.
    pub lateral_final_glide: bool,
    /// Add the drift the plan's turns take off eq. 30's to the wind-fixed position, over the
    /// reference still ahead ([`crate::guidance::paper`]'s `turn_drift.rs`: a banked canopy
    /// sinks faster, so it spends less time, and drifts less, over the same height). Else eq.
    /// 30 alone, whose straight-glide time to go makes the canopy land upwind of the target
    /// after its turns, by metres in a strong wind.
    pub turn_drift: bool,
    /// While the a priori wind below the canopy reaches 90 % of its horizontal airspeed, plan
    /// for τ_f less a reserve sized to the model error the filter finds, and spend it in
    /// replans as the canopy descends ([`crate::guidance::paper`]'s `reserve.rs`): into such a
    /// wind a plan that turns out short cannot be made good (the brake has no along-track
    /// authority, the canopy hovers downwind), one that turns out long can. Else every plan
    /// spends all the energy height (Sec. III.C).
    pub strong_wind_reserve: bool,
}

/// The flight time before which [`Additions::stay_near_gate`] keeps the stay-near winding
/// whatever the filter says, s: the plan made at release must hedge before the filter knows
/// (it has 85 % of a step in W̃ after 10 s; the airspeed factor needs turns). Chosen on seed 3
/// of the experiment among 10, 20, 30 and 40 s: 30 s kept every cell with a wind error within
/// 0.01 m of the ungated mean and took p1-navigation lateral-only 2.45 → 2.32 m, p1-mass
/// lateral-only 3.35 → 3.23 m; 10 s cost P2 0.4–1.0 m, 40 s lost the lat+lon gains.
pub const STAY_NEAR_LEARNING_S: f64 = 30.0;

/// The time from the filter's first update (the first guidance cycle after release) before
/// which [`Additions::performance_estimate`] plans with the nominal canopy, s: the first seconds of the vertical channel see the release and the first plan's
/// bank and brake swings, whose height-for-speed exchanges the equilibrium model of the
/// prediction does not know (a 1,500 m drop with a 0.2 V0 wind error read a 7 % sink error
/// after 5 s, planned with it and ran 127 m off its reference: tests/closed_loop.rs, seed 6).
/// Chosen on seed 3 of the experiment among 0, 10 and 20 s: 10 s cost no cell more than
/// 0.2 m of mean miss (p1-all lat+lon 2.89 → 3.10 m; P2 lat+lon 10.35 → 10.24 m); 20 s cost
/// p1-all lateral-only 0.5 m.
pub const PERFORMANCE_LEARNING_S: f64 = 10.0;

/// The height below which [`Additions::late_plan_hold`] keeps the current plan rather than
/// adopt a homing one, in full turns' heights (τ_360 at the planning limit): half a turn's, where
/// a homing plan can no longer be turned onto the wind before touchdown. Chosen on seed 3 of the
/// experiment among 0.25, 0.5 and 1 (τ_360 ≈ 380 m for Parafoil 2 and 66 m for Parafoil 1, so
/// the hold acts below about 190 m and 33 m): P2 lat+lon 10.44 m → 9.71 / 9.65 /
/// 9.65 m with the share of landings more than 30° off the wind 3.8 % → 2.1 / 0.8 / 0.7 %;
/// lateral-only 21.3 m → 20.8 / 20.9 / 22.1 m; every P1 cell within 0.01 m at 0.5.
pub const LATE_PLAN_HOLD_TURNS: f64 = 0.5;

/// Size of [`Additions::wind_error_gate`]'s gate in the filter's standard deviations.
pub const WIND_ERROR_GATE_SIGMAS: f64 = 2.0;

impl Additions {
    /// Sets `planner`'s plan kinds beyond the paper's as these additions say: the short Dubins
    /// plan just out of reach ([`Additions::short_dubins_approach`], its window by
    /// `longitudinal_control`) and the stretched one where nothing else plans
    /// ([`Additions::stretched_dubins_fallback`]), and with lateral control only the final
    /// glide ([`Additions::lateral_final_glide`], its time from the canopy's
    /// `bank_time_constant`, s). The guidance and `plan()` both call it.
    pub fn set_planner_kinds(
        &self,
        planner: &mut Planner,
        longitudinal_control: bool,
        bank_time_constant: f64,
    ) {
        planner.short_dubins = self
            .short_dubins_approach
            .then(|| short_dubins_window(longitudinal_control));
        planner.stretched_dubins = self
            .stretched_dubins_fallback
            .then_some(STRETCHED_DUBINS_MARGIN);
        planner.final_glide_s = (self.lateral_final_glide && !longitudinal_control)
            .then_some(FINAL_GLIDE_TIME_CONSTANTS * bank_time_constant);
    }

    /// The published algorithm: every addition off.
    pub const PAPER: Additions = Additions {
        wind_error_estimate: false,
        periodic_replanning: false,
        final_heading_relaxation: false,
        measured_cross_track_rate: false,
        short_middle_ccc: false,
        stay_near_min_energy: false,
        bank_feed_forward: false,
        energy_height: false,
        eta_at_planning_rate: false,
        wind_error_full_horizon: false,
        wind_error_kalman: false,
        relaxation_nearest_heading: false,
        wind_error_gate: false,
        cross_track_rate_gate: false,
        landing_heading_fence: false,
        stay_near_gate: false,
        performance_estimate: false,
        cross_track_rate_blend: false,
        short_dubins_approach: false,
        late_plan_hold: false,
        landing_flare: false,
        stretched_dubins_fallback: false,
        landing_fence_radius_budget: false,
        lateral_final_glide: false,
        turn_drift: false,
        strong_wind_reserve: false,
    };

    /// Ours: every addition on.
    pub const ADAPTIVE: Additions = Additions {
        wind_error_estimate: true,
        periodic_replanning: true,
        final_heading_relaxation: true,
        measured_cross_track_rate: true,
        short_middle_ccc: true,
        stay_near_min_energy: true,
        bank_feed_forward: true,
        energy_height: true,
        eta_at_planning_rate: true,
        wind_error_full_horizon: true,
        wind_error_kalman: true,
        relaxation_nearest_heading: true,
        wind_error_gate: true,
        cross_track_rate_gate: true,
        landing_heading_fence: true,
        stay_near_gate: true,
        performance_estimate: true,
        cross_track_rate_blend: true,
        short_dubins_approach: true,
        late_plan_hold: true,
        landing_flare: true,
        stretched_dubins_fallback: true,
        landing_fence_radius_budget: true,
        lateral_final_glide: true,
        turn_drift: true,
        strong_wind_reserve: true,
    };

    /// The switches' names (as in the scenario's `guidance_options`), in declaration order.
    pub const NAMES: [&'static str; 26] = [
        "wind_error_estimate",
        "periodic_replanning",
        "final_heading_relaxation",
        "measured_cross_track_rate",
        "short_middle_ccc",
        "stay_near_min_energy",
        "bank_feed_forward",
        "energy_height",
        "eta_at_planning_rate",
        "wind_error_full_horizon",
        "wind_error_kalman",
        "relaxation_nearest_heading",
        "wind_error_gate",
        "cross_track_rate_gate",
        "landing_heading_fence",
        "stay_near_gate",
        "performance_estimate",
        "cross_track_rate_blend",
        "short_dubins_approach",
        "late_plan_hold",
        "landing_flare",
        "stretched_dubins_fallback",
        "landing_fence_radius_budget",
        "lateral_final_glide",
        "turn_drift",
        "strong_wind_reserve",
    ];

    /// The switch named `name` (one of [`Additions::NAMES`]), for reading and setting it.
    pub fn switch_mut(&mut self, name: &str) -> Result<&mut bool> {
        Ok(match name {
            "wind_error_estimate" => &mut self.wind_error_estimate,
            "periodic_replanning" => &mut self.periodic_replanning,
            "final_heading_relaxation" => &mut self.final_heading_relaxation,
            "measured_cross_track_rate" => &mut self.measured_cross_track_rate,
            "short_middle_ccc" => &mut self.short_middle_ccc,
            "stay_near_min_energy" => &mut self.stay_near_min_energy,
            "bank_feed_forward" => &mut self.bank_feed_forward,
            "energy_height" => &mut self.energy_height,
            "eta_at_planning_rate" => &mut self.eta_at_planning_rate,
            "wind_error_full_horizon" => &mut self.wind_error_full_horizon,
            "wind_error_kalman" => &mut self.wind_error_kalman,
            "relaxation_nearest_heading" => &mut self.relaxation_nearest_heading,
            "wind_error_gate" => &mut self.wind_error_gate,
            "cross_track_rate_gate" => &mut self.cross_track_rate_gate,
            "landing_heading_fence" => &mut self.landing_heading_fence,
            "stay_near_gate" => &mut self.stay_near_gate,
            "performance_estimate" => &mut self.performance_estimate,
            "cross_track_rate_blend" => &mut self.cross_track_rate_blend,
            "short_dubins_approach" => &mut self.short_dubins_approach,
            "late_plan_hold" => &mut self.late_plan_hold,
            "landing_flare" => &mut self.landing_flare,
            "stretched_dubins_fallback" => &mut self.stretched_dubins_fallback,
            "landing_fence_radius_budget" => &mut self.landing_fence_radius_budget,
            "lateral_final_glide" => &mut self.lateral_final_glide,
            "turn_drift" => &mut self.turn_drift,
            "strong_wind_reserve" => &mut self.strong_wind_reserve,
            other => {
                return Err(Error::InvalidParameter {
                    field: "guidance_options".into(),
                    message: format!(
                        "unknown guidance option {other:?}; known: {}",
                        Self::NAMES.join(", ")
                    ),
                })
            }
        })
    }

    /// Whether the guidance reads the navigation's ground velocity (Table 3 lists no such
    /// channel; the GPS velocity sensor of `crate::sim::navigation` supplies it).
    pub fn uses_ground_velocity(&self) -> bool {
        self.wind_error_estimate || self.measured_cross_track_rate
    }
}

/// The paper guidance's settings (Sec. IV and VI) and its additions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperSettings {
    /// Above this altitude margin the planner manages energy (Sec. IV: 5).
    pub energy_management_margin: f64,
    /// Above this margin minimum-control-energy paths are planned, below it modified Dubins
    /// (Sec. IV: 1).
    pub min_control_energy_margin: f64,
    /// Replan when the tracking error exceeds this, m (Sec. VI: 10).
    pub replan_threshold_m: f64,
    /// Replan at most this often, Hz (Sec. VI: 0.2).
    pub replan_rate_hz: f64,
    /// Replan every guidance cycle instead (closed-loop guidance, Sec. IV).
    pub replan_every_cycle: bool,
    /// Samples in a planned reference trajectory.
    pub reference_samples: usize,
    /// The departures from the published algorithm.
    pub additions: Additions,
}

impl PaperSettings {
    /// The paper's Sec. IV/VI values with `additions`.
    pub fn with_additions(additions: Additions) -> Self {
        Self {
            energy_management_margin: 5.0,
            min_control_energy_margin: 1.0,
            replan_threshold_m: 10.0,
            replan_rate_hz: 0.2,
            replan_every_cycle: false,
            reference_samples: 400,
            additions,
        }
    }

    /// Validates the settings, naming the field at fault (`options.` as in the scenario).
    pub fn validate(&self) -> Result<()> {
        check_range(
            "options.min_control_energy_margin",
            self.min_control_energy_margin,
            0.0,
            100.0,
        )?;
        check_range(
            "options.energy_management_margin",
            self.energy_management_margin,
            self.min_control_energy_margin,
            1000.0,
        )?;
        check_range(
            "options.replan_threshold_m",
            self.replan_threshold_m,
            0.0,
            1e6,
        )?;
        check_range("options.replan_rate_hz", self.replan_rate_hz, 1e-3, 100.0)?;
        if !(20..=20_000).contains(&self.reference_samples) {
            return Err(Error::InvalidParameter {
                field: "options.reference_samples".into(),
                message: format!("must be 20 to 20000, got {}", self.reference_samples),
            });
        }
        Ok(())
    }
}

/// Which guidance law flies, with the paper guidance's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Law {
    /// The paper's planner and tracking controller (published or with additions).
    Paper(PaperSettings),
    /// Direct homing (baseline).
    Homing,
    /// Jann-style T-approach (baseline).
    TApproach,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_reach_every_switch_once() {
        let mut a = Additions::PAPER;
        for name in Additions::NAMES {
            let s = a.switch_mut(name).unwrap();
            assert!(!*s, "{name} starts off");
            *s = true;
        }
        assert_eq!(a, Additions::ADAPTIVE);
        assert!(a.switch_mut("no_such_switch").is_err());
    }

    #[test]
    fn only_two_switches_read_ground_velocity() {
        assert!(!Additions::PAPER.uses_ground_velocity());
        for name in Additions::NAMES {
            let mut a = Additions::PAPER;
            *a.switch_mut(name).unwrap() = true;
            let expected = matches!(name, "wind_error_estimate" | "measured_cross_track_rate");
            assert_eq!(a.uses_ground_velocity(), expected, "{name}");
        }
    }
}
