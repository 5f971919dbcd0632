//! The front-facing operations on a [`Scenario`], shared by the CLI and the wasm bindings so both
//! stay thin: prepare (validate, parse the wind, choose the final heading), plan, margin map, best
//! release, simulate. Results are plain structs: scalars serialise with serde, bulk series are
//! `Vec<f64>` fields the fronts turn into typed arrays or tables.

use glam::DVec2;
use serde::Serialize;

use crate::error::Result;
use crate::frames::{heading_from_deg, heading_to_deg, rad_to_deg, PlanningFrame};
use crate::model::canopy::{Canopy, Performance};
use crate::model::flare::PlannedFlare;
use crate::planning::dubins::Config;
use crate::planning::hybrid::{Plan, Planner, Thresholds};
use crate::planning::release::{
    self, MarginMapSpec, ReleaseGeometry, ReleaseObjective, ReleasePoint, Track,
};
use crate::scenario::wind_source::ParseReport;
use crate::scenario::Scenario;
use crate::wind::cap::{apply_cap, WindAdjustment};
use crate::wind::drift::DriftTable;
use crate::wind::profile::WindProfile;

mod drop;
mod flight;

use flight::phase_code;

pub use drop::{
    canopy_start_for, drop_setup, guidance_config, guidance_config_for, open, truth_setup,
    DropConfig, TruthErrors,
};
pub use flight::{
    simulate, FlightOutput, InFlightPlan, MAX_FLIGHT_PLANS, MAX_PLAN_TRACKS, MAX_TRACK_SAMPLES,
    PHASE_NAMES,
};

/// `skip_serializing_if` of the output series (`Vec<f64>` per sample): serde always leaves them
/// out (the wasm bindings set them as typed arrays, the CLI writes them as CSV), while the
/// TypeScript declarations keep them (tsify would drop a `#[serde(skip)]` field).
pub(crate) fn set_by_bindings<T>(_: &T) -> bool {
    true
}

/// A validated scenario with everything derived from it once.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The scenario as given.
    pub scenario: Scenario,
    /// The nominal canopy.
    pub canopy: Canopy,
    /// The a priori wind (capped when the scenario says so).
    pub wind: WindProfile,
    /// What the wind parser understood (the winds as given, before any cap).
    pub wind_report: ParseReport,
    /// What the scenario's wind speed cap changed (`None`: the winds are the input's).
    pub wind_adjustment: Option<WindAdjustment>,
    /// Required final heading, radians (ground frame).
    pub final_heading: f64,
    /// Planning frame.
    pub frame: PlanningFrame,
    /// Drift table of the a priori wind for the nominal canopy.
    pub drift: DriftTable,
    /// The aircraft, deployment and opening state when the scenario has an `aircraft`
    /// ([`DropConfig`]); the guided flight then starts at the opening.
    pub drop: Option<DropConfig>,
}

impl Prepared {
    /// Validates and prepares a scenario.
    pub fn new(mut scenario: Scenario) -> Result<Self> {
        scenario.resolve_positions()?;
        scenario.validate()?;
        let canopy = scenario.canopy.build()?;
        let (wind, wind_report, wind_adjustment) = planning_wind(&scenario)?;
        let final_heading = match scenario.final_heading_deg {
            Some(deg) => heading_from_deg(deg),
            // Into the surface wind: the surface wind's from-direction (north in calm air).
            None => heading_from_deg(wind.wind_from_at(0.0).0),
        };
        let drift = DriftTable::new(&wind, &canopy);
        let drop = DropConfig::new(&scenario, &wind, &canopy)?;
        let prepared = Self {
            drop,
            frame: PlanningFrame::new(final_heading),
            canopy,
            wind,
            wind_report,
            wind_adjustment,
            final_heading,
            drift,
            scenario,
        };
        // A descent longer than the simulator's bound is refused here, not after planning.
        match crate::sim::drop::flight_time_bound(&drop_setup(&prepared)) {
            Err(crate::Error::InvalidParameter { field, message })
                if field == "drop.release_height_m" =>
            {
                Err(crate::Error::InvalidParameter {
                    field: "release.altitude_agl_m".into(),
                    message,
                })
            }
            Err(e) => Err(e),
            Ok(_) => Ok(prepared),
        }
    }

    /// Parses JSON and prepares it.
    pub fn from_json(text: &str) -> Result<Self> {
        Self::new(Scenario::from_json(text)?)
    }

    /// Planning performance for a descent from `height`: the density halfway down.
    pub fn performance(&self, height: f64) -> Performance {
        self.canopy.performance(self.wind.density(0.5 * height))
    }

    /// Where the guided flight starts: (ground position, height AGL, heading radians) — the
    /// opening state when the scenario has an `aircraft`, else the release.
    pub fn canopy_start(&self) -> (DVec2, f64, f64) {
        match &self.drop {
            Some(d) => (
                d.opening.position(),
                d.opening.height_agl_m,
                d.opening.heading,
            ),
            None => {
                let r = &self.scenario.release;
                (
                    DVec2::new(r.north_m, r.east_m),
                    r.altitude_agl_m,
                    heading_from_deg(r.heading_deg),
                )
            }
        }
    }

    /// The canopy start ([`Self::canopy_start`]) in the wind-fixed planning frame.
    pub fn release_config(&self) -> Config {
        self.plan_start(None).0
    }

    /// Where the first plan starts (the canopy start in the wind-fixed planning frame) and the
    /// height it has to lose, for a plan ending in `flare` ([`PlannedFlare::plan_from`]; `None`:
    /// at the ground).
    fn plan_start(&self, flare: Option<&PlannedFlare>) -> (Config, f64) {
        let (ground, h, heading) = self.canopy_start();
        let (start, tau_f) =
            crate::model::flare::plan_from(flare, self.drift.to_wind_fixed(ground, h), h);
        let p = self.frame.to_planning(start);
        let config = Config {
            x: p.x,
            y: p.y,
            psi: self.frame.heading_to_planning(heading),
        };
        (config, tau_f)
    }

    fn thresholds(&self) -> Thresholds {
        Thresholds {
            energy_management: self.scenario.options.energy_management_margin,
            min_control_energy: self.scenario.options.min_control_energy_margin,
        }
    }

    /// The flare the scenario's guidance flies at the end of its plans, for the nominal canopy
    /// at the ground's density (`landing_flare` with brake; [`crate::model::flare`]), and the
    /// offset and float its plans record ([`PlannedFlare`]) for a release with no wind-error
    /// estimate yet. `None` when the guidance does not flare.
    pub fn planned_flare(&self) -> Option<PlannedFlare> {
        let crate::guidance::variant::Law::Paper(settings) =
            self.scenario.guidance_law(self.scenario.guidance)
        else {
            return None;
        };
        if !(settings.additions.landing_flare && self.scenario.longitudinal_control) {
            return None;
        }
        crate::model::flare::release_flare(
            &self.canopy,
            self.wind.density(0.0),
            self.final_heading,
            |h| self.wind.wind(h),
        )
    }

    /// The release geometry for margin maps and track searches.
    fn release_geometry<'a>(&'a self, perf: &'a Performance) -> ReleaseGeometry<'a> {
        let r = &self.scenario.release;
        ReleaseGeometry {
            performance: perf,
            drift: &self.drift,
            frame: &self.frame,
            altitude: r.altitude_agl_m,
            heading: heading_from_deg(r.heading_deg),
            flare: self.planned_flare(),
        }
    }
}

/// The scenario's wind as the planner, the simulation and the Monte Carlo use it: the input
/// parsed, then the scenario's speed cap (if any) applied by its rule for the release height.
pub fn planning_wind(
    scenario: &Scenario,
) -> Result<(WindProfile, ParseReport, Option<WindAdjustment>)> {
    // `wind_source` applies `target.elevation_m` to every wind kind.
    let (wind, mut report) = scenario.wind_source()?.build()?;
    if report.format != "constant" {
        report
            .warnings
            .extend(crate::wind::coverage::release_warning(
                wind.wind_heights(),
                scenario.release.altitude_agl_m,
            ));
    }
    match scenario.wind_speed_cap_mps {
        Some(cap) => {
            let (capped, adjustment) = apply_cap(
                &wind,
                cap,
                scenario.wind_speed_cap_rule,
                scenario.release.altitude_agl_m,
            );
            Ok((capped, report, adjustment))
        }
        None => Ok((wind, report, None)),
    }
}

/// One wind level as the planner uses it, for the fronts' wind views.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
pub struct UsedWindLevel {
    /// Height, m AGL.
    pub height_agl_m: f64,
    /// From-direction, degrees true.
    pub from_deg: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Toward component north, m/s.
    pub toward_north_mps: f64,
    /// Toward component east, m/s.
    pub toward_east_mps: f64,
}

/// The winds the planner uses and what the cap changed (what the wind views draw).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
pub struct WindUsed {
    /// Every wind level, ascending, after the cap.
    pub levels: Vec<UsedWindLevel>,
    /// Ground elevation, m MSL.
    pub ground_elevation_m: f64,
    /// What the cap changed (`None`: the winds are the input's).
    pub adjustment: Option<WindAdjustment>,
    /// Set when the winds stop below the release (the top level's wind is held up to it,
    /// [`crate::wind::coverage::release_warning`]): the one coverage warning that needs the
    /// scenario, so [`parse_wind`]'s report cannot hold it.
    pub release_warning: Option<String>,
}

/// [`WindUsed`] of a scenario.
pub fn wind_used(scenario: &Scenario) -> Result<WindUsed> {
    scenario.validate()?;
    let (wind, report, adjustment) = planning_wind(scenario)?;
    let release_warning = if report.format == "constant" {
        None
    } else {
        crate::wind::coverage::release_warning(wind.wind_heights(), scenario.release.altitude_agl_m)
            .map(|w| w.message)
    };
    let levels = wind
        .levels()
        .map(|l| {
            let (from_deg, speed_mps) = crate::frames::wind_from(l.toward);
            UsedWindLevel {
                height_agl_m: l.height_agl,
                from_deg,
                speed_mps,
                toward_north_mps: l.toward.x,
                toward_east_mps: l.toward.y,
            }
        })
        .collect();
    Ok(WindUsed {
        levels,
        ground_elevation_m: wind.ground_elevation(),
        adjustment,
        release_warning,
    })
}

/// A plan as the fronts show it.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
pub struct PlanOutput {
    /// `energy-management`, `minimum-control-energy`, `modified-dubins`, `homing`,
    /// `short-dubins` or `stretched-dubins`.
    #[cfg_attr(feature = "ts", tsify(type = "PlanKind"))]
    pub kind: &'static str,
    /// η ≥ 0.
    pub reachable: bool,
    /// η (eq. 65) of the path planned.
    pub altitude_margin: f64,
    /// Altitude to lose, m. For a plan the `adaptive` guidance made with its strong-wind
    /// reserve (`strong_wind_reserve`), the energy height it was made at: its path (η, `tau_m`)
    /// covers that less the reserve, which is left at the path's end.
    pub tau_f_m: f64,
    /// τ_min, m.
    pub tau_min_m: f64,
    /// τ_360, m.
    pub tau_360_m: f64,
    /// The minimum-τ Dubins word.
    pub word: Option<String>,
    /// Required final heading, degrees true.
    pub final_heading_deg: f64,
    /// Turn radius at the planning limit, m.
    pub planning_turn_radius_m: f64,
    /// Turn radius at full ψ̇max, m (the R_min circles).
    pub min_turn_radius_m: f64,
    /// Surface wind from-direction, degrees.
    pub surface_wind_from_deg: f64,
    /// Surface wind speed, m/s (after the cap, if any: the wind planned with).
    pub surface_wind_mps: f64,
    /// What the scenario's wind speed cap changed (`null`: the winds are the input's).
    pub wind_adjustment: Option<WindAdjustment>,
    /// Height where the plan ends and the landing flare starts, m (0: no flare). The series
    /// go on past the plan's end with the flare's float, straight along the final heading to
    /// touchdown.
    pub flare_height_m: f64,
    /// τ per sample, m.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub tau_m: Vec<f64>,
    /// Ground frame north per sample, m.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub north_m: Vec<f64>,
    /// Ground frame east per sample, m.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub east_m: Vec<f64>,
    /// Height AGL per sample, m.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub height_agl_m: Vec<f64>,
    /// Ground heading per sample, degrees true.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub heading_deg: Vec<f64>,
    /// Reference bank per sample, degrees (positive right).
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub bank_deg: Vec<f64>,
    /// Wind-fixed planning x per sample, m.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub wind_fixed_x_m: Vec<f64>,
    /// Wind-fixed planning y per sample, m.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub wind_fixed_y_m: Vec<f64>,
}

impl PlanOutput {
    /// The bulk series by name, for typed arrays and CSV.
    pub fn series(&self) -> [(&'static str, &[f64]); 8] {
        [
            ("tau_m", &self.tau_m),
            ("north_m", &self.north_m),
            ("east_m", &self.east_m),
            ("height_agl_m", &self.height_agl_m),
            ("heading_deg", &self.heading_deg),
            ("bank_deg", &self.bank_deg),
            ("wind_fixed_x_m", &self.wind_fixed_x_m),
            ("wind_fixed_y_m", &self.wind_fixed_y_m),
        ]
    }

    /// Converts a core plan.
    pub(crate) fn from_plan(prepared: &Prepared, plan: &Plan) -> Self {
        let (from, speed) = prepared.wind.wind_from_at(0.0);
        let perf = prepared.performance(plan.reference.start_height);
        let track = plan_ground_track(prepared, plan);
        let pts = &plan.reference.points;
        // With a flare the series go on past the reference's end: the float, straight along
        // the final heading down to touchdown.
        let tail = |f: &dyn Fn(f64) -> f64| -> Vec<f64> {
            let n = FLARE_SAMPLES * usize::from(plan.flare.is_some());
            (1..=n)
                .map(|k| f(k as f64 / FLARE_SAMPLES as f64))
                .collect()
        };
        let last = pts.last().copied();
        let flare_height = plan.flare.map_or(0.0, |f| f.height);
        let float = plan
            .flare
            .map_or(DVec2::ZERO, |f| prepared.frame.to_planning(f.float));
        let series = |head: Vec<f64>, f: &dyn Fn(f64) -> f64| {
            let mut v = head;
            v.extend(tail(f));
            v
        };
        let end_tau = last.map_or(0.0, |p| p.tau);
        let end_heading = last.map_or(0.0, |p| {
            heading_to_deg(prepared.frame.heading_to_ground(p.psi))
        });
        let (end_x, end_y) = last.map_or((0.0, 0.0), |p| (p.x, p.y));
        Self {
            kind: plan.kind.id(),
            reachable: plan.reachable,
            altitude_margin: plan.altitude_margin,
            tau_f_m: plan.tau_f,
            tau_min_m: plan.tau_min,
            tau_360_m: plan.tau_360,
            word: plan.word.map(|w| w.label().to_string()),
            final_heading_deg: heading_to_deg(prepared.final_heading),
            planning_turn_radius_m: perf.min_radius,
            min_turn_radius_m: prepared.canopy.min_turn_radius(),
            surface_wind_from_deg: from,
            surface_wind_mps: speed,
            wind_adjustment: prepared.wind_adjustment.clone(),
            flare_height_m: flare_height,
            tau_m: series(pts.iter().map(|p| p.tau).collect(), &|f| {
                end_tau + f * flare_height
            }),
            north_m: track.iter().map(|(g, _)| g.x).collect(),
            east_m: track.iter().map(|(g, _)| g.y).collect(),
            height_agl_m: track.iter().map(|(_, h)| *h).collect(),
            heading_deg: series(
                pts.iter()
                    .map(|p| heading_to_deg(prepared.frame.heading_to_ground(p.psi)))
                    .collect(),
                &|_| end_heading,
            ),
            bank_deg: series(pts.iter().map(|p| rad_to_deg(p.bank)).collect(), &|_| 0.0),
            wind_fixed_x_m: series(pts.iter().map(|p| p.x).collect(), &|f| end_x + f * float.x),
            wind_fixed_y_m: series(pts.iter().map(|p| p.y).collect(), &|f| end_y + f * float.y),
        }
    }
}

/// Samples [`PlanOutput`] and the in-flight tracks add after a plan's end for its flare.
const FLARE_SAMPLES: usize = 8;

/// The ground track of `plan` (position, height per sample): its wind-fixed reference less
/// eq. 30's drift at each sample's height, and, when it ends in a flare, less the flare's
/// offset and followed by [`FLARE_SAMPLES`] samples of the float down to touchdown.
pub(crate) fn plan_ground_track(prepared: &Prepared, plan: &Plan) -> Vec<(DVec2, f64)> {
    let mut track = plan
        .reference
        .ground_track(&prepared.frame, &prepared.drift);
    if let Some(flare) = plan.flare {
        for (g, _) in &mut track {
            *g -= flare.offset;
        }
        if let Some(&(end, _)) = track.last() {
            for k in 1..=FLARE_SAMPLES {
                let f = k as f64 / FLARE_SAMPLES as f64;
                track.push((end + flare.float * f, flare.height * (1.0 - f)));
            }
        }
    }
    track
}

/// Plans the drop from the release (the first plan the guidance would make).
pub fn plan(prepared: &Prepared) -> Result<PlanOutput> {
    let h = prepared.canopy_start().1;
    let samples = prepared.scenario.options.reference_samples;
    let mut planner = Planner::new(prepared.performance(h), prepared.thresholds(), samples);
    // Just out of reach the guidance's first plan is the short Dubins one when its additions
    // say so (`short_dubins_approach`), and the stretched one where nothing else plans
    // (`stretched_dubins_fallback`), as here; this planner's other settings stay the paper
    // planner's defaults, so its η (and the window's edges) can differ slightly from the
    // guidance's (energy height, τ_360 at the planning rate).
    if let crate::guidance::variant::Law::Paper(settings) =
        prepared.scenario.guidance_law(prepared.scenario.guidance)
    {
        settings.additions.set_planner_kinds(
            &mut planner,
            prepared.scenario.longitudinal_control,
            prepared.canopy.bank_time_constant,
        );
    }
    // With a flare the plan ends at its height, short of the target by its float (as the
    // guidance plans, `guidance/paper/flare.rs`).
    let flare = prepared.planned_flare();
    let (start, tau_f) = prepared.plan_start(flare.as_ref());
    let mut plan = Plan::with_capacity(samples);
    planner
        .plan(start, h, tau_f, &mut plan)
        .map_err(|f| crate::Error::Planning(f.reasons.join("; ")))?;
    plan.flare = flare;
    Ok(PlanOutput::from_plan(prepared, &plan))
}

/// A margin map over release points.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[cfg_attr(feature = "ts", tsify(rename = "MarginMap"))]
pub struct MarginMapOutput {
    /// Cells per side.
    pub resolution: usize,
    /// Half the side, m.
    pub half_width_m: f64,
    /// Release altitude, m AGL.
    pub altitude_agl_m: f64,
    /// Release heading, degrees.
    pub heading_deg: f64,
    /// Share of cells with η ≥ 0.
    pub feasible_fraction: f64,
    /// Height where the guidance's plans end and its landing flare starts, m (0: no flare); η
    /// counts the height above it ([`PlannedFlare::plan_from`]).
    pub flare_height_m: f64,
    /// η per cell, index `i_north * resolution + i_east`.
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub eta: Vec<f64>,
}

/// η over a square of release points centred on the target.
pub fn margin_map(prepared: &Prepared, spec: &MarginMapSpec) -> Result<MarginMapOutput> {
    let r = &prepared.scenario.release;
    let perf = prepared.performance(r.altitude_agl_m);
    let mut eta = Vec::new();
    let geometry = prepared.release_geometry(&perf);
    release::margin_map(&geometry, spec, &mut eta)?;
    let feasible = eta.iter().filter(|&&e| e >= 0.0).count();
    Ok(MarginMapOutput {
        resolution: spec.resolution,
        half_width_m: spec.half_width_m,
        altitude_agl_m: r.altitude_agl_m,
        heading_deg: r.heading_deg,
        feasible_fraction: feasible as f64 / eta.len().max(1) as f64,
        flare_height_m: geometry.flare.map_or(0.0, |f| f.height),
        eta,
    })
}

/// Best release along an aircraft track.
pub fn best_release(
    prepared: &Prepared,
    track: &Track,
    objective: ReleaseObjective,
) -> Result<Option<ReleasePoint>> {
    let perf = prepared.performance(prepared.scenario.release.altitude_agl_m);
    release::best_release(&prepared.release_geometry(&perf), track, objective)
}

/// Glide performance of a canopy: validated figures the page shows.
#[derive(Debug, Clone, Copy, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
pub struct GlidePerformance {
    /// Straight-glide angle γ_G, degrees (negative).
    pub glide_angle_deg: f64,
    /// Straight-glide sink rate at the reference density, m/s.
    pub sink_rate_mps: f64,
    /// Minimum turn radius at full ψ̇max, m.
    pub min_turn_radius_m: f64,
    /// Turn radius at the planning limit, m.
    pub planning_turn_radius_m: f64,
    /// Altitude a full turn at the planning limit costs, m (τ_360).
    pub altitude_per_turn_m: f64,
}

/// Validates a canopy and computes its glide performance at its reference density.
pub fn glide_performance(spec: &crate::scenario::canopy::CanopySpec) -> Result<GlidePerformance> {
    let c = spec.build()?;
    let perf = c.performance(c.reference_density);
    Ok(GlidePerformance {
        glide_angle_deg: rad_to_deg(c.glide_angle()),
        sink_rate_mps: c.straight_sink_rate(c.reference_density),
        min_turn_radius_m: c.min_turn_radius(),
        planning_turn_radius_m: perf.min_radius,
        altitude_per_turn_m: perf.tau_360(),
    })
}

/// Parses pasted wind text (any supported format) and reports what was understood.
pub fn parse_wind(
    text: &str,
    pick: Option<usize>,
    ground_elevation_m: Option<f64>,
) -> Result<WindParse> {
    parse_wind_chosen(
        text,
        WindChoice {
            pick,
            ground_elevation_m,
            ..WindChoice::default()
        },
    )
}

/// Which sounding of a pasted input, and the ground under it (the optional fields of a
/// `sounding` wind document).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WindChoice {
    /// Index among the soundings left by `station` and `time`.
    pub pick: Option<usize>,
    /// Ground elevation, m MSL.
    pub ground_elevation_m: Option<f64>,
    /// Station identifier or number.
    pub station: Option<String>,
    /// Time, ISO 8601 UTC.
    pub time: Option<String>,
}

/// [`parse_wind`] with a station and time as well.
pub(crate) fn parse_wind_chosen(text: &str, choice: WindChoice) -> Result<WindParse> {
    let source = crate::scenario::wind_source::WindSource::Sounding {
        text: text.to_string(),
        pick: choice.pick,
        ground_elevation_m: choice.ground_elevation_m,
        station: choice.station,
        time: choice.time,
    };
    let (_, report) = source.build()?;
    Ok(WindParse {
        report,
        soundings: crate::wind::sounding::list_soundings(text).unwrap_or_default(),
    })
}

/// The soundings a pasted input holds (the stations of an FB product, the hours of a forecast,
/// the soundings of a page): what a user chooses `station`, `time` or `pick` from.
pub fn list_soundings(text: &str) -> Result<Vec<crate::wind::sounding::SoundingSummary>> {
    crate::wind::sounding::list_soundings(text)
}

/// Sounding `pick` of a page of several as a text of its own, the other soundings' lines emptied
/// (`wind::sounding::single`): what a share link keeps instead of the page. `None` when the
/// input holds one sounding or its format does not keep soundings as runs of lines.
pub fn single_sounding_text(text: &str, pick: usize) -> Result<Option<String>> {
    crate::wind::sounding::single::single_sounding_text(text, pick)
}

/// What [`parse_wind`] understood, plus the list of soundings of a multi-sounding input.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[cfg_attr(feature = "ts", tsify(rename = "WindReport"))]
pub struct WindParse {
    /// The report of the chosen sounding.
    #[serde(flatten)]
    pub report: ParseReport,
    /// Every sounding of the input (one entry for single-sounding inputs).
    pub soundings: Vec<crate::wind::sounding::SoundingSummary>,
}

/// A navigation fix as the JS API and hardware-in-the-loop rigs send it (edge units).
#[derive(Debug, Clone, Copy, serde::Deserialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(deny_unknown_fields)]
pub struct NavigationInput {
    /// Time since release, s.
    pub time_s: f64,
    /// m north of the target.
    pub north_m: f64,
    /// m east of the target.
    pub east_m: f64,
    /// Height above the target's ground, m.
    pub height_agl_m: f64,
    /// Heading, degrees true.
    pub heading_deg: f64,
    /// Ground velocity north, m/s.
    #[serde(default)]
    #[serde(alias = "ground_velocity_north_ms")]
    pub ground_velocity_north_mps: f64,
    /// Ground velocity east, m/s.
    #[serde(default)]
    #[serde(alias = "ground_velocity_east_ms")]
    pub ground_velocity_east_mps: f64,
}

impl NavigationInput {
    /// Validates and converts to SI.
    pub fn to_navigation(&self) -> Result<crate::guidance::Navigation> {
        use crate::error::check_finite;
        check_finite("navigation.time_s", self.time_s)?;
        check_finite("navigation.north_m", self.north_m)?;
        check_finite("navigation.east_m", self.east_m)?;
        check_finite("navigation.height_agl_m", self.height_agl_m)?;
        check_finite("navigation.heading_deg", self.heading_deg)?;
        check_finite(
            "navigation.ground_velocity_north_mps",
            self.ground_velocity_north_mps,
        )?;
        check_finite(
            "navigation.ground_velocity_east_mps",
            self.ground_velocity_east_mps,
        )?;
        Ok(crate::guidance::Navigation {
            time: self.time_s,
            position: DVec2::new(self.north_m, self.east_m),
            height: self.height_agl_m,
            heading: heading_from_deg(self.heading_deg),
            ground_velocity: DVec2::new(
                self.ground_velocity_north_mps,
                self.ground_velocity_east_mps,
            ),
        })
    }
}

/// A guidance command at the edge (degrees).
#[derive(Debug, Clone, Copy, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[cfg_attr(feature = "ts", tsify(rename = "GuidanceCommand"))]
pub struct CommandOutput {
    /// Commanded bank σ, degrees (positive right).
    pub bank_deg: f64,
    /// Commanded longitudinal control ε (brake fraction relative to trim).
    pub longitudinal: f64,
    /// Guidance phase.
    #[cfg_attr(feature = "ts", tsify(type = "Phase"))]
    pub phase: &'static str,
    /// Current altitude margin η (NaN when not applicable).
    pub altitude_margin: f64,
    /// Along-track error, m.
    pub along_track_m: f64,
    /// Cross-track error, m.
    pub cross_track_m: f64,
}

impl CommandOutput {
    /// From a command and the law's status.
    pub fn new(command: crate::guidance::Command, status: crate::guidance::GuidanceStatus) -> Self {
        Self {
            bank_deg: rad_to_deg(command.bank),
            longitudinal: command.longitudinal,
            phase: PHASE_NAMES[phase_code(status.phase) as usize],
            altitude_margin: status.altitude_margin,
            along_track_m: status.along_track_error,
            cross_track_m: status.cross_track_error,
        }
    }
}
