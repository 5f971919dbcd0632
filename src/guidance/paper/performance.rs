//! The in-flight performance estimate of the paper guidance
//! ([`crate::guidance::variant::Additions::performance_estimate`]): the planning performance
//! scaled by the airspeed and sink-rate factors of the wind-error filter
//! ([`crate::guidance::wind_estimate`], its vertical channel), the drift of eq. 30 over the time
//! to go they give, and when a change of them asks for a new plan. Its own file for the size of
//! `paper.rs`; it is part of [`PaperGuidance`].

use glam::DVec2;

use super::{PaperGuidance, PERFORMANCE_REPLAN_CHANGE};
use crate::guidance::variant::{PERFORMANCE_LEARNING_S, WIND_ERROR_GATE_SIGMAS};
use crate::guidance::Navigation;
use crate::model::canopy::Performance;
use crate::planning::dubins::Config;

impl PaperGuidance {
    /// The canopy's planning performance at density `rho` and `fraction` of ψ̇max, scaled by
    /// the factors the current plan is made with ([`crate::guidance::variant::Additions::performance_estimate`]).
    pub(super) fn performance_at(&self, rho: f64, fraction: f64) -> Performance {
        let (airspeed, sink) = self.performance_factors;
        self.canopy
            .performance_with_fraction(rho, fraction)
            .scaled(airspeed, sink)
    }

    /// The (airspeed, sink-rate) factors the filter gives now: nominal for the first
    /// [`PERFORMANCE_LEARNING_S`] of its updates, then both
    /// taken in proportion |q| / 2σ_q while the sink-rate factor q is within
    /// [`WIND_ERROR_GATE_SIGMAS`] of its own σ, in full beyond (the gate of
    /// [`crate::guidance::variant::Additions::wind_error_gate`] on the estimate the vertical channel knows well: q to
    /// about 0.5 % within 30 s, s to only 1–3 % without turns). Without a canopy error q is the
    /// navigation's altitude error and the lag model's misses, some 0.6 %; booked in full, that
    /// moves the drift of a strong-wind drop (800 m at 100 s to go) by 5 m.
    pub(super) fn estimated_factors(&self) -> (f64, f64) {
        let learnt = self.estimate_time - self.first_estimate_time;
        if learnt.is_nan() || learnt < PERFORMANCE_LEARNING_S {
            return (1.0, 1.0);
        }
        let e = &self.estimator;
        let q = e.sink_factor();
        let gate = WIND_ERROR_GATE_SIGMAS * e.sink_factor_sigma();
        let weight = if libm::fabs(q) < gate {
            libm::fabs(q) / gate
        } else {
            1.0
        };
        (1.0 + weight * e.airspeed_factor(), 1.0 + weight * q)
    }

    /// Whether the estimated performance differs from the plan's by more than
    /// [`PERFORMANCE_REPLAN_CHANGE`] ([`crate::guidance::variant::Additions::performance_estimate`]): a new plan is due.
    pub(super) fn performance_changed(&self) -> bool {
        if !self.additions.performance_estimate {
            return false;
        }
        let (a, s) = self.estimated_factors();
        let (a0, s0) = self.performance_factors;
        libm::fabs(a / a0 - 1.0) > PERFORMANCE_REPLAN_CHANGE
            || libm::fabs(s / s0 - 1.0) > PERFORMANCE_REPLAN_CHANGE
    }

    /// D(h) of eq. 30 for a canopy sinking at the plan's sink-rate factor (the nominal table's
    /// drift over a time to go shorter or longer by that factor).
    pub(super) fn planned_drift_at(&mut self, h: f64) -> DVec2 {
        self.drift_at(h) / self.performance_factors.1
    }

    /// The planner's performance for a plan from height `h`: at the density halfway down (the
    /// mean over what is left to fly), scaled by the factors now set; and, with
    /// [`crate::guidance::variant::Additions::eta_at_planning_rate`] off, eq. 65's τ_360 of one
    /// full turn at the maximum turn rate (ψ̇max, Table 2).
    pub(super) fn set_planning_performance(&mut self, h: f64) {
        let rho = self.wind.density(0.5 * h);
        self.planner.performance = self.performance_at(rho, self.canopy.planning_turn_fraction);
        if !self.additions.eta_at_planning_rate {
            self.planner.margin_tau_360 = Some(self.performance_at(rho, 1.0).tau_360());
        }
    }

    /// The time over which the wind-error estimate is booked ahead
    /// ([`PaperGuidance::wind_error_horizon`]), zero without the estimate, at energy height
    /// `energy` and density `rho` for the factors now set.
    pub(super) fn booking_horizon(&self, energy: f64, rho: f64) -> f64 {
        if self.additions.wind_error_estimate {
            self.wind_error_horizon(energy, rho)
        } else {
            0.0
        }
    }

    /// The wind-fixed position and planning start of `nav` for the factors now set, the
    /// wind-error estimate booked over `horizon` seconds.
    pub(super) fn wind_fixed_start(
        &mut self,
        nav: &Navigation,
        h: f64,
        horizon: f64,
    ) -> (DVec2, Config) {
        let tau = self.plan.tau_f - self.energy_height(h);
        let wind_fixed = nav.position
            + self.planned_drift_at(h)
            + self.booked_wind_error() * horizon
            + self.flare_offset()
            + self.turn_drift_at(tau);
        (wind_fixed, self.planning_start(nav, wind_fixed))
    }

    /// [`PaperGuidance::wind_fixed_start`] over the booking horizon of the factors now set, at
    /// energy height `energy` and density `rho`: the start after the factors change.
    pub(super) fn start_for_factors(
        &mut self,
        nav: &Navigation,
        h: f64,
        energy: f64,
        rho: f64,
    ) -> (DVec2, Config) {
        let horizon = self.booking_horizon(energy, rho);
        self.wind_fixed_start(nav, h, horizon)
    }

    /// Moves the booked wind error toward the estimate ([`Additions::wind_error_full_horizon`]).
    /// Booked over the whole descent, a change of the estimate moves the canopy's wind-fixed
    /// position by the change × the time to go (100 m per m/s at 100 s): flown as tracking error
    /// at once, the first seconds of a 1,500 m drop saw 241 m cross-track errors. So the booked
    /// value follows the estimate only as fast as moves the booked position at the canopy's
    /// airspeed V0: the tracking error it makes grows no faster than the canopy flies, and a
    /// replan (10 m threshold) takes it up.
    pub(super) fn slew_booking(&mut self, time: f64, horizon: f64) {
        let dt = self.since_last_estimate(time);
        let change = self.gated_wind_error() - self.booked_wind_error;
        let step = if horizon > 0.0 {
            self.canopy.airspeed * dt / horizon
        } else {
            f64::INFINITY
        };
        let size = change.length();
        self.booked_wind_error += if size > step {
            change * (step / size)
        } else {
            change
        };
    }
}
