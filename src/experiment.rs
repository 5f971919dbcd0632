//! The paper's Monte Carlo experiment (Sec. VI, Figs. 10–15), run side by side with other guidance
//! laws: six cases × two control modes × the guidance kinds asked for (default `paper`, `homing`,
//! `t-approach`), 100 drops each by default. Report keys are `case/mode/guidance`, e.g.
//! `p1-all/lateral-longitudinal/paper`; the statistics are [`stats::CellStatistics`].
//!
//! # The protocol, and the readings it takes (Sec. VI)
//!
//! Stated by the paper and kept: initial position uniform in an 800 m square centred on the target
//! in the wind-fixed frame (eqs. 30–31 with the a priori profile), initial heading uniform in
//! [0, 2π), final heading into the surface wind, replanning at 10 m / 0.2 Hz, mass N(0, 10 %) (eq.
//! 105), C_L and C_D each N(0, 5 %) independently (eq. 106), navigation errors of Table 3, winds
//! drawn at random from a set of soundings, scaled so that they do not exceed 30 m/s.
//!
//! Readings, each a named option ([`ExperimentOptions`]):
//!
//! - **Release height: the η regime** ([`ReleaseHeights::Eta`], default). The paper states 600 m
//!   (P1) and 1200 m (P2) and that this "gives an altitude margin range of 0.9 to 5.0 for parafoil 1
//!   and 0.8 to 2.5 for parafoil 2". With our canopy model the two cannot both hold: at 600 m the
//!   800 m square gives P1 η 3.9–8.8 (98 % of drops start in energy management), at 1200 m P2
//!   1.4–3.0 (4,000 draws over the shared soundings, τ_360 at the planning turn rate). For P1,
//!   η = 5.0 at the top needs τ_360 ≥ 600 m / 5 = 120 m (the turn costs 65.8 m at 80 % of ψ̇max,
//!   55.4 m at the full rate) or τ_min ≥ 270 m from every release, which no square centred on the
//!   target gives. The other readings were measured and do not reproduce the ranges: τ_360 at the
//!   full turn rate (P1 4.8–10.5, P2 1.9–3.6), the square in the ground frame (P1 −11.9–8.9,
//!   39 % unreachable; P2 −0.9–3.0), an 800 m half-side (P1 0.3–8.7, P2 0.7–2.9). Releasing at
//!   360 m (P1) and 1000 m (P2) AGL with everything else as stated gives P1 0.5–5.2 (1st–99th
//!   percentile 1.3–4.6) and P2 0.9–2.5 (1.1–2.3): the paper's regime. We take the η ranges as
//!   the paper's own measure of difficulty and fly them; [`ReleaseHeights::Stated`] flies 600 /
//!   1200 m. Every cell reports the η range flown.
//! - **τ_360 in η**: at the planning turn rate (80 % of ψ̇max), as the planner uses it.
//! - **Wind cap: the column the drop flies through** ([`WindCap::DropColumn`], default). "Scaled so
//!   that they do not exceed 30 m/s" is read as concerning the winds the drop meets: a profile
//!   whose greatest speed at or below the release height (levels up to it, and the interpolated
//!   wind at it) exceeds 30 m/s is scaled by 30 m/s ÷ that speed; the jet stream above does not
//!   scale the low-level winds. [`WindCap::WholeColumn`] scales by the whole sounding's maximum
//!   (the reading before; mean factor 0.71 on the shared set).
//! - **Wind error at the bound** ([`WindErrorModel::Bound`], default): |W̃| = 0.2 V0 with the
//!   direction uniform and walking (Fig. 13's caption); [`WindErrorModel::Soft`] starts the
//!   magnitude uniform in [0, 0.2 V0] (see [`crate::sim::wind_error`]).
//! - **η at release** is computed with the a priori wind and the nominal canopy, as the planner
//!   sees the first cycle.

pub mod stats;

use serde::Serialize;

use crate::api::Prepared;
use crate::error::{invalid, Result};
use crate::frames::{heading_from_deg, wind_toward};
use crate::montecarlo::{Campaign, CampaignSpec, RunFailure, RunResult};
use crate::scenario::canopy::Preset;
use crate::scenario::wind_source::WindSource;
use crate::scenario::{CanopyChoice, GuidanceKind, GuidanceOptions, Release, Scenario};
use crate::sim::wind_error::WindErrorModel;
use crate::wind::profile::{WindLevel, WindProfile};

use self::stats::CellStatistics;

/// Speed cap applied to the wind profiles, m/s (Sec. VI).
pub const WIND_CAP: f64 = 30.0;

/// What the paper published for one case and control mode (Sec. VI, 100 drops).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Published {
    /// Mean miss, m.
    pub mean_m: f64,
    /// Largest miss of the 100 drops, m.
    pub max_m: f64,
    /// Landings outside R_min, when the text gives the count.
    pub outside_rmin: Option<u32>,
    /// Landings outside 2 R_min, when the text gives the count.
    pub outside_2rmin: Option<u32>,
}

const fn published(mean_m: f64, max_m: f64, outside: Option<(u32, u32)>) -> Published {
    Published {
        mean_m,
        max_m,
        outside_rmin: match outside {
            Some((a, _)) => Some(a),
            None => None,
        },
        outside_2rmin: match outside {
            Some((_, b)) => Some(b),
            None => None,
        },
    }
}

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
    /// What the paper published with lateral + longitudinal control.
    pub paper_lateral_longitudinal: Published,
    /// What the paper published with lateral control only.
    pub paper_lateral: Published,
}

impl PaperCase {
    /// The release height the paper states, m AGL (Sec. VI).
    pub(crate) fn stated_release_m(&self) -> f64 {
        if self.canopy == Preset::Parafoil2 {
            1200.0
        } else {
            600.0
        }
    }

    /// The release height at which the paper's η range comes out with our model, m AGL (see the
    /// module docs).
    pub(crate) fn eta_release_m(&self) -> f64 {
        if self.canopy == Preset::Parafoil2 {
            1000.0
        } else {
            360.0
        }
    }

    /// The η range at release the paper states for this canopy (Sec. VI).
    pub fn paper_eta_range(&self) -> (f64, f64) {
        if self.canopy == Preset::Parafoil2 {
            (0.8, 2.5)
        } else {
            (0.9, 5.0)
        }
    }

    /// The release height under `heights`, m AGL.
    pub(crate) fn release_m(&self, heights: ReleaseHeights) -> f64 {
        match heights {
            ReleaseHeights::Eta => self.eta_release_m(),
            ReleaseHeights::Stated => self.stated_release_m(),
        }
    }

    /// What the paper published for this case in the mode with (`true`) or without
    /// longitudinal control.
    pub fn published(&self, longitudinal: bool) -> Published {
        if longitudinal {
            self.paper_lateral_longitudinal
        } else {
            self.paper_lateral
        }
    }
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
        paper_lateral_longitudinal: published(1.8, 4.5, Some((0, 0))),
        paper_lateral: published(2.2, 10.4, Some((0, 0))),
    },
    PaperCase {
        id: "p1-mass",
        title: "P1, mass ±10 % (Fig. 11)",
        canopy: Preset::Parafoil1,
        navigation: false,
        mass: true,
        aero: false,
        wind_error: false,
        paper_lateral_longitudinal: published(0.6, 22.9, None),
        paper_lateral: published(4.3, 26.2, Some((2, 0))),
    },
    PaperCase {
        id: "p1-aero",
        title: "P1, C_L and C_D ±5 % (Fig. 12)",
        canopy: Preset::Parafoil1,
        navigation: false,
        mass: false,
        aero: true,
        wind_error: false,
        paper_lateral_longitudinal: published(0.7, 2.5, Some((0, 0))),
        paper_lateral: published(14.6, 75.2, Some((21, 9))),
    },
    PaperCase {
        id: "p1-wind",
        title: "P1, wind error ≤ 0.2 V0 (Fig. 13)",
        canopy: Preset::Parafoil1,
        navigation: false,
        mass: false,
        aero: false,
        wind_error: true,
        paper_lateral_longitudinal: published(0.88, 3.45, Some((0, 0))),
        paper_lateral: published(8.0, 51.5, Some((10, 4))),
    },
    PaperCase {
        id: "p1-all",
        title: "P1, all dispersions (Fig. 14)",
        canopy: Preset::Parafoil1,
        navigation: true,
        mass: true,
        aero: true,
        wind_error: true,
        paper_lateral_longitudinal: published(2.0, 5.8, Some((0, 0))),
        paper_lateral: published(18.8, 206.0, Some((30, 17))),
    },
    PaperCase {
        id: "p2-all",
        title: "P2, all dispersions (Fig. 15)",
        canopy: Preset::Parafoil2,
        navigation: true,
        mass: true,
        aero: true,
        wind_error: true,
        paper_lateral_longitudinal: published(12.5, 351.0, Some((2, 1))),
        paper_lateral: published(51.1, 557.0, Some((10, 2))),
    },
];

/// The two control modes, with their report names.
pub const MODES: [(&str, bool); 2] = [("lateral-longitudinal", true), ("lateral", false)];

/// The guidance kinds flown when none are asked for.
pub const DEFAULT_GUIDANCES: [GuidanceKind; 3] = [
    GuidanceKind::Paper,
    GuidanceKind::Homing,
    GuidanceKind::TApproach,
];

/// The report name of a guidance kind (its JSON spelling, so that a new kind needs no table here).
pub(crate) fn guidance_id(kind: GuidanceKind) -> String {
    serde_json::to_value(kind)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_else(|| format!("{kind:?}"))
}

/// The items of a comma-separated `list` (blanks skipped), each read by `item`, in the order
/// given and each once; `field` names the option when the list is empty.
fn parse_list<T: PartialEq>(
    list: &str,
    field: &str,
    what: &str,
    item: impl Fn(&str) -> Result<T>,
) -> Result<Vec<T>> {
    let mut out = Vec::new();
    for name in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let value = item(name)?;
        if !out.contains(&value) {
            out.push(value);
        }
    }
    if out.is_empty() {
        return Err(invalid(field, format!("no {what} given")));
    }
    Ok(out)
}

/// Parses a comma-separated list of guidance kinds (`paper,homing,...`), each as the scenario
/// spells it; repeated kinds are flown once.
pub fn parse_guidances(list: &str) -> Result<Vec<GuidanceKind>> {
    parse_list(list, "--guidance", "guidance kind", |item| {
        serde_json::from_value(serde_json::Value::String(item.into())).map_err(|_| {
            invalid(
                "--guidance",
                format!("unknown guidance {item:?} in {list:?}"),
            )
        })
    })
}

/// Where the experiment releases (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ReleaseHeights {
    /// 360 m (P1) / 1000 m (P2) AGL: the paper's η ranges at release.
    #[default]
    Eta,
    /// 600 m / 1200 m AGL as stated (P1 starts at η 3.9–8.8).
    Stated,
}

/// Which part of a sounding the 30 m/s cap looks at (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum WindCap {
    /// The levels up to the release height and the wind at it.
    #[default]
    DropColumn,
    /// The whole sounding.
    WholeColumn,
}

impl WindCap {
    /// Parses `drop-column` or `whole-column`.
    pub fn from_id(id: &str) -> Result<Self> {
        match id {
            "drop-column" => Ok(Self::DropColumn),
            "whole-column" => Ok(Self::WholeColumn),
            other => Err(invalid(
                "--cap",
                format!("unknown cap {other:?}; use drop-column or whole-column"),
            )),
        }
    }
}

impl ReleaseHeights {
    /// Parses `eta` or `stated`.
    pub fn from_id(id: &str) -> Result<Self> {
        match id {
            "eta" => Ok(Self::Eta),
            "stated" => Ok(Self::Stated),
            other => Err(invalid(
                "--release",
                format!("unknown release heights {other:?}; use eta or stated"),
            )),
        }
    }
}

/// The experiment's settings.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExperimentOptions {
    /// Drops per cell.
    pub runs: usize,
    /// Campaign seed (the same for every cell: cells differ by case, mode and guidance only).
    pub seed: u64,
    /// Guidance kinds, in table order.
    pub guidances: Vec<GuidanceKind>,
    /// Reading of the wind error.
    pub wind_error: WindErrorModel,
    /// Reading of the wind cap.
    pub cap: WindCap,
    /// Release heights.
    pub release: ReleaseHeights,
    /// The cases to fly, by id (`p1-wind`, ...), in table order; empty: all of [`CASES`].
    pub cases: Vec<String>,
    /// Switches of the paper guidance's additions applied to every cell (as the scenario's
    /// `guidance_options`: over `paper`'s all-off or `adaptive`'s all-on; the baselines ignore
    /// them). Empty: the guidance kinds as named. For ablations.
    pub guidance_options: GuidanceOptions,
}

impl Default for ExperimentOptions {
    fn default() -> Self {
        Self {
            runs: 100,
            seed: 1,
            guidances: DEFAULT_GUIDANCES.to_vec(),
            wind_error: WindErrorModel::Bound,
            cap: WindCap::DropColumn,
            release: ReleaseHeights::Eta,
            cases: Vec::new(),
            guidance_options: GuidanceOptions::default(),
        }
    }
}

/// Parses a comma-separated list of case ids (`p1-wind,p2-all`) into the ids of [`CASES`], in
/// the order given, each once; an unknown id is an error naming it and the known ones.
pub fn parse_cases(list: &str) -> Result<Vec<String>> {
    parse_list(list, "--cases", "case", |item| {
        case_by_id(item, "--cases").map(|c| c.id.to_string())
    })
}

/// The case `id` of [`CASES`], or an error at `field` naming it and the known ones.
fn case_by_id(id: &str, field: &str) -> Result<&'static PaperCase> {
    CASES.iter().find(|c| c.id == id).ok_or_else(|| {
        let known: Vec<&str> = CASES.iter().map(|c| c.id).collect();
        invalid(
            field,
            format!("unknown case {id:?}; known: {}", known.join(", ")),
        )
    })
}

/// The greatest wind speed a drop from `release_m` m AGL meets in `profile` (the levels up to that
/// height and the interpolated wind at it), m/s.
pub(crate) fn drop_column_max_speed(profile: &WindProfile, release_m: f64) -> f64 {
    profile
        .levels()
        .filter(|l| l.height_agl <= release_m)
        .map(|l| l.toward.length())
        .fold(profile.wind(release_m).length(), f64::max)
}

/// `profile` scaled (as a whole, directions kept) so that the part `cap` looks at does not
/// exceed [`WIND_CAP`]; unchanged when it is within the cap.
pub(crate) fn capped_wind(profile: &WindProfile, release_m: f64, cap: WindCap) -> WindProfile {
    let m = match cap {
        WindCap::DropColumn => drop_column_max_speed(profile, release_m),
        WindCap::WholeColumn => profile.max_speed(),
    };
    if m > WIND_CAP {
        profile.scaled(WIND_CAP / m)
    } else {
        profile.clone()
    }
}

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
            WindProfile::new(levels, Vec::new(), 0.0)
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
    pub guidance: String,
    /// Release height flown, m AGL.
    pub release_height_m: f64,
    /// The paper's η range at release for this canopy.
    pub paper_eta_range: (f64, f64),
    /// Statistics.
    pub statistics: CellStatistics,
    /// What the paper published for this case and mode (the paper flew its own guidance: compare
    /// it with the `paper` rows).
    pub published: Published,
    /// Per-run landings, in run order.
    pub landings: Vec<RunResult>,
    /// Runs that produced no landing, with the reason.
    pub failures: Vec<RunFailure>,
}

/// The whole experiment.
#[derive(Debug, Clone, Serialize)]
pub struct ExperimentReport {
    /// The settings.
    pub options: ExperimentOptions,
    /// Number of wind profiles drawn from.
    pub wind_profiles: usize,
    /// One report per case × mode × guidance, in table order.
    pub cells: Vec<CellReport>,
}

/// The campaign specification of a case.
pub fn case_spec(
    case: &PaperCase,
    options: &ExperimentOptions,
    longitudinal: bool,
    guidance: GuidanceKind,
) -> CampaignSpec {
    CampaignSpec {
        runs: options.runs,
        seed: options.seed,
        release_dispersion: crate::montecarlo::ReleaseDispersion::PAPER,
        mass_sigma: if case.mass { 0.1 } else { 0.0 },
        lift_sigma: if case.aero { 0.05 } else { 0.0 },
        drag_sigma: if case.aero { 0.05 } else { 0.0 },
        wind_error_fraction: if case.wind_error { 0.2 } else { 0.0 },
        wind_error_model: options.wind_error,
        navigation: case.navigation,
        gust_mps: 0.0,
        longitudinal_control: Some(longitudinal),
        guidance: Some(guidance),
    }
}

/// The base scenario of a case released from `release_m` m AGL (the release point and heading
/// are drawn per run; `wind` only fills the scenario's wind field: the runs draw theirs).
pub(crate) fn case_scenario(case: &PaperCase, wind: &WindProfile, release_m: f64) -> Scenario {
    let levels = wind
        .levels()
        .map(|l| {
            let (from, speed) = crate::frames::wind_from(l.toward);
            crate::scenario::wind_source::TableLevel {
                height_agl_m: l.height_agl,
                from_deg: from,
                speed_mps: speed,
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
        // The winds come capped (see `capped_wind`).
        wind_speed_cap_mps: None,
        wind_speed_cap_rule: Default::default(),
        target: None,
        final_heading_deg: None,
        release: Release::at(0.0, 0.0, release_m, 0.0),
        guidance: GuidanceKind::Paper,
        guidance_options: Default::default(),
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

/// The capped wind set of a case (see [`WindCap`]).
pub(crate) fn case_winds(
    case: &PaperCase,
    winds: &[WindProfile],
    options: &ExperimentOptions,
) -> Vec<WindProfile> {
    let h = case.release_m(options.release);
    winds
        .iter()
        .map(|w| capped_wind(w, h, options.cap))
        .collect()
}

/// The campaign of one cell over the raw (uncapped) `winds`, not yet flown.
pub fn case_campaign(
    case: &PaperCase,
    winds: &[WindProfile],
    options: &ExperimentOptions,
    longitudinal: bool,
    guidance: GuidanceKind,
) -> Result<Campaign> {
    if winds.is_empty() {
        return Err(invalid("winds", "at least one wind profile is needed"));
    }
    let winds = case_winds(case, winds, options);
    let mut scenario = case_scenario(case, &winds[0], case.release_m(options.release));
    scenario.guidance_options = options.guidance_options;
    let base = Prepared::new(scenario)?;
    Campaign::with_winds(
        base,
        case_spec(case, options, longitudinal, guidance),
        winds,
    )
}

/// The required final heading of a run of `campaign` (into its wind's surface wind), radians:
/// the heading the run was flown to.
pub(crate) fn run_final_heading(campaign: &Campaign, run: &RunResult) -> f64 {
    let wind = &campaign.winds()[run.wind_index];
    heading_from_deg(wind.wind_from_at(0.0).0)
}

/// Runs the whole experiment over the raw (uncapped) `winds`, drawn at random per run. With more
/// than one of `threads`, each cell's drops run in parallel natively. `progress(done_cells, total_cells)` after
/// each cell.
pub fn run(
    winds: &[WindProfile],
    options: &ExperimentOptions,
    threads: usize,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<ExperimentReport> {
    if options.guidances.is_empty() {
        return Err(invalid("guidance", "no guidance kind given"));
    }
    // Every id asked for must be known (the CLI's `parse_cases` checks the same): an unknown
    // one among known ones was once skipped without a word.
    for id in &options.cases {
        case_by_id(id, "cases")?;
    }
    let mut cells = Vec::new();
    let cases: Vec<&PaperCase> = CASES
        .iter()
        .filter(|c| options.cases.is_empty() || options.cases.iter().any(|id| id == c.id))
        .collect();
    let total = cases.len() * MODES.len() * options.guidances.len();
    for case in cases {
        for &(mode, longitudinal) in &MODES {
            for &guidance in &options.guidances {
                let mut campaign = case_campaign(case, winds, options, longitudinal, guidance)?;
                run_campaign(&mut campaign, threads)?;
                let rmin = campaign.prepared().canopy.min_turn_radius();
                let statistics = CellStatistics::of(campaign.results(), rmin, &|r| {
                    run_final_heading(&campaign, r)
                });
                let gname = guidance_id(guidance);
                cells.push(CellReport {
                    key: format!("{}/{}/{}", case.id, mode, gname),
                    case: case.id,
                    mode,
                    guidance: gname,
                    release_height_m: case.release_m(options.release),
                    paper_eta_range: case.paper_eta_range(),
                    statistics,
                    published: case.published(longitudinal),
                    landings: campaign.results().to_vec(),
                    failures: campaign.records().failures,
                });
                progress(cells.len(), total);
            }
        }
    }
    Ok(ExperimentReport {
        options: options.clone(),
        wind_profiles: winds.len(),
        cells,
    })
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

#[cfg(test)]
mod tests {
    use super::*;

    fn profile(levels: &[(f64, f64)]) -> WindProfile {
        WindProfile::new(
            levels
                .iter()
                .map(|&(h, s)| WindLevel {
                    height_agl: h,
                    toward: wind_toward(270.0, s),
                })
                .collect(),
            vec![],
            0.0,
        )
        .unwrap()
    }

    #[test]
    fn the_drop_column_cap_ignores_the_jet_stream() {
        // 8 m/s at the surface, 12 m/s at 500 m, 60 m/s at 10 km.
        let p = profile(&[(0.0, 8.0), (500.0, 12.0), (10_000.0, 60.0)]);
        // Drop from 360 m: the winds it meets are within the cap, nothing is scaled.
        assert_eq!(capped_wind(&p, 360.0, WindCap::DropColumn), p);
        // The whole-column reading halves the low-level winds.
        let whole = capped_wind(&p, 360.0, WindCap::WholeColumn);
        assert!((whole.wind(0.0).length() - 4.0).abs() < 1e-12);
        // Winds above the cap inside the column scale it; the interpolated wind at the release
        // height counts (36 m/s at 300 m between 0 and 40 m/s at 400 m).
        let q = profile(&[(0.0, 20.0), (400.0, 40.0)]);
        assert!((drop_column_max_speed(&q, 300.0) - 35.0).abs() < 1e-12);
        let c = capped_wind(&q, 300.0, WindCap::DropColumn);
        assert!((c.wind(300.0).length() - 30.0).abs() < 1e-12);
        assert!((c.wind(0.0).length() - 20.0 * 30.0 / 35.0).abs() < 1e-12);
    }

    #[test]
    fn guidance_lists_parse_generically() {
        let g = parse_guidances("paper, t-approach,paper,homing").unwrap();
        assert_eq!(
            g,
            vec![
                GuidanceKind::Paper,
                GuidanceKind::TApproach,
                GuidanceKind::Homing
            ]
        );
        assert_eq!(guidance_id(GuidanceKind::TApproach), "t-approach");
        let e = parse_guidances("paper,sideways").unwrap_err().to_string();
        assert!(e.contains("--guidance") && e.contains("sideways"), "{e}");
        assert!(parse_guidances(" , ").is_err());
        assert!(WindCap::from_id("whole-column").is_ok() && WindCap::from_id("x").is_err());
        assert!(ReleaseHeights::from_id("stated").is_ok() && ReleaseHeights::from_id("").is_err());
    }
}
