//! A simulated drop as the fronts show it ([`simulate`], [`FlightOutput`]): the truth model flown
//! with the scenario's guidance, the in-flight plans recorded within bounds.

use serde::Serialize;

use super::{drop_setup, guidance_config, PlanOutput, Prepared};
use crate::error::Result;
use crate::frames::{heading_to_deg, rad_to_deg};
use crate::planning::hybrid::Plan;

/// Most in-flight plans a [`FlightOutput`] lists (`plans`): beyond it, every k-th plan is kept
/// (k a power of two, the least that fits; `plan_count` says how many were made).
pub const MAX_FLIGHT_PLANS: usize = 1_024;
/// Most in-flight plans that keep their ground track (every k-th listed plan, as above); the
/// others list time, kind and η with empty tracks.
pub const MAX_PLAN_TRACKS: usize = 32;
/// Most samples a kept in-flight ground track has (evenly spaced samples of the reference,
/// both ends included).
pub const MAX_TRACK_SAMPLES: usize = 512;

/// A plan made in flight, as recorded by [`simulate`].
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
pub struct InFlightPlan {
    /// When, s after release.
    pub time_s: f64,
    /// Kind (kebab-case).
    #[cfg_attr(feature = "ts", tsify(type = "PlanKind"))]
    pub kind: &'static str,
    /// η at that time.
    pub altitude_margin: f64,
    /// Ground-frame north per sample, m (at most [`MAX_TRACK_SAMPLES`]; empty when the track
    /// was not kept, see [`MAX_PLAN_TRACKS`]).
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub north_m: Vec<f64>,
    /// Ground-frame east per sample, m.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub east_m: Vec<f64>,
    /// Height AGL per sample, m.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub height_agl_m: Vec<f64>,
}

/// A simulated drop as the fronts show it.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[cfg_attr(feature = "ts", tsify(rename = "Flight"))]
pub struct FlightOutput {
    /// Guidance law flown.
    #[cfg_attr(feature = "ts", tsify(type = "GuidanceKind"))]
    pub guidance: &'static str,
    /// Landing point, m north of the target.
    pub landing_north_m: f64,
    /// Landing point, m east of the target.
    pub landing_east_m: f64,
    /// Miss distance, m.
    pub miss_m: f64,
    /// Final heading, degrees true.
    pub final_heading_deg: f64,
    /// Required final heading, degrees true.
    pub required_heading_deg: f64,
    /// |final − required|, degrees.
    pub heading_error_deg: f64,
    /// Touchdown horizontal (ground) speed, m/s.
    pub touchdown_horizontal_mps: f64,
    /// Touchdown sink speed, m/s.
    pub touchdown_vertical_mps: f64,
    /// Flight time, s.
    pub flight_time_s: f64,
    /// Travel of the bank command over the flight, degrees (sum of its cycle-to-cycle changes:
    /// how much the steering winch moved).
    pub bank_travel_deg: f64,
    /// Travel of the brake command over the flight, fractions of full brake.
    pub brake_travel: f64,
    /// Deterministic hash of the flight (hex), for reproducibility checks.
    pub hash: String,
    /// Names of the phase codes in `phase`.
    #[cfg_attr(feature = "ts", tsify(type = "Phase[]"))]
    pub phases: Vec<&'static str>,
    /// The plan made at release (paper guidance).
    pub initial_plan: Option<PlanOutput>,
    /// Plans made in flight (paper guidance), the one at release included.
    pub plan_count: usize,
    /// The plans made in flight, in order: all of them up to [`MAX_FLIGHT_PLANS`], else every
    /// k-th; ground tracks on at most [`MAX_PLAN_TRACKS`] of them, each decimated to at most
    /// [`MAX_TRACK_SAMPLES`] samples (bounded memory whatever the replanning rate).
    pub plans: Vec<InFlightPlan>,
    /// The deployment when the scenario has an `aircraft`: where and when the canopy flies
    /// (the flight's times and `flight_time_s` count from this opening, not from the exit).
    pub opening: Option<crate::deployment::Opening>,
    /// Time, s.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub t_s: Vec<f64>,
    /// North, m.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub north_m: Vec<f64>,
    /// East, m.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub east_m: Vec<f64>,
    /// Height AGL, m.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub height_agl_m: Vec<f64>,
    /// Heading, degrees true.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub heading_deg: Vec<f64>,
    /// Bank σ, degrees.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub bank_deg: Vec<f64>,
    /// Longitudinal control ε (brake fraction relative to trim).
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub brake: Vec<f64>,
    /// Altitude margin η.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub altitude_margin: Vec<f64>,
    /// Along-track error, m.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub along_track_m: Vec<f64>,
    /// Cross-track error, m.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub cross_track_m: Vec<f64>,
    /// Phase code per row (index into `phases`).
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Uint8Array"))]
    pub phase: Vec<u8>,
}

impl FlightOutput {
    /// The float series by name, for typed arrays and CSV.
    pub fn series(&self) -> [(&'static str, &[f64]); 10] {
        [
            ("t_s", &self.t_s),
            ("north_m", &self.north_m),
            ("east_m", &self.east_m),
            ("height_agl_m", &self.height_agl_m),
            ("heading_deg", &self.heading_deg),
            ("bank_deg", &self.bank_deg),
            ("brake", &self.brake),
            ("altitude_margin", &self.altitude_margin),
            ("along_track_m", &self.along_track_m),
            ("cross_track_m", &self.cross_track_m),
        ]
    }
}

/// Phase names in code order.
pub const PHASE_NAMES: [&str; 8] = [
    "energy-management",
    "minimum-control-energy",
    "modified-dubins",
    "homing",
    "final-approach",
    "flare",
    "short-dubins",
    "stretched-dubins",
];

pub(super) fn phase_code(p: crate::guidance::Phase) -> u8 {
    use crate::guidance::Phase::*;
    match p {
        EnergyManagement => 0,
        MinimumControlEnergy => 1,
        ModifiedDubins => 2,
        Homing => 3,
        FinalApproach => 4,
        Flare => 5,
        ShortDubins => 6,
        StretchedDubins => 7,
    }
}

/// Wraps a guidance law and records the paper plans, bounded (see [`FlightOutput::plans`]):
/// the first plan whole, then a summary of every `stride`-th plan and the ground track of every
/// `track_stride`-th, both strides doubling (and the kept lists thinned) when a cap is reached.
/// Recording only: the guidance itself does not allocate per step.
struct PlanRecorder<'a> {
    inner: crate::guidance::select::Guidance,
    log: PlanLog<'a>,
}

/// The plans [`PlanRecorder`] keeps.
struct PlanLog<'a> {
    prepared: &'a Prepared,
    seen: usize,
    initial: Option<PlanOutput>,
    /// (plan index, plan).
    plans: Vec<(usize, InFlightPlan)>,
    stride: usize,
    track_stride: usize,
    tracks: usize,
}

impl PlanLog<'_> {
    fn record(&mut self, time: f64, plan: &Plan) {
        let index = self.seen - 1;
        if index == 0 {
            self.initial = Some(PlanOutput::from_plan(self.prepared, plan));
        }
        if !index.is_multiple_of(self.stride) {
            return;
        }
        let mut entry = InFlightPlan {
            time_s: time,
            kind: plan.kind.id(),
            altitude_margin: plan.altitude_margin,
            north_m: Vec::new(),
            east_m: Vec::new(),
            height_agl_m: Vec::new(),
        };
        if index.is_multiple_of(self.track_stride) {
            let track = crate::api::plan_ground_track(self.prepared, plan);
            let n = track.len();
            let m = n.min(MAX_TRACK_SAMPLES);
            for j in 0..m {
                // Evenly spaced, both ends included.
                let i = if m > 1 { j * (n - 1) / (m - 1) } else { 0 };
                let (g, h) = track[i];
                entry.north_m.push(g.x);
                entry.east_m.push(g.y);
                entry.height_agl_m.push(h);
            }
            self.tracks += 1;
        }
        self.plans.push((index, entry));
        if self.tracks > MAX_PLAN_TRACKS {
            self.track_stride *= 2;
            let ts = self.track_stride;
            self.tracks = 0;
            for (i, p) in &mut self.plans {
                if *i % ts == 0 && !p.north_m.is_empty() {
                    self.tracks += 1;
                } else {
                    p.north_m = Vec::new();
                    p.east_m = Vec::new();
                    p.height_agl_m = Vec::new();
                }
            }
        }
        if self.plans.len() > MAX_FLIGHT_PLANS {
            self.stride *= 2;
            let st = self.stride;
            self.plans.retain(|(i, _)| *i % st == 0);
            // The track stride stays a multiple of the listing stride.
            self.track_stride = self.track_stride.max(st);
        }
    }
}

impl crate::guidance::GuidanceLaw for PlanRecorder<'_> {
    fn update(&mut self, nav: &crate::guidance::Navigation) -> crate::guidance::Command {
        let command = self.inner.update(nav);
        if let Some(p) = self.inner.paper() {
            if p.plan_count() != self.log.seen {
                self.log.seen = p.plan_count();
                self.log.record(nav.time, p.plan());
            }
        }
        command
    }

    fn status(&self) -> crate::guidance::GuidanceStatus {
        self.inner.status()
    }
}

/// Simulates the scenario's drop with its guidance law.
pub fn simulate(prepared: &Prepared) -> Result<FlightOutput> {
    use crate::sim::drop::{flight_hash, fly, FlightRecord};
    let setup = drop_setup(prepared);
    let mut law = PlanRecorder {
        inner: crate::guidance::select::Guidance::new(guidance_config(prepared))?,
        log: PlanLog {
            prepared,
            seen: 0,
            initial: None,
            plans: Vec::new(),
            stride: 1,
            track_stride: 1,
            tracks: 0,
        },
    };
    let mut record = FlightRecord::new();
    let outcome = fly(&setup, &mut law, &mut record)?;
    let required = prepared.final_heading;
    // The first plan is made at release; kept whole, and listed with the in-flight ones.
    let initial_plan = law.log.initial;
    let plan_count = law.log.seen;
    let in_flight: Vec<InFlightPlan> = law.log.plans.into_iter().map(|(_, p)| p).collect();
    Ok(FlightOutput {
        guidance: prepared.scenario.guidance.id(),
        landing_north_m: outcome.landing.x,
        landing_east_m: outcome.landing.y,
        miss_m: outcome.miss_distance,
        final_heading_deg: heading_to_deg(outcome.final_heading),
        required_heading_deg: heading_to_deg(required),
        heading_error_deg: rad_to_deg(libm::fabs(crate::frames::wrap_pi(
            outcome.final_heading - required,
        ))),
        touchdown_horizontal_mps: outcome.touchdown_ground_speed,
        touchdown_vertical_mps: outcome.touchdown_vertical_speed,
        flight_time_s: outcome.flight_time,
        bank_travel_deg: rad_to_deg(outcome.bank_travel),
        brake_travel: outcome.brake_travel,
        hash: format!("{:016x}", flight_hash(&record, &outcome)),
        phases: PHASE_NAMES.to_vec(),
        initial_plan,
        plan_count,
        plans: in_flight,
        opening: prepared.drop.as_ref().map(|d| d.opening),
        t_s: record.t.clone(),
        north_m: record.north.clone(),
        east_m: record.east.clone(),
        height_agl_m: record.height.clone(),
        heading_deg: record.heading.iter().map(|&h| heading_to_deg(h)).collect(),
        bank_deg: record.bank.iter().map(|&b| rad_to_deg(b)).collect(),
        brake: record.brake_increment.clone(),
        altitude_margin: record.altitude_margin.clone(),
        along_track_m: record.along_track_error.clone(),
        cross_track_m: record.cross_track_error.clone(),
        phase: record.phase.iter().map(|&p| phase_code(p)).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::guidance::Phase;
    use crate::planning::hybrid::PlanKind;

    // The outputs hold these names as strings; the TypeScript `Phase` and `PlanKind` unions are
    // generated from the enums' serde names: they must be the same strings.
    #[test]
    fn phase_and_plan_kind_names_are_the_enums_serde_names() {
        use Phase::*;
        for p in [
            EnergyManagement,
            MinimumControlEnergy,
            ModifiedDubins,
            Homing,
            FinalApproach,
            Flare,
            ShortDubins,
            StretchedDubins,
        ] {
            let name = PHASE_NAMES[phase_code(p) as usize];
            assert_eq!(serde_json::to_value(p).unwrap(), name);
            // The exported code is the enum's order, which `flight_hash` hashes: a new phase
            // goes last so that the others keep both.
            assert_eq!(phase_code(p), p as u8);
        }
        use PlanKind as K;
        for k in [
            K::EnergyManagement,
            K::MinimumControlEnergy,
            K::ModifiedDubins,
            K::Homing,
            K::ShortDubins,
            K::StretchedDubins,
        ] {
            assert_eq!(serde_json::to_value(k).unwrap(), k.id());
        }
    }
}
