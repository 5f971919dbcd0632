//! The paper's guidance (Sec. IV–V): plan with the hybrid planner in the wind-fixed frame, track
//! the reference with the PD/P controller, replan when the tracking error exceeds a threshold (at
//! most at a set rate) or every cycle, and, during energy management, as soon as η ≤ 5.
//!
//! With [`Additions::PAPER`] this is the published algorithm (the readings it forces on us are
//! listed in [`crate::guidance::variant`]). Each addition of `adaptive` is a switch of
//! [`Additions`]; the three that change the loop most, each a rule stated in terms of the
//! canopy's parameters:
//! - **Wind-error estimate** ([`Additions::wind_error_estimate`]). The paper maps the ground
//!   position to the wind-fixed frame with the a priori wind only (eq. 30), so an unknown wind
//!   error W̃ (eq. 36) surfaces as tracking error only as it is flown; in the last turn and the
//!   final approach it can no longer be turned away, and into a strong headwind brake cannot make
//!   it good either. We estimate W̃ from the measured ground velocity (see
//!   `estimate_wind_error`) and book it ahead into the wind-fixed position over the time to
//!   descend min(energy height, τ_360) (see `wind_error_horizon`).
//! - **Lateral control only: replan at the rate limit** ([`Additions::periodic_replanning`]).
//!   Without eq. 104 an along-track error can only be removed by re-planning the path's geometry,
//!   and one below the 10 m threshold stays to touchdown; so with lateral control only the plan is
//!   refreshed at the paper's maximum rate (0.2 Hz; Sec. IV allows replanning at a set rate) while
//!   more than τ_360 of height is left (below that a new path cannot turn an error away, it only
//!   adds turns near the ground).
//! - **Out of reach with the final heading: keep the target**
//!   ([`Additions::final_heading_relaxation`]). When η < 0 the paper homes straight at the
//!   target; with energy to spare that overflies it. Instead, whenever a plan would be homing, the
//!   final heading is given up for one the planner can still fly (the heading-free approach, the
//!   bearing, a 30° grid; at the planning limit, then at the full turn rate) and the hybrid
//!   planner plans again (see `relax_final_heading`, in `paper/relaxation.rs`); homing remains the
//!   fallback.
//!
//! Allocation-free per [`GuidanceLaw::update`] after construction: the two plans (current and
//! scratch) own their buffers and are swapped.

use glam::DVec2;

use crate::error::Result;
use crate::frames::PlanningFrame;
use crate::guidance::landing_fence;
use crate::guidance::tracking::{
    bank_command, longitudinal_command_with_gain, significance_weight, tracking_errors,
    tracking_errors_blended, TrackingErrors, TrackingGains,
};
use crate::guidance::variant::{
    Additions, PaperSettings, STAY_NEAR_LEARNING_S, WIND_ERROR_GATE_SIGMAS,
};
use crate::guidance::wind_estimate::{WindEstimateTuning, WindEstimator};
use crate::guidance::{Command, GuidanceLaw, GuidanceStatus, Navigation, Phase};
use crate::model::aero::Aerodynamics;
use crate::model::canopy::{Canopy, Performance};
use crate::planning::dubins::Config;
use crate::planning::hybrid::{Plan, PlanKind, Planner, Thresholds};
use crate::wind::drift::DriftTable;
use crate::wind::profile::WindProfile;

mod flare;
mod performance;
mod relaxation;
mod replanning;
mod reserve;
mod turn_drift;

/// Below this height no new plan is made: the canopy flies out the last reference.
const MIN_REPLAN_HEIGHT: f64 = 5.0;

/// Least interval between planning attempts while no plan has succeeded yet, s.
const NO_PLAN_RETRY_S: f64 = 1.0;

/// Most planning attempts (every `try_plan`, relaxation candidates included) in one flight: the
/// paper's closed loop replanning every 10 Hz cycle over a 10-minute descent. The replanning
/// rates of the options are bounded per second flown (`scenario::MAX_REPLANS_PER_S`); this
/// bounds a long descent's total. When the attempts left would not last to the ground at the
/// rate asked for, they are spread evenly over the expected time to go (height / straight sink
/// rate), so a flight's planning work is bounded whatever its length; no drop of ten minutes or
/// less at 10 Hz is affected.
pub const MAX_PLAN_ATTEMPTS_PER_FLIGHT: usize = 6_000;

/// Time constant of the wind-error estimate's low-pass filter, s.
pub const WIND_ERROR_TIME: f64 = 60.0;

/// The wind-error estimate is bounded by this fraction of V0 (above the Monte Carlo's 0.2 V0:
/// a bound, not a prior).
pub const WIND_ERROR_BOUND: f64 = 0.3;

/// A change of the estimated airspeed or sink-rate factor larger than this (relative) asks for a
/// new plan ([`Additions::performance_estimate`]).
pub const PERFORMANCE_REPLAN_CHANGE: f64 = 0.01;

/// Everything the paper guidance needs to know before release.
#[derive(Debug, Clone)]
pub struct PaperGuidanceConfig {
    /// The canopy as known (nominal parameters).
    pub canopy: Canopy,
    /// The a priori wind profile.
    pub wind: WindProfile,
    /// Required final heading, radians (ground frame).
    pub final_heading: f64,
    /// Thresholds, replanning, sample counts and the additions to the paper.
    pub settings: PaperSettings,
    /// Longitudinal control available.
    pub longitudinal_control: bool,
}

/// The paper guidance as a stepping object.
#[derive(Debug, Clone)]
pub struct PaperGuidance {
    canopy: Canopy,
    wind: WindProfile,
    drift: DriftTable,
    frame: PlanningFrame,
    settings: PaperSettings,
    additions: Additions,
    longitudinal_control: bool,
    planner: Planner,
    plan: Plan,
    scratch: Plan,
    /// R(τ) at each sample of the plan's reference ([`Additions::turn_drift`],
    /// `paper/turn_drift.rs`); empty without it.
    turn_drift: Vec<DVec2>,
    /// The scratch plan's R(τ).
    scratch_turn_drift: Vec<DVec2>,
    /// Where [`Additions::turn_drift`]'s second plan is made (`paper/turn_drift.rs`).
    settle_plan: Plan,
    has_plan: bool,
    last_plan_time: f64,
    plan_count: usize,
    /// Planning attempts so far (see [`MAX_PLAN_ATTEMPTS_PER_FLIGHT`]).
    plan_attempts: usize,
    gains: TrackingGains,
    /// The gains for eq. 102 (ζ lowered): [`Additions::cross_track_rate_blend`] moves the
    /// damping between these and `gains`.
    equilibrium_gains: TrackingGains,
    max_bank: f64,
    brake_limits: (f64, f64),
    errors: TrackingErrors,
    status: GuidanceStatus,
    /// V_G² at the ground's density (the zero of the energy height).
    ground_airspeed_sq: f64,
    /// The last drift evaluation (height, D(h), integrand at h), continued by one Simpson panel
    /// per cycle instead of a fresh table lookup (five-point quadrature) every cycle.
    drift_cache: Option<(f64, DVec2, DVec2)>,
    /// Estimate of the wind error W̃ (eq. 36), ground frame, m/s.
    wind_error: DVec2,
    /// Time of the previous cycle, s (NaN before the first).
    last_time: f64,
    /// The nominal brake curve (the air velocity the wind estimate subtracts).
    aero: Aerodynamics,
    /// The canopy's bank and brake increment as the guidance expects them: its own commands
    /// through the lags τ_σ, τ_ε of eqs. 7–8.
    bank_estimate: f64,
    brake_estimate: f64,
    last_command: Command,
    /// The wind-error filter ([`Additions::wind_error_kalman`]).
    estimator: WindEstimator,
    /// The estimate as booked, following the estimate at a bounded rate
    /// ([`Additions::wind_error_full_horizon`]).
    booked_wind_error: DVec2,
    /// The required final heading (ground frame, radians), kept when the frame is relaxed.
    required_heading: f64,
    /// The navigation's height at the previous cycle, m (NaN before the first): the vertical
    /// channel of the filter ([`Additions::performance_estimate`]).
    last_height: f64,
    /// Times of the first and the latest wind-error (and vertical) update, s (NaN before).
    first_estimate_time: f64,
    estimate_time: f64,
    /// The (airspeed, sink-rate) factors the current plan was made with (1, 1: nominal).
    performance_factors: (f64, f64),
    /// The landing flare ([`Additions::landing_flare`]; `None`: no flare) and whether it has
    /// started.
    flare: Option<crate::model::flare::FlareTable>,
    flaring: bool,
    /// [`Additions::strong_wind_reserve`]: the running maximum of the a priori wind speed at the
    /// profile's levels (`paper/reserve.rs`), and the reserve the current plan was made with, m.
    max_wind_at_levels: Vec<f64>,
    plan_reserve: f64,
}

impl PaperGuidance {
    /// Builds the guidance (drift table, planner, buffers). Validates the options.
    pub fn new(config: PaperGuidanceConfig) -> Result<Self> {
        config.settings.validate()?;
        let additions = config.settings.additions;
        let canopy = config.canopy;
        let drift = DriftTable::new(&config.wind, &canopy);
        let perf = canopy.performance(config.wind.density(0.0));
        let thresholds = Thresholds {
            energy_management: config.settings.energy_management_margin,
            min_control_energy: config.settings.min_control_energy_margin,
        };
        let samples = config.settings.reference_samples;
        let equilibrium_gains = TrackingGains::for_equilibrium_rate(&canopy, &perf);
        let gains = if additions.measured_cross_track_rate {
            TrackingGains::for_canopy(&canopy, &perf)
        } else {
            equilibrium_gains
        };
        let full = canopy.performance_with_fraction(config.wind.density(0.0), 1.0);
        let mut planner = Planner::new(perf, thresholds, samples);
        planner.short_middle_ccc = additions.short_middle_ccc;
        additions.set_planner_kinds(
            &mut planner,
            config.longitudinal_control,
            canopy.bank_time_constant,
        );
        planner.stay_near_target = additions.stay_near_min_energy;
        if !additions.eta_at_planning_rate {
            planner.margin_tau_360 = Some(full.tau_360());
        }
        let ground_airspeed = canopy.straight_airspeed(config.wind.density(0.0));
        Ok(Self {
            ground_airspeed_sq: ground_airspeed * ground_airspeed,
            drift_cache: None,
            wind_error: DVec2::ZERO,
            last_time: f64::NAN,
            aero: Aerodynamics::for_canopy(&canopy),
            bank_estimate: 0.0,
            brake_estimate: 0.0,
            last_command: Command::default(),
            required_heading: config.final_heading,
            last_height: f64::NAN,
            first_estimate_time: f64::NAN,
            estimate_time: f64::NAN,
            performance_factors: (1.0, 1.0),
            flaring: false,
            flare: flare::flare_table(
                &canopy,
                &config.wind,
                &additions,
                config.longitudinal_control,
            ),
            booked_wind_error: DVec2::ZERO,
            max_wind_at_levels: reserve::max_wind_at_levels(&config.wind),
            plan_reserve: 0.0,
            estimator: WindEstimator::new(WindEstimateTuning::for_airspeed(
                canopy.airspeed,
                WIND_ERROR_BOUND * canopy.airspeed,
            )),
            brake_limits: (
                canopy.min_brake - canopy.trim_brake,
                canopy.max_brake - canopy.trim_brake,
            ),
            max_bank: full.max_bank,
            canopy,
            wind: config.wind,
            drift,
            frame: PlanningFrame::new(config.final_heading),
            settings: config.settings,
            additions,
            longitudinal_control: config.longitudinal_control,
            planner,
            plan: Plan::with_capacity(samples),
            scratch: Plan::with_capacity(samples),
            turn_drift: Vec::with_capacity(samples + 66),
            scratch_turn_drift: Vec::with_capacity(samples + 66),
            settle_plan: Plan::with_capacity(samples),
            has_plan: false,
            last_plan_time: f64::NEG_INFINITY,
            plan_count: 0,
            plan_attempts: 0,
            gains,
            equilibrium_gains,
            errors: TrackingErrors::default(),
            status: GuidanceStatus {
                phase: Phase::Homing,
                altitude_margin: f64::NAN,
                along_track_error: 0.0,
                cross_track_error: 0.0,
            },
        })
    }

    /// The current plan (valid once [`PaperGuidance::plan_count`] > 0).
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// How many plans have been made so far (changes when a new plan is adopted).
    pub fn plan_count(&self) -> usize {
        self.plan_count
    }

    /// The planning frame (rotation by the final heading; by the adopted one once the
    /// final heading has been given up, see the module docs).
    pub fn frame(&self) -> &PlanningFrame {
        &self.frame
    }

    /// The drift table of the a priori wind.
    pub fn drift(&self) -> &DriftTable {
        &self.drift
    }

    /// The controller gains in use.
    pub fn gains(&self) -> &TrackingGains {
        &self.gains
    }

    /// The additions to the paper this guidance flies with.
    pub fn additions(&self) -> &Additions {
        &self.additions
    }

    /// The current wind-error estimate W̃ (eq. 36), ground frame, m/s (zero unless
    /// [`Additions::wind_error_estimate`]).
    pub fn wind_error_estimate(&self) -> DVec2 {
        self.wind_error
    }

    /// What the wind-error estimate shifts the wind-fixed position by at height `h`, ground
    /// frame, m: W̃ (as booked, following the estimate at a bounded rate, under
    /// [`Additions::wind_error_full_horizon`], else the current estimate) times the booking
    /// horizon (see `wind_error_horizon`); zero without [`Additions::wind_error_estimate`].
    pub fn wind_error_booking(&self, h: f64) -> DVec2 {
        if !self.additions.wind_error_estimate {
            return DVec2::ZERO;
        }
        let h = h.max(0.0);
        let rho = self.wind.density(h);
        self.booked_wind_error() * self.wind_error_horizon(self.energy_height_at(h, rho), rho)
    }

    /// The wind-error filter's sink-rate factor q (the canopy sinks at (1 + q) × nominal; zero
    /// unless [`Additions::performance_estimate`] feeds its vertical channel).
    pub fn sink_factor_estimate(&self) -> f64 {
        self.estimator.sink_factor()
    }

    /// The wind-error filter's airspeed factor s (the canopy flies at (1 + s) × nominal; zero
    /// unless [`Additions::wind_error_kalman`]).
    pub fn airspeed_factor_estimate(&self) -> f64 {
        self.estimator.airspeed_factor()
    }

    /// The wind-error filter's 1σ per axis (the larger), m/s: what
    /// [`Additions::wind_error_gate`] compares the estimate with (meaningful under
    /// [`Additions::wind_error_kalman`]).
    pub fn wind_error_sigma(&self) -> f64 {
        self.estimator.wind_sigma()
    }

    /// Wind-fixed planning configuration of a navigation fix (Sec. IV step 1).
    pub fn wind_fixed_config(&self, nav: &Navigation) -> Config {
        let h = nav.height.max(0.0);
        let drift = self.drift.drift(h) / self.performance_factors.1;
        self.planning_start(nav, nav.position + drift)
    }

    /// The planning configuration at the wind-fixed position `wind_fixed` with the measured
    /// heading (Sec. IV step 1).
    fn planning_start(&self, nav: &Navigation, wind_fixed: DVec2) -> Config {
        let p = self.frame.to_planning(wind_fixed);
        Config {
            x: p.x,
            y: p.y,
            psi: self.frame.heading_to_planning(nav.heading),
        }
    }

    /// Energy height left, m: the height plus the kinetic energy the straight glide gives back
    /// on the way down, h + (V_G(ρ(h))² − V_G(ρ(0))²) / 2g ([`Additions::energy_height`]; the
    /// paper's τ, the height itself, when off). The planning model flies L/D metres
    /// per metre of height at a constant speed, but the canopy slows as the air thickens and
    /// that kinetic energy buys extra glide (drag work: path length = L/D × energy height lost).
    /// Planning and indexing the reference (τ) in energy height rather than height removes that
    /// steady along-track push, which a P controller would otherwise leave as a residual.
    pub fn energy_height(&self, h: f64) -> f64 {
        self.energy_height_at(h, self.wind.density(h))
    }

    /// [`PaperGuidance::energy_height`] with the density ρ(h) already looked up
    /// (V_G² = V0² ρ_ref / ρ, eq. 20).
    fn energy_height_at(&self, h: f64, rho: f64) -> f64 {
        // With a flare the plans end at its height (`paper/flare.rs`).
        let h = h - self.flare_height();
        if !self.additions.energy_height {
            // The paper's τ: height lost (Sec. II.B).
            return h;
        }
        let v2 = self.canopy.airspeed * self.canopy.airspeed * self.canopy.reference_density / rho;
        h + (v2 - self.ground_airspeed_sq) / (2.0 * crate::frames::GRAVITY)
    }

    /// D(h) of eq. 30 for this cycle: the previous cycle's value continued over the height step by
    /// Simpson's rule on the drift integrand (two integrand evaluations, exact to ~Δh⁵ for the
    /// ~0.4 m steps of a 10 Hz guidance), or the table when there is no previous value or the step
    /// is large (more than 5 m: a jump of the height measurement, a first call).
    fn drift_at(&mut self, h: f64) -> DVec2 {
        const MAX_STEP: f64 = 5.0;
        let top = crate::wind::drift::DRIFT_TOP;
        let d = match self.drift_cache {
            Some((h0, d0, f0)) if (h - h0).abs() <= MAX_STEP && h > 0.0 && h0 > 0.0 && h < top => {
                let mid = self.drift.integrand(0.5 * (h + h0));
                let f = self.drift.integrand(h);
                self.drift_cache = Some((h, d0 + (f0 + mid * 4.0 + f) * ((h - h0) / 6.0), f));
                return self.drift_cache.map_or(DVec2::ZERO, |c| c.1);
            }
            _ => self.drift.drift(h),
        };
        self.drift_cache = (h > 0.0 && h < top).then(|| (h, d, self.drift.integrand(h)));
        d
    }

    /// How far ahead the wind-error estimate is booked into the wind-fixed position, s: the
    /// time to descend the rest of the energy height at the straight sink rate (eq. 30's drift
    /// integral of a wind error that persists, [`Additions::wind_error_full_horizon`]), or else
    /// at most the time to descend one full turn's height τ_360. The capped reading: beyond
    /// that horizon the plan still has the lateral authority to absorb the wind error as it
    /// shows up (and the estimate will have changed); within it — the last turn and the final
    /// approach, where a shortfall can only be made good by brake, which into a strong headwind
    /// has none — it has to be known in advance.
    fn wind_error_horizon(&self, energy: f64, rho: f64) -> f64 {
        // The straight sink rate of the canopy the plan is made with (eq. 17 with its factors).
        // Not quite `Performance::scaled`'s (V_G a sin γ' where scaled has V_G a cos γ_G / cos γ'
        // × sin γ'; 0.2 % of the horizon at a 5 % factor): kept so the flights keep their bits.
        let (airspeed, sink_factor) = self.performance_factors;
        let k = self.canopy.glide_slope() * sink_factor / airspeed;
        let sink = self.canopy.straight_airspeed(rho) * airspeed * k / libm::sqrt(1.0 + k * k);
        if sink > 0.0 && sink.is_finite() {
            let reach = if self.additions.wind_error_full_horizon {
                f64::INFINITY
            } else {
                self.planner.performance.tau_360()
            };
            energy.clamp(0.0, reach) / sink
        } else {
            0.0
        }
    }

    /// Updates the wind-error estimate W̃ (eq. 36) from the measured ground velocity: the
    /// measurement less the a priori wind and the air velocity the guidance expects (the nominal
    /// canopy at its own bank and brake commands seen through the lags τ_σ, τ_ε, eqs. 7–8, along
    /// the measured heading), low-passed over [`WIND_ERROR_TIME`] (long against the ~10 s
    /// correlation of the heading and track errors, short against the wind error's own drift)
    /// and bounded by [`WIND_ERROR_BOUND`] × V0. Canopy dispersions land in the estimate too, as
    /// an apparent wind along the heading: booked ahead over the horizon, that is what they
    /// will cost along track. With [`Additions::wind_error_kalman`] the same measurement feeds
    /// the Kalman filter of [`crate::guidance::wind_estimate`] instead, which tells the airspeed
    /// factor and the navigation's angle errors from the wind error and converges within
    /// seconds of release.
    fn estimate_wind_error(&mut self, nav: &Navigation, perf: &Performance, rho: f64, h: f64) {
        let dt = self.since_last_estimate(nav.time);
        self.last_time = nav.time;
        // The height of every cycle, so that a descent rate is always over the cycle's own dt.
        let previous_height = core::mem::replace(&mut self.last_height, nav.height);
        if nav.ground_velocity == DVec2::ZERO || dt <= 0.0 {
            return;
        }
        let c = &self.canopy;
        self.bank_estimate += (self.last_command.bank - self.bank_estimate)
            * (1.0 - libm::exp(-dt / c.bank_time_constant));
        self.brake_estimate += (self.last_command.longitudinal - self.brake_estimate)
            * (1.0 - libm::exp(-dt / c.brake_time_constant));
        let (v, gamma) =
            self.aero
                .equilibrium_glide(c.trim_brake + self.brake_estimate, rho, c.mass, c.area);
        let mut braked = *perf;
        braked.straight_airspeed = v;
        braked.glide_slope = libm::tan(-gamma);
        braked.cos_glide_angle = libm::cos(gamma);
        let speed = braked.airspeed(self.bank_estimate);
        let gamma_bank = braked.glide_angle(self.bank_estimate);
        let horizontal = speed * libm::cos(gamma_bank);
        let descent = (previous_height - nav.height) / dt;
        if self.first_estimate_time.is_nan() {
            self.first_estimate_time = nav.time;
        }
        self.estimate_time = nav.time;
        let (s, co) = libm::sincos(nav.heading);
        let air = DVec2::new(co, s) * horizontal;
        let measured = nav.ground_velocity - self.wind.wind(h) - air;
        if self.additions.wind_error_kalman {
            let propagated = self
                .estimator
                .update(dt, measured, air, nav.ground_velocity);
            if self.additions.performance_estimate && propagated {
                self.estimator
                    .update_sink(dt, descent, -speed * libm::sin(gamma_bank));
            }
            self.wind_error = self.estimator.wind_error();
            return;
        }
        if !(measured.x.is_finite() && measured.y.is_finite()) {
            return;
        }
        self.wind_error += (measured - self.wind_error) * (dt / WIND_ERROR_TIME).min(1.0);
        let bound = WIND_ERROR_BOUND * c.airspeed;
        let size = self.wind_error.length();
        if size > bound {
            self.wind_error *= bound / size;
        }
    }

    /// Seconds from the last wind-error update to `time` (0 before the first).
    fn since_last_estimate(&self, time: f64) -> f64 {
        if self.last_time.is_finite() {
            (time - self.last_time).max(0.0)
        } else {
            0.0
        }
    }

    /// The wind error booked into the wind-fixed position: the slewed one under
    /// [`Additions::wind_error_full_horizon`], else the estimate itself.
    pub(super) fn booked_wind_error(&self) -> DVec2 {
        if self.additions.wind_error_full_horizon {
            self.booked_wind_error
        } else {
            self.wind_error
        }
    }

    /// The estimate the booking follows: under [`Additions::wind_error_gate`] (with the Kalman
    /// filter) one within 2σ of the filter's own uncertainty only in proportion to its size
    /// over 2σ. Booked over the whole descent, 0.2 m/s of navigation noise read as wind moves
    /// the plan by 20 m at 100 s to go; a wind error at the paper's bound (0.2 V0) is several
    /// σ and booked in full.
    fn gated_wind_error(&self) -> DVec2 {
        let estimate = self.wind_error;
        if !(self.additions.wind_error_gate && self.additions.wind_error_kalman) {
            return estimate;
        }
        let gate = self.wind_error_gate_size();
        let size = estimate.length();
        if size < gate {
            estimate * (size / gate)
        } else {
            estimate
        }
    }

    /// Whether eq. 101 may read the measured velocity ([`Additions::cross_track_rate_gate`]):
    /// always without the gate or the filter, else while the estimate is at least 2σ.
    fn wind_error_significant(&self) -> bool {
        !(self.additions.cross_track_rate_gate && self.additions.wind_error_kalman)
            || self
                .estimator
                .wind_error_significant(WIND_ERROR_GATE_SIGMAS)
    }

    /// The weight of eq. 101 in the blended cross-track rate
    /// ([`Additions::cross_track_rate_blend`], [`significance_weight`]); `None` where the blend
    /// does not apply (the switch or one it needs is off: without `wind_error_estimate` the
    /// filter never runs).
    fn cross_track_rate_weight(&self) -> Option<f64> {
        let a = &self.additions;
        (a.cross_track_rate_blend
            && a.cross_track_rate_gate
            && a.measured_cross_track_rate
            && a.wind_error_estimate
            && a.wind_error_kalman)
            .then(|| {
                let e = &self.estimator;
                significance_weight(
                    e.wind_error().length(),
                    e.wind_sigma(),
                    e.airspeed_factor(),
                    e.airspeed_factor_sigma(),
                    WIND_ERROR_GATE_SIGMAS,
                )
            })
    }

    /// Below this size (m/s) a wind-error estimate is not significant: 2σ of the filter's.
    fn wind_error_gate_size(&self) -> f64 {
        WIND_ERROR_GATE_SIGMAS * self.estimator.wind_sigma()
    }
}

impl GuidanceLaw for PaperGuidance {
    fn update(&mut self, nav: &Navigation) -> Command {
        let h = nav.height.max(0.0);
        let rho = self.wind.density(h);
        let wind = self.wind.wind(h);
        let energy = self.energy_height_at(h, rho);
        let horizon = self.booking_horizon(energy, rho);
        if self.additions.wind_error_full_horizon {
            self.slew_booking(nav.time, horizon);
        }
        let (mut wind_fixed, mut start) = self.wind_fixed_start(nav, h, horizon);
        let rate_ok = nav.time - self.last_plan_time >= 1.0 / self.settings.replan_rate_hz - 1e-9;
        // η now (six closed-form word costs: cheap enough for every cycle).
        let margin = self.planner.margin(start, energy).ok();
        let eta = margin.as_ref().map_or(f64::NAN, |m| m.eta);
        // Without a plan yet, a failed attempt is retried at most every NO_PLAN_RETRY_S: a
        // failing attempt can cost far more than a plan (the solver tries every candidate),
        // and every cycle at 100 Hz made a 60 s drop take minutes.
        let retry_ok = nav.time - self.last_plan_time >= NO_PLAN_RETRY_S - 1e-9;
        let mut want = if self.has_plan {
            self.settings.replan_every_cycle
        } else {
            retry_ok
        };
        if self.has_plan && h > self.min_replan_height() && rate_ok {
            let tau = self.plan.tau_f - energy;
            // Tracking error above the threshold, the reference used up, or the end of energy
            // management (the first cycle with η ≤ 5, Sec. IV). With lateral control only,
            // also at the rate limit while a full turn's height is left (module docs).
            let periodic = self.additions.periodic_replanning
                && !self.longitudinal_control
                && h > self.planner.performance.tau_360();
            want |= periodic
                || (self.performance_changed() && h > self.planner.performance.tau_360())
                || self.errors.magnitude() > self.settings.replan_threshold_m
                || self.reserve_to_spend(h, energy, margin.as_ref())
                || tau > self.plan.reference.tau_end()
                || (self.plan.kind == PlanKind::EnergyManagement
                    && eta <= self.settings.energy_management_margin);
        }
        if want
            && (h > self.min_replan_height() || !self.has_plan)
            && self.within_plan_budget(nav, h)
        {
            // A new plan is made with the canopy the filter finds now, from the wind-fixed
            // position that canopy's drift and booking horizon give.
            let kept = self.performance_factors;
            if self.additions.performance_estimate {
                self.performance_factors = self.estimated_factors();
                if self.performance_factors != kept {
                    self.update_flare();
                    (wind_fixed, start) = self.start_for_factors(nav, h, energy, rho);
                }
            }
            if !self.replan(nav, start) && self.performance_factors != kept {
                // The last good trajectory is kept (Sec. IV), and so is the canopy it was
                // planned for.
                self.performance_factors = kept;
                self.update_flare();
                self.set_planning_performance(h);
                (wind_fixed, start) = self.start_for_factors(nav, h, energy, rho);
            }
            if self.additions.final_heading_relaxation {
                if let Some(relaxed) = self.relax_final_heading(nav, start, wind_fixed) {
                    start = relaxed;
                }
            }
        }
        if !self.has_plan {
            return Command::default();
        }
        // τ of the reference: energy height lost since the plan (see `energy_height`).
        let tau = self.plan.tau_f - energy;
        let Some(reference) = self.reference_at(tau) else {
            return Command::default();
        };
        // The reference is geometry (curvature per metre, eq. 77); the bank that flies it depends
        // on the airspeed at the current density (κ ∝ ρ at a given σ), not at the planning
        // density: feed the bank forward at the density the canopy is in now.
        let mut perf = self.planner.performance;
        perf.straight_airspeed = self.canopy.straight_airspeed(rho) * self.performance_factors.0;
        // At most the canopy's full-turn-rate bank: the reference is planned at the density
        // halfway down, and high up (thin air, fast glide) its curvature can need more bank
        // than the canopy can fly, or than eqs. 19–22 allow (σ → 90°: infinite airspeed).
        let bank_here = if self.additions.bank_feed_forward {
            perf.bank_near(reference.curvature, reference.bank)
        } else {
            // Eq. 103's σ*: the reference's own (planning-model) bank.
            reference.bank
        }
        .clamp(-self.max_bank, self.max_bank);
        let (speed, sink) = {
            let (v, gamma) = (perf.airspeed(bank_here), perf.glide_angle(bank_here));
            (v * libm::cos(gamma), -v * libm::sin(gamma))
        };
        // The bank follows its command with the lag τ_σ (eq. 7): command now the curvature the
        // reference asks for τ_σ seconds ahead (τ_σ × sink rate further down in τ), so the canopy's
        // bank arrives on time (the inverse of a first-order lag to first order).
        let reference_bank = if self.additions.bank_feed_forward {
            let lead = self.canopy.bank_time_constant * sink;
            self.reference_at(tau + lead)
                .map_or(bank_here, |r| perf.bank_near(r.curvature, r.bank))
        } else {
            bank_here
        };
        let wind = self.frame.to_planning(wind);
        if self.additions.wind_error_estimate {
            self.estimate_wind_error(nav, &perf, rho, h);
        }
        let wind_error = self.frame.to_planning(self.wind_error);
        // Wind-fixed velocity: measured ground velocity less the a priori wind and the estimated
        // wind error (d/dt of eq. 30), for eq. 101; eq. 102 (`None`) needs no velocity.
        let wind_fixed_velocity = |v: DVec2| self.frame.to_planning(v) - wind - wind_error;
        let position = DVec2::new(start.x, start.y);
        let mut gains = self.gains;
        match self.cross_track_rate_weight() {
            Some(weight) => {
                // No velocity this cycle (or not a number): eq. 102 with its own gains.
                let v = nav.ground_velocity;
                let (velocity, weight) =
                    if v == DVec2::ZERO || !(v.x.is_finite() && v.y.is_finite()) {
                        (DVec2::ZERO, 0.0)
                    } else {
                        (wind_fixed_velocity(v), weight)
                    };
                self.errors = tracking_errors_blended(
                    position, start.psi, &reference, speed, velocity, weight,
                );
                gains = self.gains.blended_damping(&self.equilibrium_gains, weight);
            }
            None => {
                let velocity = (self.additions.measured_cross_track_rate
                    && self.wind_error_significant()
                    && nav.ground_velocity != DVec2::ZERO)
                    .then(|| wind_fixed_velocity(nav.ground_velocity));
                self.errors = tracking_errors(position, start.psi, &reference, speed, velocity);
            }
        }
        let mut bank = bank_command(&gains, reference_bank, &self.errors, self.max_bank);
        if self.additions.landing_heading_fence {
            let off = crate::frames::wrap_pi(nav.heading - self.required_heading);
            let lag = self.canopy.bank_time_constant;
            let in_radii = self.additions.landing_fence_radius_budget && self.longitudinal_control;
            let budget = landing_fence::miss_budget(perf.min_radius, in_radii);
            bank = landing_fence::fenced_bank(bank, off, h, &perf, self.max_bank, lag, budget);
        }
        let longitudinal = if self.longitudinal_control {
            // The a priori wind along the reference heading sets how much distance brake buys.
            let (s, c) = libm::sincos(reference.psi);
            let along_wind = wind.x * c + wind.y * s;
            longitudinal_command_with_gain(
                gains.along_track_gain(along_wind, rho, h),
                &self.errors,
                self.brake_limits.0,
                self.brake_limits.1,
            )
        } else {
            0.0
        };
        let longitudinal = self.flare_brake(nav, h, sink, longitudinal);
        self.status = GuidanceStatus {
            phase: if self.flaring {
                Phase::Flare
            } else {
                Phase::of_plan(self.plan.kind)
            },
            altitude_margin: eta,
            along_track_error: self.errors.along_track,
            cross_track_error: self.errors.cross_track,
        };
        self.last_command = Command { bank, longitudinal };
        Command { bank, longitudinal }
    }

    fn status(&self) -> GuidanceStatus {
        self.status
    }
}
