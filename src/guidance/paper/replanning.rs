//! Replanning (Sec. IV): the plan budget, a plan from the current state into the scratch plan
//! and its adoption, and the stay-near gate that chooses the winding before it.

use super::{PaperGuidance, MAX_PLAN_ATTEMPTS_PER_FLIGHT, STAY_NEAR_LEARNING_S};
use crate::guidance::variant::WIND_ERROR_GATE_SIGMAS;
use crate::guidance::Navigation;
use crate::planning::dubins::Config;

impl PaperGuidance {
    /// Whether a planning attempt now keeps the flight within [`MAX_PLAN_ATTEMPTS_PER_FLIGHT`]:
    /// attempts left, and at least (expected time to go) / (attempts left) since the last one.
    pub(super) fn within_plan_budget(&self, nav: &Navigation, h: f64) -> bool {
        let left = MAX_PLAN_ATTEMPTS_PER_FLIGHT.saturating_sub(self.plan_attempts);
        if left == 0 {
            return false;
        }
        let sink = self.planner.performance.straight_sink_rate();
        if sink.is_nan() || sink <= 0.0 {
            return true;
        }
        nav.time - self.last_plan_time >= h / sink / left as f64 - 1e-9
    }

    /// Plans from `nav` into the scratch plan and adopts it on success, unless
    /// [`Additions::late_plan_hold`] holds the current plan (`holds_late_plan`); false when no
    /// plan was adopted.
    pub(super) fn replan(&mut self, nav: &Navigation, start: Config) -> bool {
        let h = nav.height.max(0.0);
        self.set_planning_performance(h);
        let tau_f = self.energy_height(h);
        if self.additions.stay_near_gate {
            self.gate_stay_near(nav.time);
        }
        self.plan_attempts += 1;
        self.last_plan_time = nav.time;
        // Planned for τ_f less the reserve; the reference keeps the true τ_f (`paper/reserve.rs`).
        let margin = self
            .additions
            .strong_wind_reserve
            .then(|| self.planner.margin(start, tau_f).ok())
            .flatten();
        let reserve = self.strong_wind_reserve(h, tau_f, margin.as_ref());
        let tau_plan = tau_f - reserve;
        let mut adopt = self.planner.try_plan(start, h, tau_plan, &mut self.scratch);
        if adopt && self.additions.turn_drift {
            self.settle_turn_drift(start, h, tau_f, tau_plan);
        }
        adopt &= !self.holds_late_plan(h);
        if adopt {
            self.scratch.tau_f = tau_f;
            self.plan_reserve = reserve;
            core::mem::swap(&mut self.plan, &mut self.scratch);
            core::mem::swap(&mut self.turn_drift, &mut self.scratch_turn_drift);
            self.has_plan = true;
            self.plan_count += 1;
            self.mark_flare();
        }
        // Otherwise the last good trajectory is kept (Sec. IV); another try after the rate
        // limit.
        adopt
    }

    /// [`Additions::stay_near_gate`]: after [`STAY_NEAR_LEARNING_S`] of flight, the
    /// stay-near winding only while the filter finds a model error (wind error or airspeed
    /// factor at least [`WIND_ERROR_GATE_SIGMAS`] of its σ), else the least-energy one; the warm
    /// start is dropped when the choice changes, so the new winding is chosen afresh.
    fn gate_stay_near(&mut self, time: f64) {
        if !(self.additions.stay_near_min_energy && self.additions.wind_error_kalman) {
            return;
        }
        let want = time < STAY_NEAR_LEARNING_S
            || self
                .estimator
                .model_error_significant(WIND_ERROR_GATE_SIGMAS);
        if want != self.planner.stay_near_target {
            self.planner.stay_near_target = want;
            self.planner.reset();
        }
    }
}
