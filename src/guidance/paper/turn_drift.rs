//! The turns' drift of the paper guidance ([`crate::guidance::variant::Additions::turn_drift`]).
//! Its own file for the size of `paper.rs`; it is part of [`PaperGuidance`].
//!
//! Eq. 30's drift D(h) = ∫ W(h)/ḣ dh counts the time to go at the straight glide's sink rate ḣ.
//! A banked canopy sinks faster (eqs. 18–20: ḣ(σ) ≈ ḣ / cos^1.5 σ), so over a turn it spends
//! less time, and drifts less, than D(h) books: its wind-fixed position x + D(h) moves upwind of
//! its air path by W (1/ḣ(σ) − 1/ḣ) dh. The planner's air path ends on the target; the canopy
//! lands that far upwind of it, a few metres after a turn of a quarter in a 10 m/s wind (with
//! lateral control only, the mean landing was 0.15 m past the target in surface winds under
//! 2 m/s and 2.2 m past it over 8 m/s, seed 3 p1-navigation). The guidance adds the turns'
//! drift still ahead on the plan, R(τ) = ∫_τ W(h)(1/ḣ(σ) − 1/ḣ) dh over the rest of the
//! reference, to the wind-fixed position: x + D(h) + R(τ) then moves with the air path, so
//! planning and tracking in it land on the target.

use glam::DVec2;

use super::PaperGuidance;
use crate::model::canopy::Performance;
use crate::planning::dubins::Config;
use crate::planning::reference::Reference;
use crate::wind::drift::DriftTable;

/// ḣ / ḣ(σ) of the planning model: the straight glide's sink rate `straight`
/// ([`Performance::sink_rate`] at 0) over the turn's at bank `bank` (1 wings level).
fn sink_ratio_from(perf: &Performance, straight: f64, bank: f64) -> f64 {
    let turn = perf.sink_rate(bank);
    if turn > 0.0 && turn.is_finite() {
        straight / turn
    } else {
        1.0
    }
}

/// [`sink_ratio_from`] with the straight glide's sink rate worked out here.
#[cfg(test)]
fn sink_ratio(perf: &Performance, bank: f64) -> f64 {
    sink_ratio_from(perf, perf.sink_rate(0.0), bank)
}

/// R at every sample of `reference` (ground frame, m; 0 at its end) into `out`: the sum over
/// the segments still ahead of W(h)(ḣ/ḣ(σ) − 1) Δτ / ḣ, W the a priori wind plus `wind_error`,
/// ḣ the straight glide's sink rate at h (the drift table's, over `sink_factor`), σ the
/// segment's mean bank, h = the reference's start height − τ. Allocation-free within `out`'s
/// capacity.
pub(super) fn turn_drift_of(
    drift: &DriftTable,
    perf: &Performance,
    wind_error: DVec2,
    sink_factor: f64,
    reference: &Reference,
    out: &mut Vec<DVec2>,
) {
    out.clear();
    let points = &reference.points;
    out.resize(points.len(), DVec2::ZERO);
    let straight = perf.sink_rate(0.0);
    for i in (1..points.len()).rev() {
        let (a, b) = (points[i - 1], points[i]);
        let bank = 0.5 * (a.bank + b.bank);
        // A straight segment books nothing (its ratio is exactly 1): skip its wind lookups.
        if bank == 0.0 {
            out[i - 1] = out[i];
            continue;
        }
        let d_tau = b.tau - a.tau;
        let h = (reference.start_height - 0.5 * (a.tau + b.tau)).max(0.0);
        let per_metre = (drift.integrand(h) + wind_error / drift.sink_rate(h)) / sink_factor;
        let lost = sink_ratio_from(perf, straight, bank) - 1.0;
        out[i - 1] = out[i] + per_metre * (lost * d_tau);
    }
}

/// How far the new plan's R(0) may be from the R its start booked (the old plan's, at the
/// current τ), m, before [`PaperGuidance::settle_turn_drift`] plans again from the start moved by
/// the difference.
const TURN_DRIFT_SETTLE_M: f64 = 0.5;

impl PaperGuidance {
    /// R(τ) of the current plan ([`turn_drift_of`], interpolated in τ as the reference is,
    /// [`Reference::locate`]: held at its ends, so 0 past its end); zero without
    /// [`crate::guidance::variant::Additions::turn_drift`] or a plan.
    pub(super) fn turn_drift_at(&self, tau: f64) -> DVec2 {
        let r = &self.turn_drift;
        if !self.has_plan || r.len() != self.plan.reference.points.len() {
            return DVec2::ZERO;
        }
        match self.plan.reference.locate(tau) {
            Some((i, Some(t))) => r[i] + (r[i + 1] - r[i]) * t,
            Some((i, None)) => r[i],
            None => DVec2::ZERO,
        }
    }

    /// After a plan into the scratch plan from `start` (which booked the current plan's R at
    /// the current τ): its own R into the scratch buffer, and, when R(0) is more than
    /// [`TURN_DRIFT_SETTLE_M`] off what the start booked, the plan again from the start moved by
    /// the difference (once: the second plan's turns are the first's to within a small change
    /// of the start). The second plan is made into a plan of its own and swapped in only when
    /// it succeeds: a failing method can leave samples behind in the plan it was given.
    pub(super) fn settle_turn_drift(&mut self, start: Config, h: f64, tau_f: f64, tau_plan: f64) {
        let booked_r = self.turn_drift_at(self.plan.tau_f - tau_f);
        self.book_turn_drift(true);
        let delta = self
            .scratch_turn_drift
            .first()
            .copied()
            .unwrap_or(DVec2::ZERO)
            - booked_r;
        if delta.length() > TURN_DRIFT_SETTLE_M {
            let d = self.frame.to_planning(delta);
            let moved = Config {
                x: start.x + d.x,
                y: start.y + d.y,
                ..start
            };
            if self
                .planner
                .try_plan(moved, h, tau_plan, &mut self.settle_plan)
            {
                core::mem::swap(&mut self.scratch, &mut self.settle_plan);
                self.book_turn_drift(true);
            }
        }
    }

    /// [`turn_drift_of`] the scratch plan's reference into its buffer (`scratch`) or the
    /// current plan's into its own, with the wind-error estimate booked now. An energy
    /// management plan books none: its loiter runs on to the ground in the reference, but the
    /// canopy flies it only until η falls to the threshold, and R of the turns never flown
    /// would move the start of the plan that takes over by tens of metres.
    fn book_turn_drift(&mut self, scratch: bool) {
        let booked = self.booked_wind_error();
        let (plan, out) = if scratch {
            (&self.scratch, &mut self.scratch_turn_drift)
        } else {
            (&self.plan, &mut self.turn_drift)
        };
        let reference = &plan.reference;
        if plan.kind == crate::planning::hybrid::PlanKind::EnergyManagement {
            out.clear();
            out.resize(reference.points.len(), DVec2::ZERO);
            return;
        }
        let (perf, sink_factor) = (&self.planner.performance, self.performance_factors.1);
        turn_drift_of(&self.drift, perf, booked, sink_factor, reference, out);
    }

    /// Books the turns' drift of the plan just adopted (with the wind-error estimate booked
    /// now); clears it without [`crate::guidance::variant::Additions::turn_drift`].
    pub(super) fn mark_turn_drift(&mut self) {
        if !self.additions.turn_drift {
            self.turn_drift.clear();
            return;
        }
        self.book_turn_drift(false);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planning::reference::ReferencePoint;
    use crate::scenario::canopy::Preset;
    use crate::wind::profile::WindProfile;

    #[test]
    fn straight_references_book_nothing_and_turns_book_upwind() {
        let canopy = Preset::Parafoil1.canopy();
        let perf = canopy.performance(canopy.reference_density);
        assert_eq!(sink_ratio(&perf, 0.0), 1.0);
        // Eqs. 18–20 written out: tan γ(σ) = k_G / cos σ, V(σ)² = V_G² cos γ / (cos γ_G cos σ),
        // ḣ = V sin γ (→ ḣ / cos^1.5 σ for a shallow glide).
        let bank = 0.4_f64;
        let k = perf.glide_slope;
        let c = libm::cos(bank);
        let (sin_g, cos_g) = (k / libm::hypot(c, k), c / libm::hypot(c, k));
        let (sin_g0, cos_g0) = (k / libm::hypot(1.0, k), 1.0 / libm::hypot(1.0, k));
        let v = libm::sqrt(cos_g / (cos_g0 * c));
        let exact = sin_g0 / (v * sin_g);
        assert!((sink_ratio(&perf, bank) - exact).abs() < 1e-12);
        assert!(exact < 1.0 && exact > libm::pow(c, 1.5) - 0.05);

        // A steady 10 m/s wind toward the north.
        let wind = WindProfile::constant(180.0, 10.0, 0.0).unwrap();
        let drift = DriftTable::new(&wind, &canopy);
        let mut reference = Reference::with_capacity(3);
        reference.start_height = 100.0;
        for (tau, b) in [(0.0, bank), (30.0, bank), (60.0, 0.0)] {
            reference.points.push(ReferencePoint {
                tau,
                bank: b,
                ..Default::default()
            });
        }
        let mut out = Vec::with_capacity(3);
        turn_drift_of(&drift, &perf, DVec2::ZERO, 1.0, &reference, &mut out);
        assert_eq!(out.len(), 3);
        assert_eq!(out[2], DVec2::ZERO);
        // The second segment has a mean bank of σ/2, the first σ: W (ratio − 1) Δτ / ḣ each.
        let seg = |b: f64, h: f64| 10.0 * (sink_ratio(&perf, b) - 1.0) * 30.0 / drift.sink_rate(h);
        // Heights at the segments' middles: 100 − 45 and 100 − 15 m.
        assert!((out[1].x - seg(0.5 * bank, 55.0)).abs() < 1e-9);
        assert!((out[0].x - out[1].x - seg(bank, 85.0)).abs() < 1e-9);
        // Upwind (against the wind's toward-vector), by metres for a 60 m turn.
        assert!(out[0].x < -1.0 && out[0].y.abs() < 1e-9, "{:?}", out[0]);
    }
}
