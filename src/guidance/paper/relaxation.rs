//! The final-heading relaxation of the paper guidance ([`crate::guidance::variant::Additions::final_heading_relaxation`],
//! ordered by [`crate::guidance::variant::Additions::relaxation_nearest_heading`]): when a plan would be homing, plan again
//! with the final heading given up for one the planner can still fly. Its own file for the size of
//! `paper.rs`; it is part of [`PaperGuidance`].

use glam::DVec2;

use super::{PaperGuidance, MAX_PLAN_ATTEMPTS_PER_FLIGHT};
use crate::frames::PlanningFrame;
use crate::guidance::Navigation;
use crate::planning::dubins::Config;
use crate::planning::hybrid::PlanKind;

impl PaperGuidance {
    /// [`crate::guidance::variant::Additions::late_plan_hold`]: whether the plan just made into
    /// the scratch plan is homing at a height `h` below
    /// [`crate::guidance::variant::LATE_PLAN_HOLD_TURNS`] of τ_360 while the current plan is
    /// not, so that the current one is kept (and the relaxation, which acts on a homing plan,
    /// is not tried).
    pub(super) fn holds_late_plan(&self, h: f64) -> bool {
        self.additions.late_plan_hold
            && self.has_plan
            && self.scratch.kind == PlanKind::Homing
            && self.plan.kind != PlanKind::Homing
            && h < crate::guidance::variant::LATE_PLAN_HOLD_TURNS
                * self.planner.performance.tau_360()
    }

    /// When the plan just made is homing (η < 0: the final heading is out of reach), plans
    /// again with the final heading given up: homing arrives from the bearing anyway, and with
    /// energy to spare it would overfly the target (or, inside a turn radius of it, orbit it),
    /// whereas the planner burns the excess and lands on it. Candidate final headings: the
    /// heading-free approach ([`crate::planning::dubins::free_heading_approach`], the heading
    /// that needs least altitude), the bearing from the canopy to the target and twelve
    /// headings 30° apart (wind-fixed frame). Those with η ≥ 0 are planned in order of η, most
    /// first, until one gives a plan that is not homing (a margin can fall in the gap no word
    /// bridges: too much height for the direct path, too little for a loop), at most
    /// [`RELAX_ATTEMPTS`] of them; with [`crate::guidance::variant::Additions::relaxation_nearest_heading`] in order of
    /// their angle to the required heading instead, nearest first. When none does at the
    /// planning limit (80 % of ψ̇max), the same is tried at the full turn rate: near the target
    /// the planning limit's wider circles can put it out of reach while the canopy can still
    /// turn onto it, and homing then overflies it. A candidate whose plan is the stretched
    /// Dubins fallback ([`crate::guidance::variant::Additions::stretched_dubins_fallback`]) is
    /// adopted like any other plan that is not homing: with the nearest-heading order that keeps
    /// the heading nearest the wind rather than passing to one further off that another method
    /// plans. Returns the start in the adopted frame.
    pub(super) fn relax_final_heading(
        &mut self,
        nav: &Navigation,
        start: Config,
        wind_fixed: DVec2,
    ) -> Option<Config> {
        if !self.has_plan || self.plan.kind != PlanKind::Homing {
            return None;
        }
        let h = nav.height.max(0.0);
        let tau_f = self.energy_height(h);
        let planning = self.planner.performance;
        if let Some(relaxed) = self.relax_with(nav, start, wind_fixed, tau_f) {
            return Some(relaxed);
        }
        self.planner.performance = self.performance_at(self.wind.density(0.5 * h), 1.0);
        let relaxed = self.relax_with(nav, start, wind_fixed, tau_f);
        self.planner.performance = planning;
        relaxed
    }

    /// One pass of [`PaperGuidance::relax_final_heading`] with the planner's current
    /// performance.
    fn relax_with(
        &mut self,
        nav: &Navigation,
        start: Config,
        wind_fixed: DVec2,
        tau_f: f64,
    ) -> Option<Config> {
        let h = nav.height.max(0.0);
        let perf = &self.planner.performance;
        let bearing = libm::atan2(-start.y, -start.x);
        let approach = crate::planning::dubins::free_heading_approach(
            start,
            perf.min_radius,
            perf.turn_slope(perf.max_bank),
            perf.glide_slope,
        );
        // (η, ground-frame final heading) of every candidate with η ≥ 0 (closed-form word
        // costs, cheap); planning-frame headings turned to the ground by the current frame.
        let mut candidates = [(f64::NAN, 0.0); 13];
        let mut n = 0;
        for i in 0..13 {
            // Grid heading 0 is the bearing itself.
            let planning_heading = match i {
                12 => match approach {
                    Some(a) => a,
                    None => continue,
                },
                _ => bearing + core::f64::consts::PI * i as f64 / 6.0,
            };
            let heading = self.frame.heading_to_ground(planning_heading);
            let candidate =
                relaxed_start(heading, wind_fixed + self.flare_shift(heading), nav.heading);
            if let Ok(margin) = self.planner.margin(candidate, tau_f) {
                if margin.eta >= 0.0 {
                    candidates[n] = (margin.eta, heading);
                    n += 1;
                }
            }
        }
        let candidates = &mut candidates[..n];
        if self.additions.relaxation_nearest_heading {
            // Nearest the required heading first: what the relaxation gives up is the landing
            // into the wind, so give up as little of it as the canopy can still fly.
            let required = self.required_heading;
            let off = |c: &(f64, f64)| libm::fabs(crate::frames::wrap_pi(c.1 - required));
            candidates.sort_by(|a, b| off(a).total_cmp(&off(b)).then(b.0.total_cmp(&a.0)));
        } else {
            candidates.sort_by(|a, b| b.0.total_cmp(&a.0));
        }
        // Candidates that fail must not leave their solver state behind.
        let warm_start = self.planner.warm_start();
        let mut tried = 0;
        for k in 0..candidates.len() {
            let (_, heading) = candidates[k];
            // The heading-free approach can repeat a grid heading.
            let repeated = candidates[..k]
                .iter()
                .any(|c| libm::fabs(crate::frames::wrap_pi(c.1 - heading)) < 1e-9);
            if repeated {
                continue;
            }
            if tried == RELAX_ATTEMPTS || self.plan_attempts >= MAX_PLAN_ATTEMPTS_PER_FLIGHT {
                break;
            }
            tried += 1;
            self.plan_attempts += 1;
            let relaxed =
                relaxed_start(heading, wind_fixed + self.flare_shift(heading), nav.heading);
            let ok = self.planner.try_plan(relaxed, h, tau_f, &mut self.scratch)
                && self.scratch.kind != PlanKind::Homing;
            if ok {
                core::mem::swap(&mut self.plan, &mut self.scratch);
                self.plan_count += 1;
                self.frame = PlanningFrame::new(heading);
                self.mark_flare();
                self.mark_turn_drift();
                self.plan_reserve = 0.0;
                return Some(relaxed);
            }
        }
        self.planner.set_warm_start(warm_start);
        None
    }
}

/// Most candidate final headings [`PaperGuidance::relax_final_heading`] plans per pass: all
/// distinct ones (the twelve of the grid and the heading-free approach).
const RELAX_ATTEMPTS: usize = 13;

/// The planning configuration of wind-fixed position `wind_fixed` and ground heading `heading`
/// in the frame of final heading `final_heading`.
fn relaxed_start(final_heading: f64, wind_fixed: DVec2, heading: f64) -> Config {
    let frame = PlanningFrame::new(final_heading);
    let p = frame.to_planning(wind_fixed);
    Config {
        x: p.x,
        y: p.y,
        psi: frame.heading_to_planning(heading),
    }
}
