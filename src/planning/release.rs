//! Release planning (beyond the paper, for drop planning): where can the aircraft release the
//! canopy so that the target configuration is reachable?
//!
//! For a release altitude and heading, every release point in the ground frame maps to a
//! wind-fixed start (eqs. 30–31: the drift from the release altitude is the same for every point)
//! whose altitude margin η (eq. 65) says how much height is left over: η ≥ 0 is the feasible
//! region. Along a given aircraft track the best point is the one with the largest margin, or the
//! one closest to a requested margin (e.g. η = 2 for a minimum-control-energy approach with room
//! for wind errors).

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::error::{check_positive, check_range, invalid, Result};
use crate::frames::{heading_unit, PlanningFrame};
use crate::model::canopy::Performance;
use crate::model::flare::{self, PlannedFlare};
use crate::planning::dubins::{self, Config};
use crate::wind::drift::DriftTable;

/// Most cells on a side of a margin map.
pub const MAX_RESOLUTION: usize = 1000;

/// The release geometry shared by every candidate point.
#[derive(Debug, Clone, Copy)]
pub struct ReleaseGeometry<'a> {
    /// Planning model at the planning density.
    pub performance: &'a Performance,
    /// Drift table of the a priori wind.
    pub drift: &'a DriftTable,
    /// Planning frame (final heading).
    pub frame: &'a PlanningFrame,
    /// Release altitude AGL, m.
    pub altitude: f64,
    /// Release heading, radians (ground frame).
    pub heading: f64,
    /// The landing flare the guidance's plans end in (`None`: they end at the ground).
    pub flare: Option<PlannedFlare>,
}

impl ReleaseGeometry<'_> {
    /// Altitude margin η of releasing at ground point `point` (north, east), from where a plan
    /// ending in the flare starts ([`crate::model::flare::plan_from`]).
    #[inline]
    pub(crate) fn margin_at(&self, point: DVec2, drift_at_release: DVec2) -> f64 {
        let (start, tau_f) =
            flare::plan_from(self.flare.as_ref(), point + drift_at_release, self.altitude);
        let p = self.frame.to_planning(start);
        let start = Config {
            x: p.x,
            y: p.y,
            psi: self.frame.heading_to_planning(self.heading),
        };
        dubins::altitude_margin_for(self.performance, start, tau_f).map_or(f64::NAN, |m| m.eta)
    }
}

/// A margin map request.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(deny_unknown_fields)]
pub struct MarginMapSpec {
    /// Half the side of the square map, m (centred on the target).
    pub half_width_m: f64,
    /// Cells per side.
    pub resolution: usize,
}

impl MarginMapSpec {
    /// Validates, naming the field at fault.
    pub fn validate(&self) -> Result<()> {
        check_positive("map.half_width_m", self.half_width_m, 500_000.0)?;
        if !(2..=MAX_RESOLUTION).contains(&self.resolution) {
            return Err(invalid(
                "map.resolution",
                format!("must be 2 to {MAX_RESOLUTION}, got {}", self.resolution),
            ));
        }
        Ok(())
    }

    /// Centre (north, east) of cell (i_north, i_east).
    #[inline]
    pub(crate) fn cell_centre(&self, i_north: usize, i_east: usize) -> DVec2 {
        let cell = 2.0 * self.half_width_m / self.resolution as f64;
        DVec2::new(
            -self.half_width_m + (i_north as f64 + 0.5) * cell,
            -self.half_width_m + (i_east as f64 + 0.5) * cell,
        )
    }
}

/// Fills `out` (cleared, resized to resolution²) with η per cell, index `i_north * n + i_east`.
pub fn margin_map(
    geometry: &ReleaseGeometry<'_>,
    spec: &MarginMapSpec,
    out: &mut Vec<f64>,
) -> Result<()> {
    spec.validate()?;
    let n = spec.resolution;
    out.clear();
    out.reserve(n * n);
    let drift = geometry.drift.drift(geometry.altitude);
    for i in 0..n {
        for j in 0..n {
            out.push(geometry.margin_at(spec.cell_centre(i, j), drift));
        }
    }
    Ok(())
}

/// What "best" means along a track.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(rename_all = "kebab-case", tag = "objective")]
pub enum ReleaseObjective {
    /// The largest altitude margin.
    LargestMargin,
    /// The margin closest to this value (among feasible points).
    ClosestMargin {
        /// The requested η.
        altitude_margin: f64,
    },
}

/// An aircraft track: a straight line through a point with a heading.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(deny_unknown_fields)]
pub struct Track {
    /// A point of the track, m north of the target.
    pub through_north_m: f64,
    /// A point of the track, m east of the target.
    pub through_east_m: f64,
    /// Track heading, degrees true.
    pub heading_deg: f64,
    /// Search this far either side of the point, m.
    pub half_length_m: f64,
}

/// The chosen release point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
pub struct ReleasePoint {
    /// m north of the target.
    pub north_m: f64,
    /// m east of the target.
    pub east_m: f64,
    /// Its altitude margin η.
    pub altitude_margin: f64,
    /// Signed distance along the track from `through`, m.
    pub along_track_m: f64,
}

/// Largest distance between two samples of a track search, m. The feasible stretch of a track
/// can be as short as a chord near the edge of the reachable disc (whose radius is the release
/// height times the glide ratio, a kilometre or two at low release heights), so sampling by count
/// (1,001 points over a 1,000 km track: every kilometre) stepped over it.
pub const MAX_TRACK_STEP_M: f64 = 10.0;

/// Best release point along `track` (the aircraft flies the track heading, which is also the
/// canopy's initial heading). Samples the track every `2·half_length/1000` m, but at least every
/// [`MAX_TRACK_STEP_M`] (at most 100,001 samples on the longest accepted track, 2 × 500 km), then
/// refines by golden-section search within one step of the best sample. `None` when no sample
/// is feasible.
pub fn best_release(
    geometry: &ReleaseGeometry<'_>,
    track: &Track,
    objective: ReleaseObjective,
) -> Result<Option<ReleasePoint>> {
    check_range(
        "track.through_north_m",
        track.through_north_m,
        -500_000.0,
        500_000.0,
    )?;
    check_range(
        "track.through_east_m",
        track.through_east_m,
        -500_000.0,
        500_000.0,
    )?;
    check_range("track.heading_deg", track.heading_deg, -1e6, 1e6)?;
    check_positive("track.half_length_m", track.half_length_m, 500_000.0)?;
    if let ReleaseObjective::ClosestMargin { altitude_margin } = objective {
        check_range("objective.altitude_margin", altitude_margin, 0.0, 1e4)?;
    }
    let heading = crate::frames::heading_from_deg(track.heading_deg);
    let geometry = ReleaseGeometry {
        heading,
        ..*geometry
    };
    let dir = heading_unit(heading);
    let through = DVec2::new(track.through_north_m, track.through_east_m);
    let drift = geometry.drift.drift(geometry.altitude);
    let score = |s: f64| -> (f64, f64) {
        let eta = geometry.margin_at(through + dir * s, drift);
        let value = match objective {
            _ if eta.is_nan() || eta < 0.0 => f64::NEG_INFINITY,
            ReleaseObjective::LargestMargin => eta,
            ReleaseObjective::ClosestMargin { altitude_margin } => {
                -libm::fabs(eta - altitude_margin)
            }
        };
        (value, eta)
    };
    // By distance: 1,000 steps, more when a step would exceed MAX_TRACK_STEP_M.
    let n = libm::ceil(2.0 * track.half_length_m / MAX_TRACK_STEP_M).max(1000.0) as usize;
    let step = 2.0 * track.half_length_m / n as f64;
    let mut best: Option<(f64, f64, f64)> = None;
    for k in 0..=n {
        let s = -track.half_length_m + k as f64 * step;
        let (v, eta) = score(s);
        if v > f64::NEG_INFINITY && best.is_none_or(|(bv, _, _)| v > bv) {
            best = Some((v, s, eta));
        }
    }
    let Some((_, mut s_best, mut eta_best)) = best else {
        return Ok(None);
    };
    // Golden-section refinement on [s − step, s + step].
    let (mut a, mut b) = (s_best - step, s_best + step);
    let g = 0.5 * (libm::sqrt(5.0) - 1.0);
    for _ in 0..40 {
        let c = b - g * (b - a);
        let d = a + g * (b - a);
        if score(c).0 >= score(d).0 {
            b = d;
        } else {
            a = c;
        }
    }
    let s_ref = 0.5 * (a + b);
    let (v_ref, eta_ref) = score(s_ref);
    if v_ref >= score(s_best).0 {
        s_best = s_ref;
        eta_best = eta_ref;
    }
    let p = through + dir * s_best;
    Ok(Some(ReleasePoint {
        north_m: p.x,
        east_m: p.y,
        altitude_margin: eta_best,
        along_track_m: s_best,
    }))
}
