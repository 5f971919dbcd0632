//! The landing flare of the paper guidance ([`crate::guidance::variant::Additions::landing_flare`]):
//! every plan ends at the flare height of [`crate::model::flare`], short of the target by what
//! the flare floats; full brake from a height in the window around it, timed so that the float
//! ends on the target. Its own file for the size of `paper.rs`; it is part of [`PaperGuidance`].

use glam::DVec2;

use super::PaperGuidance;
use crate::frames::heading_unit;
use crate::guidance::variant::Additions;
use crate::guidance::Navigation;
use crate::model::canopy::Canopy;
use crate::model::flare::{planned, FlarePrediction, FlareTable, PlannedFlare};
use crate::planning::reference::ReferencePoint;
use crate::wind::profile::WindProfile;

/// The flares the guidance may fly, predicted once for the nominal canopy at the ground's
/// density: `None` without [`Additions::landing_flare`], with lateral control only, or for a
/// canopy the prediction cannot fly (no brake past trim).
pub(super) fn flare_table(
    canopy: &Canopy,
    wind: &WindProfile,
    additions: &Additions,
    longitudinal_control: bool,
) -> Option<FlareTable> {
    if !(additions.landing_flare && longitudinal_control) {
        return None;
    }
    FlareTable::new(canopy, (1.0, 1.0), wind.density(0.0))
}

impl PaperGuidance {
    /// The nominal flare height, m (0 without a flare): the plans end there, at energy height 0
    /// ([`PaperGuidance::energy_height`]), and the flare flies the rest.
    pub(super) fn flare_height(&self) -> f64 {
        self.flare.map_or(0.0, |f| f.nominal)
    }

    /// No replan below this height, m: [`super::MIN_REPLAN_HEIGHT`], or the nominal flare
    /// height or the final glide's ([`Additions::lateral_final_glide`]) when higher (the plans
    /// end there, and one made lower would end in a turn again); none once the flare has
    /// started.
    pub(super) fn min_replan_height(&self) -> f64 {
        if self.flaring {
            return f64::INFINITY;
        }
        // The glide's height is in τ (energy height), a little above the height it starts at:
        // comparing it with the height stops the replans a little early, never late.
        super::MIN_REPLAN_HEIGHT
            .max(self.flare_height())
            .max(self.planner.final_glide_height())
    }

    /// Predicts the flares again for the canopy the filter finds (the plans' airspeed and
    /// sink-rate factors, [`crate::model::flare::aero_factors`]); called when the factors
    /// change. The window's heights stay the nominal canopy's.
    pub(super) fn update_flare(&mut self) {
        if self.flare.is_none() {
            return;
        }
        let rho = self.wind.density(0.0);
        let (a, s) = self.performance_factors;
        let factors = crate::model::flare::aero_factors(&self.canopy, a, s);
        if let Some(table) = FlareTable::new(&self.canopy, factors, rho) {
            self.flare = Some(table);
        }
    }

    /// Where the nominal flare starting at the end of the plan lands, from that end (ground
    /// frame, m): its air distance along the plan's final heading, the a priori wind of the
    /// flare's layer over the time it flies longer than the trim glide over its height (the
    /// drift of eq. 30 counts the trim glide's), and the booked wind-error estimate over the
    /// whole flare (its booking horizon ends at the flare height). Added to the wind-fixed
    /// position like the drift, it makes every plan end that far short of the target. Zero
    /// without a flare.
    pub(super) fn flare_offset(&self) -> DVec2 {
        let Some(table) = self.flare else {
            return DVec2::ZERO;
        };
        let flare = table.nominal_flare();
        planned(&flare, self.frame.final_heading, |h| self.wind.wind(h)).offset
            + self.booked_wind_error() * flare.duration
    }

    /// Records the flare in the plan just adopted ([`crate::planning::hybrid::Plan::flare`]):
    /// its float in the a priori wind and the booked wind error.
    pub(super) fn mark_flare(&mut self) {
        self.plan.flare = self.flare.map(|table| {
            let booked = self.booked_wind_error();
            PlannedFlare {
                offset: self.flare_offset(),
                ..planned(&table.nominal_flare(), self.frame.final_heading, |h| {
                    self.wind.wind(h) + booked
                })
            }
        });
    }

    /// How [`PaperGuidance::flare_offset`] moves for a plan to final heading `heading` instead
    /// of the current plan's (ground frame, m): the flare floats along the final heading, so a
    /// candidate heading of the relaxation is planned from its own wind-fixed position.
    pub(super) fn flare_shift(&self, heading: f64) -> DVec2 {
        self.flare.map_or(DVec2::ZERO, |table| {
            (heading_unit(heading) - heading_unit(self.frame.final_heading))
                * table.nominal_flare().air_distance
        })
    }

    /// The reference at `tau`; with a flare, past its end the straight line on along the final
    /// heading (wings level): the plan's last turn ends at the flare height and the flare flies
    /// straight, where the held last sample would go on turning.
    pub(super) fn reference_at(&self, tau: f64) -> Option<ReferencePoint> {
        let mut point = self.plan.reference.at_tau(tau)?;
        if self.flare.is_some() && tau >= self.plan.reference.tau_end() {
            point.curvature = 0.0;
            point.bank = 0.0;
        }
        Some(point)
    }

    /// The brake increment to command at height `h` (model sink rate `sink`, m/s) in place of
    /// the tracker's `longitudinal`: full brake from the moment the flare starts. It starts,
    /// within the window of [`crate::model::flare::FLARE_WINDOW`], when flaring now lands
    /// nearer the target along the final heading than gliding on and flaring lower would
    /// ([`PaperGuidance::flare_now`]), and at the window's lowest height at the latest: the
    /// flare's height is the along-track control of its last seconds, which the brake no
    /// longer gives.
    pub(super) fn flare_brake(
        &mut self,
        nav: &Navigation,
        h: f64,
        sink: f64,
        longitudinal: f64,
    ) -> f64 {
        let Some(table) = self.flare else {
            return longitudinal;
        };
        if !self.flaring && h <= table.highest() {
            self.flaring = h <= table.lowest() || self.flare_now(&table, nav, h, sink);
        }
        if self.flaring {
            self.brake_limits.1
        } else {
            longitudinal
        }
    }

    /// Whether the flare from height `h` lands nearer the target, along the plan's final
    /// heading, than any from a lower height of the table after a glide down to it at the
    /// measured ground velocity and sink rate `sink`. The landing of a flare from a height is
    /// where the canopy is then, plus its air distance along the final heading and the wind
    /// (a priori and the booked estimate) over its duration. Without a usable ground velocity
    /// the flare starts at the nominal height.
    fn flare_now(&self, table: &FlareTable, nav: &Navigation, h: f64, sink: f64) -> bool {
        let v = nav.ground_velocity;
        if !(v.x.is_finite() && v.y.is_finite() && v != DVec2::ZERO && sink > 0.0) {
            return h <= table.nominal;
        }
        let u = heading_unit(self.frame.final_heading);
        let wind = self.wind.wind(0.5 * h) + self.booked_wind_error();
        let miss = |f: &FlarePrediction, glide: f64| {
            let landing = nav.position + v * glide + wind * f.duration;
            libm::fabs(u.dot(landing) + f.air_distance)
        };
        let now = miss(&table.at(h), 0.0);
        table
            .flares
            .iter()
            .filter(|f| f.height < h)
            .all(|f| now <= miss(f, (h - f.height) / sink))
    }
}
