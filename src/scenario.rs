//! The scenario: one JSON document that says everything about a drop — canopy, wind, target,
//! required final heading, release, guidance and options. The README ("Scenario format")
//! documents it; unknown fields and bad values are errors that name the JSON path.
//!
//! Conventions at this edge: headings and wind directions in degrees true (wind: *from*), lengths
//! in metres, heights AGL unless a name says MSL.

use serde::{Deserialize, Serialize};

use crate::error::{check_finite, check_range, Error, Result};
use crate::model::canopy::{Canopy, CanopySpec, Preset};

/// Most bytes a scenario document may have (a pasted sounding rides inside it).
pub const MAX_SCENARIO_BYTES: usize = 8 * 1024 * 1024;

/// The canopy: a preset, optionally with some fields overridden, or a full specification.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum CanopyChoice {
    /// `{"preset": "parafoil-1", "overrides": {"mass_kg": 140}}`.
    Preset {
        /// Preset identifier: `parafoil-1`, `parafoil-2`, `snowflake`, `x-38`.
        preset: String,
        /// Fields of [`CanopySpec`] to replace (same names).
        #[serde(default)]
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

/// The release: where, how high and which way the canopy starts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Release {
    /// Release point north of the target, m (ground frame).
    pub north_m: f64,
    /// Release point east of the target, m.
    pub east_m: f64,
    /// Release height above the target's ground, m.
    pub altitude_agl_m: f64,
    /// Initial heading, degrees true.
    pub heading_deg: f64,
}

impl Default for Release {
    fn default() -> Self {
        Self {
            north_m: -300.0,
            east_m: -200.0,
            altitude_agl_m: 600.0,
            heading_deg: 0.0,
        }
    }
}

/// Which guidance flies the drop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum GuidanceKind {
    /// The paper's hybrid planner with tracking control and replanning.
    #[default]
    Paper,
    /// Direct homing to the target (baseline).
    Homing,
    /// Jann-style T-approach (baseline).
    TApproach,
}

impl GuidanceKind {
    /// Parses `paper`, `homing` or `t-approach`.
    pub fn from_id(id: &str) -> Result<Self> {
        match id {
            "paper" => Ok(Self::Paper),
            "homing" => Ok(Self::Homing),
            "t-approach" => Ok(Self::TApproach),
            other => Err(Error::Scenario {
                path: "guidance".into(),
                message: format!("unknown guidance {other:?}; use paper, homing or t-approach"),
            }),
        }
    }
}

/// Planner and guidance options; defaults are the paper's (Sec. IV and VI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
    /// Validates the options, naming the field at fault.
    pub fn validate(&self) -> Result<()> {
        check_range(
            "options.min_control_energy_margin",
            self.min_control_energy_margin,
            0.0,
            100.0,
        )?;
        check_range(
            "options.energy_management_margin",
            self.energy_management_margin,
            self.min_control_energy_margin,
            1000.0,
        )?;
        check_range(
            "options.replan_threshold_m",
            self.replan_threshold_m,
            0.0,
            1e6,
        )?;
        check_range("options.replan_rate_hz", self.replan_rate_hz, 1e-3, 100.0)?;
        check_range(
            "options.guidance_rate_hz",
            self.guidance_rate_hz,
            0.5,
            100.0,
        )?;
        if !(20..=20_000).contains(&self.reference_samples) {
            return Err(Error::InvalidParameter {
                field: "options.reference_samples".into(),
                message: format!("must be 20 to 20000, got {}", self.reference_samples),
            });
        }
        Ok(())
    }
}

/// Errors the guidance does not know about (truth dispersions of one drop).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Dispersions {
    /// Navigation errors of Table 3 on/off.
    pub navigation: bool,
    /// Bound of the wind-error random walk as a fraction of V0 (paper: 0.2; 0 = off).
    pub wind_error_fraction: f64,
    /// Gust standard deviation, m/s (0 = off).
    pub gust_ms: f64,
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
            gust_ms: 0.0,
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
        check_range("errors.gust_ms", self.gust_ms, 0.0, 30.0)?;
        check_range("errors.mass_factor", self.mass_factor, 0.2, 5.0)?;
        check_range("errors.lift_factor", self.lift_factor, 0.2, 5.0)?;
        check_range("errors.drag_factor", self.drag_factor, 0.2, 5.0)?;
        Ok(())
    }
}

/// A complete drop scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The canopy.
    #[serde(default)]
    pub canopy: CanopyChoice,
    /// The a priori wind (also the truth wind, plus `errors`).
    pub wind: crate::wind::source::WindSource,
    /// Scale the wind profile so that no level exceeds this speed, m/s (paper: 30). Optional.
    #[serde(default)]
    pub wind_speed_cap_ms: Option<f64>,
    /// Where the target is on Earth (optional).
    #[serde(default)]
    pub target: Option<TargetLocation>,
    /// Required final heading, degrees true; `null`/absent = into the surface wind.
    #[serde(default)]
    pub final_heading_deg: Option<f64>,
    /// The release.
    #[serde(default)]
    pub release: Release,
    /// Guidance law.
    #[serde(default)]
    pub guidance: GuidanceKind,
    /// Longitudinal (symmetric brake) control on/off.
    #[serde(default = "default_true")]
    pub longitudinal_control: bool,
    /// Planner and guidance options.
    #[serde(default)]
    pub options: Options,
    /// Truth dispersions for a single simulated drop.
    #[serde(default)]
    pub errors: Dispersions,
    /// Seed for every random draw of the simulation.
    #[serde(default)]
    pub seed: u64,
    /// Monte Carlo campaign settings (dispersions and their sizes); absent = the paper's
    /// all-dispersions case ([`crate::montecarlo::CampaignSpec::default`]).
    #[serde(default)]
    pub campaign: Option<crate::montecarlo::CampaignSpec>,
    /// The aircraft at release (drop planning, [`crate::drop_plan`]); absent: the canopy flies
    /// at trim at `release`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aircraft: Option<crate::sim::deployment::AircraftSpec>,
    /// The deployment from exit to a flying canopy (needs `aircraft`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deployment: Option<crate::sim::deployment::DeploymentChoice>,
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

impl Scenario {
    /// Parses a scenario from JSON text; errors name the JSON path (`release.heading_deg`) and
    /// the line and column of the document.
    pub fn from_json(text: &str) -> Result<Self> {
        if text.len() > MAX_SCENARIO_BYTES {
            return Err(Error::Scenario {
                path: "$".into(),
                message: format!(
                    "document is {} bytes; at most {MAX_SCENARIO_BYTES} are accepted",
                    text.len()
                ),
            });
        }
        let de = &mut serde_json::Deserializer::from_str(text);
        let scenario: Scenario = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            Error::Scenario {
                path,
                message: format!(
                    "{} (line {}, column {})",
                    inner,
                    inner.line(),
                    inner.column()
                ),
            }
        })?;
        scenario.validate()?;
        Ok(scenario)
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
        if let Some(c) = self.wind_speed_cap_ms {
            check_range("wind_speed_cap_ms", c, 0.0, 200.0)?;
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
        crate::drop_plan::validate_fields(self)?;
        Ok(())
    }
}
