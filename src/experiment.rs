//! The paper's Monte Carlo experiment (Sec. VI, Figs. 10–15), run side by side with the baseline
//! guidance laws: six cases × two control modes × three guidance laws, 100 drops each by default.
//!
//! Protocol (Sec. VI): release at 600 m (Parafoil 1) or 1200 m (Parafoil 2), initial position
//! uniform in an 800 m square centred on the target in the wind-fixed frame, heading uniform, final
//! heading into the surface wind, replanning at 10 m / 0.2 Hz, winds drawn at random from a set of
//! soundings scaled to ≤ 30 m/s. Report keys are `case/mode/guidance`, e.g.
//! `p1-all/lateral-longitudinal/paper` (see the README).

use serde::Serialize;

use crate::api::Prepared;
use crate::error::Result;
use crate::frames::wind_toward;
use crate::model::canopy::Preset;
use crate::montecarlo::{Campaign, CampaignSpec, RunResult, Statistics};
use crate::scenario::{CanopyChoice, GuidanceKind, Release, Scenario};
use crate::wind::profile::{WindLevel, WindProfile};
use crate::wind::source::WindSource;

/// Speed cap applied to every wind profile, m/s (Sec. VI).
pub const WIND_CAP: f64 = 30.0;

/// One case of the paper's table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperCase {
    /// Key, e.g. `p1-all`.
    pub id: &'static str,
    /// Description (figure of the paper).
    pub title: &'static str,
    /// Canopy.
    pub canopy: Preset,
    /// Navigation errors on.
    pub navigation: bool,
    /// Mass dispersion on.
    pub mass: bool,
    /// C_L, C_D dispersion on.
    pub aero: bool,
    /// Wind error on.
    pub wind_error: bool,
    /// The paper's (mean, max) miss with lateral + longitudinal control, m.
    pub paper_lateral_longitudinal: (f64, f64),
    /// The paper's (mean, max) miss with lateral control only, m.
    pub paper_lateral: (f64, f64),
}

/// The six cases of the paper's result table.
pub const CASES: [PaperCase; 6] = [
    PaperCase {
        id: "p1-navigation",
        title: "P1, navigation errors only (Fig. 10)",
        canopy: Preset::Parafoil1,
        navigation: true,
        mass: false,
        aero: false,
        wind_error: false,
        paper_lateral_longitudinal: (1.8, 4.5),
        paper_lateral: (2.2, 10.4),
    },
    PaperCase {
        id: "p1-mass",
        title: "P1, mass ±10 % (Fig. 11)",
        canopy: Preset::Parafoil1,
        navigation: false,
        mass: true,
        aero: false,
        wind_error: false,
        paper_lateral_longitudinal: (0.6, 22.9),
        paper_lateral: (4.3, 26.2),
    },
    PaperCase {
        id: "p1-aero",
        title: "P1, C_L and C_D ±5 % (Fig. 12)",
        canopy: Preset::Parafoil1,
        navigation: false,
        mass: false,
        aero: true,
        wind_error: false,
        paper_lateral_longitudinal: (0.7, 2.5),
        paper_lateral: (14.6, 75.2),
    },
    PaperCase {
        id: "p1-wind",
        title: "P1, wind error ≤ 0.2 V0 (Fig. 13)",
        canopy: Preset::Parafoil1,
        navigation: false,
        mass: false,
        aero: false,
        wind_error: true,
        paper_lateral_longitudinal: (0.88, 3.45),
        paper_lateral: (8.0, 51.5),
    },
    PaperCase {
        id: "p1-all",
        title: "P1, all dispersions (Fig. 14)",
        canopy: Preset::Parafoil1,
        navigation: true,
        mass: true,
        aero: true,
        wind_error: true,
        paper_lateral_longitudinal: (2.0, 5.8),
        paper_lateral: (18.8, 206.0),
    },
    PaperCase {
        id: "p2-all",
        title: "P2, all dispersions (Fig. 15)",
        canopy: Preset::Parafoil2,
        navigation: true,
        mass: true,
        aero: true,
        wind_error: true,
        paper_lateral_longitudinal: (12.5, 351.0),
        paper_lateral: (51.1, 557.0),
    },
];

/// The two control modes, with their report names.
pub const MODES: [(&str, bool); 2] = [("lateral-longitudinal", true), ("lateral", false)];

/// The three guidance laws, with their report names.
pub const GUIDANCES: [(&str, GuidanceKind); 3] = [
    ("paper", GuidanceKind::Paper),
    ("homing", GuidanceKind::Homing),
    ("t-approach", GuidanceKind::TApproach),
];

/// Built-in synthetic wind profiles used when no soundings are given: (surface from-direction °,
/// surface speed m/s, speed at 1500 m AGL m/s, veer over 1500 m °). Between the surface and 1500 m
/// the speed follows a 1/7 power law and the direction veers linearly; constant above. They span
/// calm to strong (above Parafoil 1's airspeed aloft) and include a reversal.
pub const SYNTHETIC_WINDS: [(f64, f64, f64, f64); 8] = [
    (270.0, 3.0, 8.0, 20.0),
    (250.0, 5.0, 12.0, 30.0),
    (300.0, 6.0, 15.0, 45.0),
    (180.0, 2.0, 6.0, 90.0),
    (90.0, 4.0, 10.0, 15.0),
    (20.0, 7.0, 18.0, 25.0),
    (320.0, 1.0, 4.0, 180.0),
    (230.0, 8.0, 24.0, 40.0),
];

/// The synthetic wind profiles (see [`SYNTHETIC_WINDS`]).
pub fn synthetic_winds() -> Vec<WindProfile> {
    SYNTHETIC_WINDS
        .iter()
        .map(|&(from, surface, aloft, veer)| {
            let levels: Vec<WindLevel> = (0..=30)
                .map(|i| {
                    let h = 50.0 * i as f64;
                    let shape = if h <= 0.0 {
                        0.0
                    } else {
                        libm::pow(h / 1500.0, 1.0 / 7.0)
                    };
                    let speed = surface + (aloft - surface) * shape;
                    let dir = from + veer * h / 1500.0;
                    WindLevel {
                        height_agl: h,
                        toward: wind_toward(dir, speed),
                    }
                })
                .collect();
            WindProfile::new(levels, Vec::new(), 0.0).map(|p| p.with_speed_cap(WIND_CAP))
        })
        .filter_map(|p| p.ok())
        .collect()
}

/// One cell of the experiment.
#[derive(Debug, Clone, Serialize)]
pub struct CellReport {
    /// `case/mode/guidance`.
    pub key: String,
    /// Case id.
    pub case: &'static str,
    /// Control mode.
    pub mode: &'static str,
    /// Guidance.
    pub guidance: &'static str,
    /// Statistics.
    #[serde(flatten)]
    pub statistics: Statistics,
    /// The paper's (mean, max) miss for this case and mode (paper guidance rows only).
    pub paper_mean_m: Option<f64>,
    /// The paper's max miss.
    pub paper_max_m: Option<f64>,
    /// Per-run landings.
    pub landings: Vec<RunResult>,
}

/// The campaign specification of a case.
pub fn case_spec(
    case: &PaperCase,
    runs: usize,
    seed: u64,
    longitudinal: bool,
    guidance: GuidanceKind,
) -> CampaignSpec {
    CampaignSpec {
        runs,
        seed,
        position_square_m: 800.0,
        random_heading: true,
        mass_sigma: if case.mass { 0.1 } else { 0.0 },
        lift_sigma: if case.aero { 0.05 } else { 0.0 },
        drag_sigma: if case.aero { 0.05 } else { 0.0 },
        wind_error_fraction: if case.wind_error { 0.2 } else { 0.0 },
        navigation: case.navigation,
        gust_ms: 0.0,
        longitudinal_control: Some(longitudinal),
        guidance: Some(guidance),
    }
}

/// The base scenario of a case (the release point and heading are drawn per run).
pub fn case_scenario(case: &PaperCase, wind: &WindProfile) -> Scenario {
    let levels = wind
        .levels()
        .map(|l| {
            let (from, speed) = crate::frames::wind_from(l.toward);
            crate::wind::source::TableLevel {
                height_agl_m: l.height_agl,
                from_deg: from,
                speed_ms: speed,
            }
        })
        .collect();
    Scenario {
        canopy: CanopyChoice::Preset {
            preset: case.canopy.id().into(),
            overrides: Default::default(),
        },
        wind: WindSource::Table {
            levels,
            ground_elevation_m: Some(wind.ground_elevation()),
        },
        wind_speed_cap_ms: Some(WIND_CAP),
        target: None,
        final_heading_deg: None,
        release: Release {
            north_m: 0.0,
            east_m: 0.0,
            altitude_agl_m: if case.canopy == Preset::Parafoil2 {
                1200.0
            } else {
                600.0
            },
            heading_deg: 0.0,
        },
        guidance: GuidanceKind::Paper,
        longitudinal_control: true,
        options: Default::default(),
        errors: Default::default(),
        seed: 0,
        campaign: None,
        aircraft: None,
        deployment: None,
        run_in: None,
        reach_map: None,
    }
}

/// Runs the whole experiment over `winds` (drawn at random per run). `threads` > 1 runs each
/// cell's drops in parallel natively. `progress(done_cells, total_cells)` after each cell.
pub fn run(
    winds: &[WindProfile],
    runs: usize,
    seed: u64,
    threads: usize,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Vec<CellReport>> {
    let mut out = Vec::new();
    let total = CASES.len() * MODES.len() * GUIDANCES.len();
    for case in &CASES {
        let base = Prepared::new(case_scenario(case, &winds[0]))?;
        for &(mode, longitudinal) in &MODES {
            for &(gname, guidance) in &GUIDANCES {
                let spec = case_spec(case, runs, seed, longitudinal, guidance);
                let mut campaign = Campaign::with_winds(base.clone(), spec, winds.to_vec())?;
                run_campaign(&mut campaign, threads)?;
                let statistics = campaign.statistics();
                let is_paper = guidance == GuidanceKind::Paper;
                let reference = if longitudinal {
                    case.paper_lateral_longitudinal
                } else {
                    case.paper_lateral
                };
                out.push(CellReport {
                    key: format!("{}/{}/{}", case.id, mode, gname),
                    case: case.id,
                    mode,
                    guidance: gname,
                    statistics,
                    paper_mean_m: is_paper.then_some(reference.0),
                    paper_max_m: is_paper.then_some(reference.1),
                    landings: campaign.results().to_vec(),
                });
                progress(out.len(), total);
            }
        }
    }
    Ok(out)
}

#[cfg(not(target_arch = "wasm32"))]
fn run_campaign(campaign: &mut Campaign, threads: usize) -> Result<()> {
    if threads > 1 {
        campaign.run_parallel(threads, &|_| {})?;
    } else {
        let n = campaign.spec().runs;
        campaign.step(n);
    }
    Ok(())
}

#[cfg(target_arch = "wasm32")]
fn run_campaign(campaign: &mut Campaign, _threads: usize) -> Result<()> {
    let n = campaign.spec().runs;
    campaign.step(n);
    Ok(())
}
