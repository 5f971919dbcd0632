//! The scenario: one JSON document that says everything about a drop — canopy, wind, target,
//! required final heading, release, guidance and options. The README ("Scenario format")
//! documents it; unknown fields and bad values are errors that name the JSON path.
//!
//! Conventions at this edge: headings and wind directions in degrees true (wind: *from*), lengths
//! in metres, heights AGL unless a name says MSL.

use serde::{Deserialize, Serialize};

use crate::error::{check_finite, check_range, Error, Result};
use crate::guidance::variant::{Additions, Law, PaperSettings};
use crate::model::canopy::Canopy;
use crate::scenario::canopy::{CanopySpec, Preset};
use crate::scenario::wind_source::WindSource;
use crate::sim::wind_error::WindErrorModel;

/// Most bytes a scenario document may have (a pasted sounding rides inside it).
pub const MAX_SCENARIO_BYTES: usize = 8 * 1024 * 1024;

pub use crate::strict_json::{current_field_name, is_legacy_field_name, LEGACY_FIELD_NAMES};

pub mod campaign;
pub mod canopy;
mod de;
pub mod dispersion;
pub mod geo;
mod guidance_options;
pub mod wind_source;

pub use guidance_options::GuidanceOptions;

/// The canopy: a preset, optionally with some fields overridden, or a full specification.
/// Read field by field (`de.rs`): an unknown field, a canopy field beside `preset`, or a value
/// that is not an object is an error naming the field.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(untagged)]
pub enum CanopyChoice {
    /// `{"preset": "parafoil-1", "overrides": {"mass_kg": 140}}`.
    Preset {
        /// Preset identifier: `parafoil-1`, `parafoil-2`, `snowflake`, `x-38`.
        #[cfg_attr(feature = "ts", tsify(type = "Preset"))]
        preset: String,
        /// Fields of [`CanopySpec`] to replace (same names).
        #[serde(default)]
        #[cfg_attr(feature = "ts", tsify(type = "Partial<CanopySpec>"))]
        overrides: serde_json::Map<String, serde_json::Value>,
    },
    /// Every field of [`CanopySpec`].
    Spec(CanopySpec),
}

impl Default for CanopyChoice {
    fn default() -> Self {
        CanopyChoice::Preset {
            preset: Preset::Parafoil1.id().to_string(),
            overrides: Default::default(),
        }
    }
}

impl CanopyChoice {
    /// The validated canopy.
    pub fn build(&self) -> Result<Canopy> {
        match self {
            CanopyChoice::Spec(spec) => spec.build(),
            CanopyChoice::Preset { preset, overrides } => {
                let base = Preset::from_id(preset)?.spec();
                if overrides.is_empty() {
                    return base.build();
                }
                let mut value = serde_json::to_value(&base).map_err(|e| Error::Scenario {
                    path: "canopy".into(),
                    message: e.to_string(),
                })?;
                if let Some(obj) = value.as_object_mut() {
                    // Old field names were renamed when the document was read (`de.rs`).
                    for (k, v) in overrides {
                        if !obj.contains_key(k) {
                            return Err(Error::Scenario {
                                path: format!("canopy.overrides.{k}"),
                                message: "unknown canopy field".into(),
                            });
                        }
                        obj.insert(k.clone(), v.clone());
                    }
                }
                let spec: CanopySpec =
                    serde_json::from_value(value).map_err(|e| Error::Scenario {
                        path: "canopy.overrides".into(),
                        message: e.to_string(),
                    })?;
                spec.build()
            }
        }
    }
}

/// Where the target is on Earth (optional: used for display and GeoJSON/KML export only).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(deny_unknown_fields)]
pub struct TargetLocation {
    /// Latitude, degrees north.
    pub latitude_deg: f64,
    /// Longitude, degrees east.
    pub longitude_deg: f64,
    /// Ground elevation at the target, m MSL (overrides the sounding's station elevation).
    #[serde(default)]
    pub elevation_m: Option<f64>,
}

/// The release: where, how high and which way the canopy starts. The point is given one way:
/// `north_m`/`east_m`, `latitude_deg`/`longitude_deg` (with `target`), or
/// `bearing_deg`/`distance_m` from the target ([`geo::resolve_release`] fills north/east).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(deny_unknown_fields)]
pub struct Release {
    /// Release point north of the target, m (ground frame).
    #[serde(default = "unset")]
    pub north_m: f64,
    /// Release point east of the target, m.
    #[serde(default = "unset")]
    pub east_m: f64,
    /// Release point latitude, degrees north (instead of `north_m`/`east_m`; needs `target`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub latitude_deg: Option<f64>,
    /// Release point longitude, degrees east.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub longitude_deg: Option<f64>,
    /// True bearing from the target to the release point, degrees (with `distance_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bearing_deg: Option<f64>,
    /// Distance from the target to the release point, m (with `bearing_deg`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distance_m: Option<f64>,
    /// Release height above the target's ground, m.
    pub altitude_agl_m: f64,
    /// Initial heading, degrees true.
    pub heading_deg: f64,
}

/// A release coordinate the document did not give (resolved or refused by
/// [`geo::resolve_release`]).
fn unset() -> f64 {
    f64::NAN
}

impl Default for Release {
    fn default() -> Self {
        Self {
            north_m: -300.0,
            east_m: -200.0,
            latitude_deg: None,
            longitude_deg: None,
            bearing_deg: None,
            distance_m: None,
            altitude_agl_m: 600.0,
            heading_deg: 0.0,
        }
    }
}

impl Release {
    /// A release at `north_m`/`east_m` (no geographic form).
    pub fn at(north_m: f64, east_m: f64, altitude_agl_m: f64, heading_deg: f64) -> Self {
        Self {
            north_m,
            east_m,
            altitude_agl_m,
            heading_deg,
            ..Self::default()
        }
    }

    /// Moves the release point to `north_m`/`east_m`, dropping any geographic form (which
    /// would no longer agree).
    pub(crate) fn move_to(&mut self, north_m: f64, east_m: f64) {
        *self = Self {
            north_m,
            east_m,
            latitude_deg: None,
            longitude_deg: None,
            bearing_deg: None,
            distance_m: None,
            ..*self
        };
    }
}

/// Which guidance flies the drop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(rename_all = "kebab-case")]
pub enum GuidanceKind {
    /// The published algorithm (Secs. IV–VI): the paper's hybrid planner, tracking control and
    /// replanning with every addition off ([`Additions::PAPER`]).
    Paper,
    /// The paper's algorithm with our additions ([`Additions::ADAPTIVE`]; the default).
    #[default]
    Adaptive,
    /// Direct homing to the target (baseline).
    Homing,
    /// Jann-style T-approach (baseline).
    TApproach,
}

impl GuidanceKind {
    /// Every kind, in the order of [`GuidanceKind::id`]'s documentation.
    pub const ALL: [GuidanceKind; 4] = [
        GuidanceKind::Paper,
        GuidanceKind::Adaptive,
        GuidanceKind::Homing,
        GuidanceKind::TApproach,
    ];

    /// Parses `paper`, `adaptive`, `homing` or `t-approach`.
    pub fn from_id(id: &str) -> Result<Self> {
        Self::ALL
            .into_iter()
            .find(|k| k.id() == id)
            .ok_or_else(|| Error::Scenario {
                path: "guidance".into(),
                message: format!(
                    "unknown guidance {id:?}; use paper, adaptive, homing or t-approach"
                ),
            })
    }

    /// The identifier used in JSON and on the command line.
    pub fn id(self) -> &'static str {
        match self {
            GuidanceKind::Paper => "paper",
            GuidanceKind::Adaptive => "adaptive",
            GuidanceKind::Homing => "homing",
            GuidanceKind::TApproach => "t-approach",
        }
    }

    /// The additions this kind starts from (`None` for the baselines).
    pub(crate) fn base_additions(self) -> Option<Additions> {
        match self {
            GuidanceKind::Paper => Some(Additions::PAPER),
            GuidanceKind::Adaptive => Some(Additions::ADAPTIVE),
            GuidanceKind::Homing | GuidanceKind::TApproach => None,
        }
    }
}

/// Planner and guidance options; defaults are the paper's (Sec. IV and VI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(deny_unknown_fields, default)]
pub struct Options {
    /// Above this altitude margin the planner manages energy (Sec. IV: 5).
    pub energy_management_margin: f64,
    /// Above this margin (and up to the energy-management one) minimum-control-energy paths are
    /// planned; below it modified Dubins paths (Sec. IV: 1).
    pub min_control_energy_margin: f64,
    /// Replan when the tracking error exceeds this, m (Sec. VI: 10).
    pub replan_threshold_m: f64,
    /// Replan at most this often, Hz (Sec. VI: 0.2).
    pub replan_rate_hz: f64,
    /// Replan every guidance cycle instead (closed-loop guidance, Sec. IV).
    pub replan_every_cycle: bool,
    /// Guidance cycle rate, Hz.
    pub guidance_rate_hz: f64,
    /// Samples in a planned reference trajectory.
    pub reference_samples: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            energy_management_margin: 5.0,
            min_control_energy_margin: 1.0,
            replan_threshold_m: 10.0,
            replan_rate_hz: 0.2,
            replan_every_cycle: false,
            guidance_rate_hz: 10.0,
            reference_samples: 400,
        }
    }
}

impl Options {
    /// The paper guidance's settings from these options with `additions`.
    pub(crate) fn paper_settings(&self, additions: Additions) -> PaperSettings {
        PaperSettings {
            energy_management_margin: self.energy_management_margin,
            min_control_energy_margin: self.min_control_energy_margin,
            replan_threshold_m: self.replan_threshold_m,
            replan_rate_hz: self.replan_rate_hz,
            replan_every_cycle: self.replan_every_cycle,
            reference_samples: self.reference_samples,
            additions,
        }
    }

    /// Validates the options, naming the field at fault. The planner's own settings are checked
    /// by [`PaperSettings::validate`] (same field names); this adds the guidance rate and the
    /// bound on replanning work.
    pub fn validate(&self) -> Result<()> {
        self.paper_settings(Additions::PAPER).validate()?;
        check_range(
            "options.guidance_rate_hz",
            self.guidance_rate_hz,
            0.5,
            100.0,
        )?;
        // Replanning work: a plan costs ~8 ms natively plus ~1 µs per reference sample (the
        // hybrid planner's candidate solves), so both the replans and the samples planned per
        // second of flight bound what a scenario can ask for.
        let replans_per_s = self.max_replan_rate_hz();
        if replans_per_s > MAX_REPLANS_PER_S {
            let field = if self.replan_every_cycle {
                "options.replan_every_cycle"
            } else {
                "options.replan_rate_hz"
            };
            return Err(Error::InvalidParameter {
                field: field.into(),
                message: format!(
                    "allows {replans_per_s} replans per second (guidance_rate_hz {}, replan_rate_hz \
                     {}, replan_every_cycle {}); at most {MAX_REPLANS_PER_S} are accepted (the \
                     paper's closed loop at 10 Hz)",
                    self.guidance_rate_hz, self.replan_rate_hz, self.replan_every_cycle
                ),
            });
        }
        let work = replans_per_s * self.reference_samples as f64;
        if work > MAX_REPLAN_SAMPLES_PER_S {
            let what = if self.replan_every_cycle {
                "guidance_rate_hz (replan_every_cycle)"
            } else {
                "min(replan_rate_hz, guidance_rate_hz)"
            };
            return Err(Error::InvalidParameter {
                field: "options.reference_samples".into(),
                message: format!(
                    "{} samples at {replans_per_s} replans/s ({what}) is {work} samples planned \
                     per second; at most {MAX_REPLAN_SAMPLES_PER_S} are accepted (the paper's \
                     closed loop: 10 Hz x 400), so at most {} samples at this rate",
                    self.reference_samples,
                    libm::floor(MAX_REPLAN_SAMPLES_PER_S / replans_per_s)
                ),
            });
        }
        Ok(())
    }

    /// Most plans per second of flight the options allow: every guidance cycle with
    /// `replan_every_cycle`, else the replan rate limit (at most once a cycle).
    pub fn max_replan_rate_hz(&self) -> f64 {
        if self.replan_every_cycle {
            self.guidance_rate_hz
        } else {
            self.replan_rate_hz.min(self.guidance_rate_hz)
        }
    }
}

/// Most replans per second of flight ([`Options::max_replan_rate_hz`]): the paper's closed loop,
/// replanning every 10 Hz guidance cycle.
pub const MAX_REPLANS_PER_S: f64 = 10.0;

/// Most reference samples planned per second of flight ([`Options::max_replan_rate_hz`] ×
/// `reference_samples`): the paper's most demanding setting, closed-loop replanning every 10 Hz
/// cycle with 400 samples. With [`MAX_REPLANS_PER_S`] it bounds a flight's planning time to
/// about 0.1 s per second flown.
pub const MAX_REPLAN_SAMPLES_PER_S: f64 = 4_000.0;

/// Errors the guidance does not know about (truth dispersions of one drop).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(deny_unknown_fields, default)]
pub struct Dispersions {
    /// Navigation errors of Table 3 on/off.
    pub navigation: bool,
    /// Bound of the wind-error random walk as a fraction of V0 (paper: 0.2; 0 = off).
    pub wind_error_fraction: f64,
    /// Reading of the walk: `soft` (default) or `bound` (|W̃| held at the bound, Fig. 13).
    #[serde(skip_serializing_if = "WindErrorModel::is_soft")]
    pub wind_error_model: WindErrorModel,
    /// Gust standard deviation, m/s (0 = off).
    #[serde(alias = "gust_ms")]
    pub gust_mps: f64,
    /// True mass / nominal mass.
    pub mass_factor: f64,
    /// True C_L / nominal.
    pub lift_factor: f64,
    /// True C_D / nominal.
    pub drag_factor: f64,
}

impl Default for Dispersions {
    fn default() -> Self {
        Self {
            navigation: false,
            wind_error_fraction: 0.0,
            wind_error_model: WindErrorModel::Soft,
            gust_mps: 0.0,
            mass_factor: 1.0,
            lift_factor: 1.0,
            drag_factor: 1.0,
        }
    }
}

impl Dispersions {
    /// Validates, naming the field at fault.
    pub fn validate(&self) -> Result<()> {
        check_range(
            "errors.wind_error_fraction",
            self.wind_error_fraction,
            0.0,
            2.0,
        )?;
        check_range("errors.gust_mps", self.gust_mps, 0.0, 30.0)?;
        crate::sim::truth::TruthFactors {
            mass_factor: self.mass_factor,
            lift_factor: self.lift_factor,
            drag_factor: self.drag_factor,
        }
        .validate("errors")
    }
}

/// A complete drop scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The canopy.
    #[serde(default)]
    pub canopy: CanopyChoice,
    /// The a priori wind (also the truth wind, plus `errors`).
    #[serde(deserialize_with = "crate::strict_json::object")]
    pub wind: WindSource,
    /// Wind speed cap, m/s; `None` (the default) leaves the winds as given. How it applies is
    /// `wind_speed_cap_rule` ([`crate::wind::cap`]).
    #[serde(default)]
    #[serde(alias = "wind_speed_cap_ms")]
    pub wind_speed_cap_mps: Option<f64>,
    /// How the cap applies: clip the levels the drop flies through (default) or scale the whole
    /// profile (the paper's Sec. VI protocol).
    #[serde(default)]
    pub wind_speed_cap_rule: crate::wind::cap::CapRule,
    /// Where the target is on Earth (optional).
    #[serde(default, deserialize_with = "crate::strict_json::optional_object")]
    pub target: Option<TargetLocation>,
    /// Required final heading, degrees true; `null`/absent = into the surface wind.
    #[serde(default)]
    pub final_heading_deg: Option<f64>,
    /// The release.
    #[serde(default, deserialize_with = "crate::strict_json::object")]
    pub release: Release,
    /// Guidance law (default `adaptive`; `paper` is the published algorithm).
    #[serde(default)]
    pub guidance: GuidanceKind,
    /// Switches of the paper guidance's additions overriding `guidance`'s (README, "Departures
    /// from the paper"); ignored by the baselines.
    #[serde(default, skip_serializing_if = "is_default_options")]
    pub guidance_options: GuidanceOptions,
    /// Longitudinal (symmetric brake) control on/off.
    #[serde(default = "default_true")]
    pub longitudinal_control: bool,
    /// Planner and guidance options.
    #[serde(default, deserialize_with = "crate::strict_json::object")]
    pub options: Options,
    /// Truth dispersions for a single simulated drop.
    #[serde(default, deserialize_with = "crate::strict_json::object")]
    pub errors: Dispersions,
    /// Seed for every random draw of the simulation.
    #[serde(default)]
    #[cfg_attr(feature = "ts", tsify(type = "number | bigint"))]
    pub seed: u64,
    /// Monte Carlo campaign settings (dispersions and their sizes); absent = drops dispersed
    /// around this scenario's release with the paper's model dispersions
    /// ([`campaign::CampaignSpec::default`]).
    #[serde(default, deserialize_with = "crate::strict_json::optional_object")]
    pub campaign: Option<campaign::CampaignSpec>,
    /// The aircraft at release (drop planning, [`crate::drop_plan`]); absent: the canopy flies
    /// at trim at `release`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aircraft: Option<crate::deployment::AircraftSpec>,
    /// The deployment from exit to a flying canopy (needs `aircraft`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deployment: Option<crate::deployment::DeploymentChoice>,
    /// The aircraft's run-in for the CARP and release window (needs `aircraft`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub run_in: Option<crate::planning::carp::RunInSpec>,
    /// Grid and dispersions of the probability-of-reach map.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reach_map: Option<crate::planning::reach::ReachMapSpec>,
}

fn default_true() -> bool {
    true
}

fn is_default_options(o: &GuidanceOptions) -> bool {
    *o == GuidanceOptions::default()
}

impl Scenario {
    /// The guidance law this scenario flies with `kind` (its `guidance_options` applied to the
    /// kind's base additions and its `options` mapped onto the paper guidance's settings).
    pub(crate) fn guidance_law(&self, kind: GuidanceKind) -> Law {
        match kind.base_additions() {
            Some(base) => Law::Paper(
                self.options
                    .paper_settings(self.guidance_options.apply(base)),
            ),
            None if kind == GuidanceKind::Homing => Law::Homing,
            None => Law::TApproach,
        }
    }

    /// Parses a scenario from JSON text; errors name the JSON path (`release.heading_deg`) and
    /// the line and column of the document.
    pub fn from_json(text: &str) -> Result<Self> {
        // A UTF-8 byte-order mark (Windows editors write one) is not part of the document.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        if text.len() > MAX_SCENARIO_BYTES {
            return Err(Error::Scenario {
                path: "$".into(),
                message: format!(
                    "document is {} bytes; at most {MAX_SCENARIO_BYTES} are accepted",
                    text.len()
                ),
            });
        }
        let mut de = serde_json::Deserializer::from_str(text);
        let mut scenario: Scenario = serde_path_to_error::deserialize(&mut de)
            .map_err(|e| crate::error::json_error("", e))?;
        // Text after the document (`{…} trailing`) is an error, not ignored.
        de.end().map_err(|e| Error::Json {
            path: String::new(),
            line: Some(e.line()),
            column: Some(e.column()),
            message: "text after the end of the document".into(),
        })?;
        scenario.resolve_positions()?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// The wind source with the target's ground elevation applied: `target.elevation_m`
    /// overrides the sounding's station elevation (and the sea-level default of constant and
    /// table winds), as the README says. A `wind.ground_elevation_m` that disagrees with it is an
    /// error naming both fields; one that agrees (the page writes both) is fine.
    pub fn wind_source(&self) -> Result<std::borrow::Cow<'_, WindSource>> {
        let Some(target) = self.target.and_then(|t| t.elevation_m) else {
            return Ok(std::borrow::Cow::Borrowed(&self.wind));
        };
        let mut wind = self.wind.clone();
        let slot = match &mut wind {
            WindSource::Sounding {
                ground_elevation_m, ..
            }
            | WindSource::Constant {
                ground_elevation_m, ..
            }
            | WindSource::Table {
                ground_elevation_m, ..
            } => ground_elevation_m,
        };
        match *slot {
            Some(g) if g != target => Err(Error::Scenario {
                path: "target.elevation_m".into(),
                message: format!(
                    "{target} m differs from wind.ground_elevation_m = {g} m; give the ground \
                     elevation once (or the same value in both)"
                ),
            }),
            _ => {
                *slot = Some(target);
                Ok(std::borrow::Cow::Owned(wind))
            }
        }
    }

    /// Fills the release's north/east from a latitude/longitude or bearing/distance form
    /// ([`geo::resolve_release`]); [`Self::from_json`] and [`crate::api::Prepared::new`] call it.
    pub(crate) fn resolve_positions(&mut self) -> Result<()> {
        geo::resolve_release(&mut self.release, self.target.as_ref())
    }

    /// Validates every numeric field, naming the one at fault.
    pub fn validate(&self) -> Result<()> {
        check_range(
            "release.north_m",
            self.release.north_m,
            -200_000.0,
            200_000.0,
        )?;
        check_range("release.east_m", self.release.east_m, -200_000.0, 200_000.0)?;
        check_range(
            "release.altitude_agl_m",
            self.release.altitude_agl_m,
            1.0,
            15_000.0,
        )?;
        check_finite("release.heading_deg", self.release.heading_deg)?;
        if let Some(h) = self.final_heading_deg {
            check_finite("final_heading_deg", h)?;
        }
        if let Some(c) = self.wind_speed_cap_mps {
            check_range("wind_speed_cap_mps", c, 0.1, 200.0)?;
        }
        if let Some(t) = &self.target {
            check_range("target.latitude_deg", t.latitude_deg, -90.0, 90.0)?;
            check_range("target.longitude_deg", t.longitude_deg, -180.0, 180.0)?;
            if let Some(e) = t.elevation_m {
                check_range("target.elevation_m", e, -500.0, 9_000.0)?;
            }
        }
        self.options.validate()?;
        self.errors.validate()?;
        if self.seed > crate::random::SEED_MASK {
            return Err(Error::InvalidParameter {
                field: "seed".into(),
                message: format!(
                    "must be below 2^53 (JavaScript numbers hold it exactly), got {}",
                    self.seed
                ),
            });
        }
        if let Some(c) = &self.campaign {
            c.validate()?;
        }
        validate_drop_fields(self)?;
        Ok(())
    }
}

/// The drop-planning fields' checks that need no wind (`aircraft`, `deployment`, `run_in`,
/// `reach_map`; called by [`Scenario::validate`]).
fn validate_drop_fields(s: &Scenario) -> Result<()> {
    if let Some(d) = &s.deployment {
        if s.aircraft.is_none() {
            return Err(crate::error::invalid(
                "deployment",
                "needs `aircraft` (ground speed, heading, altitude)",
            ));
        }
        d.build()?;
    }
    if s.run_in.is_some() && s.aircraft.is_none() {
        return Err(crate::error::invalid(
            "run_in",
            "needs `aircraft` (ground speed, heading, altitude)",
        ));
    }
    if let Some(a) = &s.aircraft {
        // The MSL form is checked against the ground elevation in `DropConfig::new`.
        if a.altitude_agl_m.is_some() {
            a.altitude_agl(0.0)?;
        }
        crate::error::check_range("aircraft.ground_speed_mps", a.ground_speed_mps, 0.0, 400.0)?;
        crate::error::check_finite("aircraft.heading_deg", a.heading_deg)?;
    }
    if let Some(r) = &s.reach_map {
        r.validate()?;
    }
    Ok(())
}
