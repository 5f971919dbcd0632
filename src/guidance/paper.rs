//! The paper's guidance (Sec. IV–V): plan with the hybrid planner in the wind-fixed frame, track
//! the reference with the PD/P controller, replan when the tracking error exceeds a threshold (at
//! most at a set rate) or every cycle, and, during energy management, as soon as η ≤ 5.
//!
//! Allocation-free per [`GuidanceLaw::update`] after construction: the two plans (current and
//! scratch) own their buffers and are swapped.

use glam::DVec2;

use crate::error::Result;
use crate::frames::PlanningFrame;
use crate::guidance::tracking::{
    bank_command, longitudinal_command_with_gain, tracking_errors, TrackingErrors, TrackingGains,
};
use crate::guidance::{Command, GuidanceLaw, GuidanceStatus, Navigation, Phase};
use crate::model::canopy::Canopy;
use crate::planning::dubins::Config;
use crate::planning::hybrid::{Plan, PlanKind, Planner, Thresholds};
use crate::scenario::Options;
use crate::wind::drift::DriftTable;
use crate::wind::profile::WindProfile;

/// Below this height no new plan is made: the canopy flies out the last reference.
const MIN_REPLAN_HEIGHT: f64 = 5.0;

/// Everything the paper guidance needs to know before release.
#[derive(Debug, Clone)]
pub struct PaperGuidanceConfig {
    /// The canopy as known (nominal parameters).
    pub canopy: Canopy,
    /// The a priori wind profile.
    pub wind: WindProfile,
    /// Required final heading, radians (ground frame).
    pub final_heading: f64,
    /// Options (thresholds, replanning, sample counts).
    pub options: Options,
    /// Longitudinal control available.
    pub longitudinal_control: bool,
}

/// Maps a plan kind to the phase reported in records.
pub fn phase_of(kind: PlanKind) -> Phase {
    match kind {
        PlanKind::EnergyManagement => Phase::EnergyManagement,
        PlanKind::MinimumControlEnergy => Phase::MinimumControlEnergy,
        PlanKind::ModifiedDubins => Phase::ModifiedDubins,
        PlanKind::Homing => Phase::Homing,
    }
}

/// The paper guidance as a stepping object.
#[derive(Debug, Clone)]
pub struct PaperGuidance {
    canopy: Canopy,
    wind: WindProfile,
    drift: DriftTable,
    frame: PlanningFrame,
    options: Options,
    longitudinal_control: bool,
    planner: Planner,
    plan: Plan,
    scratch: Plan,
    has_plan: bool,
    last_plan_time: f64,
    plan_count: usize,
    gains: TrackingGains,
    max_bank: f64,
    brake_limits: (f64, f64),
    errors: TrackingErrors,
    status: GuidanceStatus,
}

impl PaperGuidance {
    /// Builds the guidance (drift table, planner, buffers). Validates the options.
    pub fn new(config: PaperGuidanceConfig) -> Result<Self> {
        config.options.validate()?;
        let canopy = config.canopy;
        let drift = DriftTable::new(&config.wind, &canopy);
        let perf = canopy.performance(config.wind.density(0.0));
        let thresholds = Thresholds {
            energy_management: config.options.energy_management_margin,
            min_control_energy: config.options.min_control_energy_margin,
        };
        let samples = config.options.reference_samples;
        let gains = TrackingGains::for_canopy(&canopy, &perf);
        let full = canopy.performance_with_fraction(config.wind.density(0.0), 1.0);
        Ok(Self {
            brake_limits: (
                canopy.min_brake - canopy.trim_brake,
                canopy.max_brake - canopy.trim_brake,
            ),
            max_bank: full.max_bank,
            canopy,
            wind: config.wind,
            drift,
            frame: PlanningFrame::new(config.final_heading),
            options: config.options,
            longitudinal_control: config.longitudinal_control,
            planner: Planner::new(perf, thresholds, samples),
            plan: Plan::with_capacity(samples),
            scratch: Plan::with_capacity(samples),
            has_plan: false,
            last_plan_time: f64::NEG_INFINITY,
            plan_count: 0,
            gains,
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

    /// The planning frame (rotation by the final heading).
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

    /// Wind-fixed planning configuration of a navigation fix (Sec. IV step 1).
    pub fn wind_fixed_config(&self, nav: &Navigation) -> Config {
        let h = nav.height.max(0.0);
        let p = self
            .frame
            .to_planning(self.drift.to_wind_fixed(nav.position, h));
        Config {
            x: p.x,
            y: p.y,
            psi: self.frame.heading_to_planning(nav.heading),
        }
    }

    /// Energy height left, m: the height plus the kinetic energy the straight glide gives back
    /// on the way down, h + (V_G(ρ(h))² − V_G(ρ(0))²) / 2g. The planning model flies L/D metres
    /// per metre of height at a constant speed, but the canopy slows as the air thickens and
    /// that kinetic energy buys extra glide (drag work: path length = L/D × energy height lost).
    /// Planning and indexing the reference (τ) in energy height rather than height removes that
    /// steady along-track push, which a P controller would otherwise leave as a residual.
    pub fn energy_height(&self, h: f64) -> f64 {
        let v = self.canopy.straight_airspeed(self.wind.density(h));
        let v0 = self.canopy.straight_airspeed(self.wind.density(0.0));
        h + (v * v - v0 * v0) / (2.0 * crate::frames::GRAVITY)
    }

    /// Altitude lost along the current plan's reference, m (its τ; energy height, see
    /// [`PaperGuidance::energy_height`]).
    fn tau_now(&self, h: f64) -> f64 {
        self.plan.tau_f - self.energy_height(h)
    }

    /// Plans from `nav` into the scratch plan and adopts it on success.
    fn replan(&mut self, nav: &Navigation, start: Config) -> bool {
        let h = nav.height.max(0.0);
        // Plan with the density halfway down: the mean over what is left to fly.
        self.planner.performance = self.canopy.performance(self.wind.density(0.5 * h));
        let tau_f = self.energy_height(h);
        match self.planner.plan(start, h, tau_f, &mut self.scratch) {
            Ok(()) => {
                core::mem::swap(&mut self.plan, &mut self.scratch);
                self.has_plan = true;
                self.plan_count += 1;
                self.last_plan_time = nav.time;
                true
            }
            Err(_) => {
                // Keep the last good trajectory (Sec. IV); try again after the rate limit.
                self.last_plan_time = nav.time;
                false
            }
        }
    }
}

impl GuidanceLaw for PaperGuidance {
    fn update(&mut self, nav: &Navigation) -> Command {
        let h = nav.height.max(0.0);
        let start = self.wind_fixed_config(nav);
        let rate_ok = nav.time - self.last_plan_time >= 1.0 / self.options.replan_rate_hz - 1e-9;
        // η now (six closed-form word costs: cheap enough for every cycle).
        let eta = self
            .planner
            .margin(start, self.energy_height(h))
            .map_or(f64::NAN, |m| m.eta);
        let mut want = !self.has_plan || self.options.replan_every_cycle;
        if self.has_plan && h > MIN_REPLAN_HEIGHT && rate_ok {
            let tau = self.tau_now(h);
            // Tracking error above the threshold, the reference used up, or the end of energy
            // management (the first cycle with η ≤ 5, Sec. IV).
            want |= self.errors.magnitude() > self.options.replan_threshold_m
                || tau > self.plan.reference.tau_end()
                || (self.plan.kind == PlanKind::EnergyManagement
                    && eta <= self.options.energy_management_margin);
        }
        if want && (h > MIN_REPLAN_HEIGHT || !self.has_plan) {
            self.replan(nav, start);
        }
        if !self.has_plan {
            return Command::default();
        }
        let tau = self.tau_now(h);
        let Some(reference) = self.plan.reference.at_tau(tau) else {
            return Command::default();
        };
        // The reference is geometry (curvature per metre, eq. 77); the bank that flies it depends
        // on the airspeed at the current density (κ ∝ ρ at a given σ), not at the planning
        // density: feed the bank forward at the density the canopy is in now.
        let mut perf = self.planner.performance;
        perf.straight_airspeed = self.canopy.straight_airspeed(self.wind.density(h));
        let bank_here = perf.bank_for_curvature(reference.curvature);
        let (speed, sink) = {
            let (v, gamma) = (perf.airspeed(bank_here), perf.glide_angle(bank_here));
            (v * libm::cos(gamma), -v * libm::sin(gamma))
        };
        // The bank follows its command with the lag τ_σ (eq. 7): command now the curvature the
        // reference asks for τ_σ seconds ahead (τ_σ × sink rate further down in τ), so the canopy's
        // bank arrives on time (the inverse of a first-order lag to first order).
        let lead = self.canopy.bank_time_constant * sink;
        let reference_bank = self
            .plan
            .reference
            .at_tau(tau + lead)
            .map_or(bank_here, |r| perf.bank_for_curvature(r.curvature));
        // Wind-fixed velocity: measured ground velocity less the a priori wind (d/dt of eq. 30).
        let velocity = (nav.ground_velocity != DVec2::ZERO).then(|| {
            self.frame
                .to_planning(nav.ground_velocity - self.wind.wind(h))
        });
        self.errors = tracking_errors(
            DVec2::new(start.x, start.y),
            start.psi,
            &reference,
            speed,
            velocity,
        );
        let bank = bank_command(&self.gains, reference_bank, &self.errors, self.max_bank);
        let longitudinal = if self.longitudinal_control {
            // The a priori wind along the reference heading sets how much distance brake buys.
            let wind = self.frame.to_planning(self.wind.wind(h));
            let along_wind = wind.x * libm::cos(reference.psi) + wind.y * libm::sin(reference.psi);
            longitudinal_command_with_gain(
                self.gains
                    .along_track_gain(along_wind, self.wind.density(h), h),
                &self.errors,
                self.brake_limits.0,
                self.brake_limits.1,
            )
        } else {
            0.0
        };
        self.status = GuidanceStatus {
            phase: phase_of(self.plan.kind),
            altitude_margin: eta,
            along_track_error: self.errors.along_track,
            cross_track_error: self.errors.cross_track,
        };
        Command { bank, longitudinal }
    }

    fn status(&self) -> GuidanceStatus {
        self.status
    }
}
