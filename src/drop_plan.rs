//! Drop planning at the fronts (beyond the paper): the scenario's `aircraft`, `deployment`,
//! `run_in` and `reach_map` mapped onto the core ([`crate::deployment`],
//! [`crate::planning::carp`], [`crate::planning::reach`]); the CLI and wasm bindings call these.
//!
//! With `aircraft` the release point is `release.north_m`/`east_m` (where the aircraft is when
//! it releases) and the aircraft's altitude and heading replace `release.altitude_agl_m` and
//! `release.heading_deg`. With `deployment` as well the guided flight (plan, simulate, Monte
//! Carlo) starts at the opening state; without it the canopy flies at trim at the release
//! point. Documents with neither load and fly as before.

use glam::DVec2;
use serde::Serialize;

use crate::api::Prepared;
/// The drop of a prepared scenario is built in [`crate::api`] (one builder for every front);
/// re-exported here, where it was first written.
pub use crate::api::{canopy_start_for, open, DropConfig};
use crate::error::{invalid, Result};
use crate::frames::PlanningFrame;
use crate::model::canopy::Canopy;
use crate::model::flare::PlannedFlare;
use crate::planning::carp::{self, CarpResult, RunIn, TrackPoint};
use crate::planning::reach::{self, ReachMapSpec, ReachSetup, Realisation, Segment};
use crate::wind::drift::DriftTable;
use crate::wind::profile::WindProfile;

pub use crate::scenario::geo::lat_lon;

fn require(prepared: &Prepared, what: &str) -> Result<DropConfig> {
    prepared.drop.clone().ok_or_else(|| {
        invalid(
            "aircraft",
            format!("{what} needs the scenario's `aircraft`"),
        )
    })
}

/// η at the opening state for releases along a run: the deployment offset is the same for
/// every release point (the wind depends on height only).
struct OpeningMargin {
    offset: DVec2,
    height: f64,
    psi: f64,
    perf: crate::model::canopy::Performance,
    drift: DVec2,
    frame: PlanningFrame,
    /// The guidance's landing flare: η counts from where its plans end.
    flare: Option<PlannedFlare>,
}

impl OpeningMargin {
    fn new(prepared: &Prepared, cfg: &DropConfig) -> Self {
        let o = &cfg.opening;
        Self {
            offset: o.position() - cfg.aircraft.position,
            height: o.height_agl_m,
            psi: prepared.frame.heading_to_planning(o.heading),
            perf: prepared.performance(o.height_agl_m),
            drift: prepared.drift.drift(o.height_agl_m),
            frame: prepared.frame,
            flare: prepared.planned_flare(),
        }
    }

    fn eta(&self, release: DVec2) -> f64 {
        let (start, tau_f) = crate::model::flare::plan_from(
            self.flare.as_ref(),
            release + self.offset + self.drift,
            self.height,
        );
        let p = self.frame.to_planning(start);
        crate::planning::dubins::altitude_margin_for(
            &self.perf,
            crate::planning::dubins::Config {
                x: p.x,
                y: p.y,
                psi: self.psi,
            },
            tau_f,
        )
        .map_or(f64::NAN, |m| m.eta)
    }
}

/// A track point with its opening point and, when the target is located, lat/lon.
#[derive(Debug, Clone, Copy, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
pub struct TrackPointOutput {
    /// The point on the run-in.
    #[serde(flatten)]
    pub point: TrackPoint,
    /// Latitude of the release point, degrees (when the target is located).
    pub latitude_deg: Option<f64>,
    /// Longitude, degrees.
    pub longitude_deg: Option<f64>,
    /// Where the canopy flies (opening point), m north.
    pub opening_north_m: f64,
    /// Opening point, m east.
    pub opening_east_m: f64,
}

/// A release window at the fronts.
#[derive(Debug, Clone, Copy, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
pub struct WindowOutput {
    /// Green light.
    pub green: TrackPointOutput,
    /// Red light.
    pub red: TrackPointOutput,
    /// The window holds at the entry point already.
    pub open_at_entry: bool,
    /// The window still holds at the run-in's end.
    pub open_at_end: bool,
    /// Red − green, s.
    pub duration_s: f64,
}

/// CARP and release windows of the scenario's run-in.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[cfg_attr(feature = "ts", tsify(rename = "Carp"))]
pub struct CarpOutput {
    /// The CARP (null when nothing on the run-in reaches the target with the reserve).
    pub carp: Option<TrackPointOutput>,
    /// Every window, in track order.
    pub windows: Vec<WindowOutput>,
    /// η required at opening.
    pub reserve: f64,
    /// Run-in entry point, m north / east.
    pub entry_north_m: f64,
    /// Entry, m east.
    pub entry_east_m: f64,
    /// Run-in heading, degrees true.
    pub heading_deg: f64,
    /// Run-in length, m.
    pub length_m: f64,
    /// Ground speed, m/s.
    pub ground_speed_mps: f64,
    /// Release height AGL, m.
    pub altitude_agl_m: f64,
    /// The deployment of any release on this run-in: opening point minus release point, m.
    pub opening_offset_north_m: f64,
    /// Opening offset east, m.
    pub opening_offset_east_m: f64,
    /// Opening height AGL, m.
    pub opening_height_agl_m: f64,
    /// Opening heading, degrees true.
    pub opening_heading_deg: f64,
    /// Deployment time, s.
    pub deployment_time_s: f64,
    /// Height where the guidance's plans end and its landing flare starts, m (0: no flare);
    /// η counts the height above it, from a start moved by what the flare floats beyond the
    /// glide it replaces ([`PlannedFlare::offset`]).
    pub flare_height_m: f64,
    /// η evaluations made.
    pub evaluations: usize,
}

/// The validated run-in of a prepared scenario.
pub fn run_in(prepared: &Prepared) -> Result<(RunIn, DropConfig, carp::RunInSpec)> {
    let cfg = require(prepared, "carp")?;
    let spec = prepared
        .scenario
        .run_in
        .ok_or_else(|| invalid("run_in", "carp needs the scenario's `run_in`"))?;
    let r = spec.build(cfg.aircraft.heading, cfg.aircraft.ground_speed)?;
    Ok((r, cfg, spec))
}

/// CARP and window in the core's form, with the η function it used (for tests).
pub fn carp_core(prepared: &Prepared) -> Result<(CarpResult, RunIn, impl Fn(DVec2) -> f64)> {
    let (r, cfg, spec) = run_in(prepared)?;
    let m = OpeningMargin::new(prepared, &cfg);
    let result = carp::carp(&r, spec.reserve, spec.objective, |p| m.eta(p));
    Ok((result, r, move |p| m.eta(p)))
}

/// CARP and release windows of the scenario's run-in (aircraft altitude, heading and ground
/// speed; η at the opening state ≥ `run_in.reserve`).
pub fn carp(prepared: &Prepared) -> Result<CarpOutput> {
    let (r, cfg, spec) = run_in(prepared)?;
    let m = OpeningMargin::new(prepared, &cfg);
    let result = carp::carp(&r, spec.reserve, spec.objective, |p| m.eta(p));
    let target = prepared.scenario.target;
    let out = |p: TrackPoint| {
        let ne = DVec2::new(p.north_m, p.east_m);
        let ll = target.map(|t| lat_lon(&t, ne));
        TrackPointOutput {
            point: p,
            latitude_deg: ll.map(|x| x.0),
            longitude_deg: ll.map(|x| x.1),
            opening_north_m: p.north_m + m.offset.x,
            opening_east_m: p.east_m + m.offset.y,
        }
    };
    Ok(CarpOutput {
        carp: result.carp.map(out),
        windows: result
            .windows
            .iter()
            .map(|w| WindowOutput {
                green: out(w.green),
                red: out(w.red),
                open_at_entry: w.open_at_entry,
                open_at_end: w.open_at_end,
                duration_s: w.red.time_s - w.green.time_s,
            })
            .collect(),
        reserve: spec.reserve,
        entry_north_m: r.entry.x,
        entry_east_m: r.entry.y,
        heading_deg: crate::frames::heading_to_deg(r.heading),
        length_m: r.length,
        ground_speed_mps: r.ground_speed,
        altitude_agl_m: cfg.aircraft.height,
        opening_offset_north_m: m.offset.x,
        opening_offset_east_m: m.offset.y,
        opening_height_agl_m: cfg.opening.height_agl_m,
        opening_heading_deg: cfg.opening.heading_deg,
        deployment_time_s: cfg.opening.time_s,
        flare_height_m: m.flare.map_or(0.0, |f| f.height),
        evaluations: result.evaluations,
    })
}

/// A probability-of-reach map being computed row by row (a Web Worker steps it).
#[derive(Debug, Clone)]
pub struct ReachMapJob {
    spec: ReachMapSpec,
    frame: PlanningFrame,
    realisations: Vec<Realisation>,
    /// Realisations whose deployment failed (ground first) or whose flare could not be
    /// predicted: counted as not reaching.
    failed_realisations: usize,
    /// The guidance's flare height, m (0: none).
    flare_height: f64,
    probability: Vec<f64>,
    rows_done: usize,
}

/// Progress of a [`ReachMapJob`].
#[derive(Debug, Clone, Copy, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
pub struct ReachProgress {
    /// Rows done.
    pub rows_done: usize,
    /// Rows in all.
    pub rows: usize,
    /// All rows done.
    pub finished: bool,
}

/// A finished reach map.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[cfg_attr(feature = "ts", tsify(rename = "ReachMapResult"))]
pub struct ReachMapOutput {
    /// The grid and dispersions used.
    #[cfg_attr(feature = "ts", tsify(type = "Required<ReachMapSpec>"))]
    pub spec: ReachMapSpec,
    /// Realisations whose deployment reached the ground first, or whose flare could not be
    /// predicted (counted as not reaching).
    pub failed_realisations: usize,
    /// Height where the guidance's plans end and its landing flare starts, m (0: no flare): a
    /// realisation reaches when its η above this height, from a start moved by its own canopy's
    /// flare offset ([`PlannedFlare`]), is at least the reserve.
    pub flare_height_m: f64,
    /// Largest probability on the grid.
    pub max_probability: f64,
    /// Contour pieces per level ("0.5", "0.9", "0.99"): [north, east, north, east] each.
    pub contours: Vec<ContourOutput>,
    /// Probability per point, index `i_north * resolution + i_east` (points include the edges).
    #[serde(skip_serializing_if = "crate::api::set_by_bindings")]
    #[cfg_attr(feature = "ts", tsify(type = "Float64Array"))]
    pub probability: Vec<f64>,
}

/// The contour of one probability level.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
pub struct ContourOutput {
    /// Probability level.
    pub level: f64,
    /// Pieces, each [north₁, east₁, north₂, east₂], m.
    pub segments: Vec<[f64; 4]>,
}

/// The contour levels reported.
pub const CONTOUR_LEVELS: [f64; 3] = [0.5, 0.9, 0.99];

impl ReachMapJob {
    /// Prepares the realisations (`spec` overrides the scenario's `reach_map`; both absent: the
    /// defaults of [`ReachMapSpec`]).
    pub fn new(prepared: &Prepared, spec: Option<ReachMapSpec>) -> Result<Self> {
        let spec = spec.or(prepared.scenario.reach_map).unwrap_or_default();
        spec.validate()?;
        let cfg = require(prepared, "reach-map")?;
        Self::with(
            &prepared.canopy,
            &prepared.wind,
            &prepared.drift,
            &prepared.frame,
            &cfg,
            prepared.planned_flare().map(|f| f.height),
            spec,
        )
    }

    /// From the parts; `flare_height` is where the guidance's plans end and its flare starts
    /// (the nominal canopy's, [`Prepared::planned_flare`]; `None`: no flare): every realisation
    /// flares from there, floating as its own canopy does.
    pub fn with(
        canopy: &Canopy,
        wind: &WindProfile,
        drift: &DriftTable,
        frame: &PlanningFrame,
        cfg: &DropConfig,
        flare_height: Option<f64>,
        spec: ReachMapSpec,
    ) -> Result<Self> {
        spec.validate()?;
        let mut aircraft = cfg.aircraft;
        aircraft.position = DVec2::ZERO;
        let setup = ReachSetup {
            canopy,
            wind,
            drift,
            frame,
            deployment: cfg.deployment.as_ref(),
            aircraft,
            flare_height,
        };
        let mut realisations = Vec::with_capacity(spec.realisations);
        let mut failed = 0;
        for k in 0..spec.realisations {
            match reach::realisation(&setup, &spec, k) {
                Ok(r) => realisations.push(r),
                Err(_) => failed += 1,
            }
        }
        Ok(Self {
            spec,
            frame: *frame,
            realisations,
            failed_realisations: failed,
            flare_height: flare_height.unwrap_or(0.0),
            probability: Vec::with_capacity(spec.resolution * spec.resolution),
            rows_done: 0,
        })
    }

    /// Probability at one release point.
    pub fn probability_at(&self, point: DVec2) -> f64 {
        let n = self.spec.realisations as f64;
        reach::probability(&self.realisations, &self.frame, point) * self.realisations.len() as f64
            / n
    }

    /// The realisations (for checks).
    pub fn realisations(&self) -> &[Realisation] {
        &self.realisations
    }

    /// Computes the next `rows` rows (north index) of the grid.
    pub fn step(&mut self, rows: usize) -> ReachProgress {
        let n = self.spec.resolution;
        let end = self.rows_done.saturating_add(rows).min(n);
        for i in self.rows_done..end {
            for j in 0..n {
                let p = self.probability_at(self.spec.point(i, j));
                self.probability.push(p);
            }
        }
        self.rows_done = end;
        self.progress()
    }

    /// Probabilities of rows `start..start + count` (clamped to the grid), row-major: what one
    /// of several workers computes; it does not change the job's progress.
    pub fn rows(&self, start: usize, count: usize) -> Vec<f64> {
        let n = self.spec.resolution;
        let end = start.saturating_add(count).min(n);
        let mut out = Vec::with_capacity(end.saturating_sub(start) * n);
        for i in start.min(end)..end {
            for j in 0..n {
                out.push(self.probability_at(self.spec.point(i, j)));
            }
        }
        out
    }

    /// Progress so far.
    pub fn progress(&self) -> ReachProgress {
        let rows = self.spec.resolution;
        ReachProgress {
            rows_done: self.rows_done,
            rows,
            finished: self.rows_done >= rows,
        }
    }

    /// The map (computing any rows left).
    pub fn result(&mut self) -> ReachMapOutput {
        self.step(usize::MAX);
        let spec = self.spec;
        let mut segments: Vec<Segment> = Vec::new();
        let contours = CONTOUR_LEVELS
            .iter()
            .map(|&level| {
                reach::contour(
                    &self.probability,
                    spec.resolution,
                    level,
                    |i, j| spec.point(i, j),
                    &mut segments,
                );
                ContourOutput {
                    level,
                    segments: segments
                        .iter()
                        .map(|s| [s[0].x, s[0].y, s[1].x, s[1].y])
                        .collect(),
                }
            })
            .collect();
        ReachMapOutput {
            spec,
            failed_realisations: self.failed_realisations,
            flare_height_m: self.flare_height,
            max_probability: self.probability.iter().copied().fold(0.0, f64::max),
            contours,
            probability: self.probability.clone(),
        }
    }
}

/// The scenario's probability-of-reach map in one call.
pub fn reach_map(prepared: &Prepared, spec: Option<ReachMapSpec>) -> Result<ReachMapOutput> {
    Ok(ReachMapJob::new(prepared, spec)?.result())
}

/// One closed-loop drop of realisation `index` of `spec` from a release at `release` (the check
/// of the reach map against the full flight): the realisation's deployment in its biased wind,
/// then the truth model with its mass and C_L factors and the constant wind bias (no random-walk
/// wind error, no navigation errors), flown by the scenario's guidance told the a priori wind
/// and the nominal canopy. Returns the miss distance, m (`Err` when the deployment or the
/// flight fails).
pub fn closed_loop_miss(
    prepared: &Prepared,
    spec: &ReachMapSpec,
    index: usize,
    release: DVec2,
    record: &mut crate::sim::drop::FlightRecord,
) -> Result<f64> {
    let cfg = require(prepared, "reach check")?;
    let d = reach::draw(spec, index);
    let setup = ReachSetup {
        canopy: &prepared.canopy,
        wind: &prepared.wind,
        drift: &prepared.drift,
        frame: &prepared.frame,
        deployment: cfg.deployment.as_ref(),
        aircraft: cfg.aircraft,
        flare_height: None,
    };
    let (_, start, height, heading) = reach::realisation_opening(&setup, &d, release)?;
    let levels: Vec<_> = prepared
        .wind
        .levels()
        .map(|mut l| {
            l.toward += d.wind_bias;
            l
        })
        .collect();
    let truth_wind = WindProfile::new(
        levels,
        prepared.wind.density_levels().collect(),
        prepared.wind.ground_elevation(),
    )?;
    let mut drop = crate::api::drop_setup(prepared);
    drop.wind = truth_wind;
    drop.release_north = start.x;
    drop.release_east = start.y;
    drop.release_height = height;
    drop.release_heading = heading;
    drop.dispersions = crate::sim::truth::TruthFactors {
        mass_factor: d.mass_factor,
        lift_factor: d.lift_factor,
        drag_factor: 1.0,
    };
    drop.wind_error = crate::sim::wind_error::WindErrorConfig::none();
    drop.navigation = crate::sim::navigation::NavigationErrorConfig::none();
    let mut law = crate::guidance::select::Guidance::new(crate::api::guidance_config(prepared))?;
    let outcome = crate::sim::drop::fly(&drop, &mut law, record)?;
    Ok(outcome.miss_distance)
}
