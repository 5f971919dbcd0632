//! Where a campaign's drops start: around the user's release (the default), or the paper's
//! protocol (Sec. VI: uniform in an 800 m square about the target in the wind-fixed frame, with a
//! uniformly random heading), which answers "how well does the guidance do from anywhere near the
//! target" rather than "how well does *this* drop do".
//!
//! ```json
//! { "kind": "around-release", "sigma_north_m": 50, "sigma_east_m": 50, "heading_sigma_deg": 15 }
//! { "kind": "around-release", "cep_m": 60 }
//! { "kind": "paper-square", "half_width_m": 400, "random_heading": true }
//! ```
//!
//! Old campaign documents named `position_square_m` (the square's side) and `random_heading`
//! at the top level; [`LegacyRelease`] reads them with exactly their old meaning.

use glam::DVec2;
use rand_core::RngCore;
use serde::{Deserialize, Serialize};

use crate::error::{check_range, invalid, Result};
use crate::frames::{deg_to_rad, rad_to_deg, TWO_PI};
use crate::random::{standard_normal, uniform};

/// CEP / σ for a circular normal distribution: CEP = σ √(2 ln 2).
pub const CEP_PER_SIGMA: f64 = 1.177_410_022_515_474_7;

/// Default 1σ release-point error per axis, m (an assumption of ours, not a published figure:
/// set your own from the aircraft's navigation and the deployment's scatter).
pub const DEFAULT_SIGMA_M: f64 = 50.0;
/// Default 1σ heading scatter at release, degrees (likewise ours).
pub const DEFAULT_HEADING_SIGMA_DEG: f64 = 15.0;
/// The paper's square half-width, m (Sec. VI: 800 m square).
pub const PAPER_HALF_WIDTH_M: f64 = 400.0;

/// How a campaign disperses the start of each drop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ReleaseDispersion {
    /// Normal errors about the scenario's release point (ground frame) and heading.
    AroundRelease {
        /// 1σ north error, m (default 50, or from `cep_m`).
        #[serde(default)]
        sigma_north_m: Option<f64>,
        /// 1σ east error, m (default 50, or from `cep_m`).
        #[serde(default)]
        sigma_east_m: Option<f64>,
        /// Circular error probable instead of the two σ: σ = CEP / 1.1774 on both axes.
        #[serde(default)]
        cep_m: Option<f64>,
        /// 1σ heading scatter, degrees (default 15).
        #[serde(default = "default_heading_sigma")]
        heading_sigma_deg: f64,
        /// Draw the heading uniformly in [0°, 360°) instead (the paper's random heading).
        #[serde(default)]
        random_heading: bool,
    },
    /// The paper's protocol: uniform in a square of half-width `half_width_m` centred on the
    /// target in the wind-fixed frame (so the drift of each run's wind is removed), the scenario's
    /// release point ignored.
    PaperSquare {
        /// Half the square's side, m (paper: 400).
        #[serde(default = "default_half_width")]
        half_width_m: f64,
        /// Uniformly random heading (paper) instead of the scenario's.
        #[serde(default = "default_true")]
        random_heading: bool,
    },
}

fn default_heading_sigma() -> f64 {
    DEFAULT_HEADING_SIGMA_DEG
}
fn default_half_width() -> f64 {
    PAPER_HALF_WIDTH_M
}
fn default_true() -> bool {
    true
}

impl Default for ReleaseDispersion {
    fn default() -> Self {
        Self::AroundRelease {
            sigma_north_m: None,
            sigma_east_m: None,
            cep_m: None,
            heading_sigma_deg: DEFAULT_HEADING_SIGMA_DEG,
            random_heading: false,
        }
    }
}

/// Where one run starts, before the square's wind-fixed point is taken to the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DrawnStart {
    /// A ground-frame point (north, east), m.
    Ground(DVec2),
    /// A wind-fixed point (the paper's square): to the ground with the run's wind.
    WindFixed(DVec2),
}

impl ReleaseDispersion {
    /// The paper's Sec. VI protocol: the 800 m square and a random heading.
    pub const PAPER: Self = Self::PaperSquare {
        half_width_m: PAPER_HALF_WIDTH_M,
        random_heading: true,
    };

    /// No release dispersion: every run starts at the scenario's release point and heading.
    pub const NONE: Self = Self::AroundRelease {
        sigma_north_m: Some(0.0),
        sigma_east_m: Some(0.0),
        cep_m: None,
        heading_sigma_deg: 0.0,
        random_heading: false,
    };

    /// Whether each run's heading is drawn uniformly (then it replaces the aircraft's heading
    /// when the scenario has an `aircraft`).
    pub fn random_heading(&self) -> bool {
        match *self {
            Self::AroundRelease { random_heading, .. }
            | Self::PaperSquare { random_heading, .. } => random_heading,
        }
    }

    /// The 1σ (north, east) of [`Self::AroundRelease`], m (`None` for the square).
    pub fn sigmas(&self) -> Option<(f64, f64)> {
        match *self {
            Self::AroundRelease {
                sigma_north_m,
                sigma_east_m,
                cep_m,
                ..
            } => {
                let from_cep = cep_m.map(|c| c / CEP_PER_SIGMA);
                let default = from_cep.unwrap_or(DEFAULT_SIGMA_M);
                Some((
                    sigma_north_m.unwrap_or(default),
                    sigma_east_m.unwrap_or(default),
                ))
            }
            Self::PaperSquare { .. } => None,
        }
    }

    /// Validates, naming the field at fault.
    pub fn validate(&self) -> Result<()> {
        const AT: &str = "campaign.release_dispersion";
        match *self {
            Self::AroundRelease {
                sigma_north_m,
                sigma_east_m,
                cep_m,
                heading_sigma_deg,
                ..
            } => {
                if cep_m.is_some() && (sigma_north_m.is_some() || sigma_east_m.is_some()) {
                    return Err(invalid(
                        &format!("{AT}.cep_m"),
                        "give either cep_m or sigma_north_m/sigma_east_m, not both",
                    ));
                }
                for (name, v) in [
                    ("sigma_north_m", sigma_north_m),
                    ("sigma_east_m", sigma_east_m),
                    ("cep_m", cep_m),
                ] {
                    if let Some(v) = v {
                        check_range(&format!("{AT}.{name}"), v, 0.0, 50_000.0)?;
                    }
                }
                check_range(
                    &format!("{AT}.heading_sigma_deg"),
                    heading_sigma_deg,
                    0.0,
                    180.0,
                )?;
            }
            Self::PaperSquare { half_width_m, .. } => {
                check_range(&format!("{AT}.half_width_m"), half_width_m, 0.0, 50_000.0)?;
            }
        }
        Ok(())
    }

    /// Draws one run's start: position and heading (degrees true) about the scenario's release
    /// `(release, heading_deg)`. The draws, in order: the square's two uniforms (north, east) or
    /// the two normals (north, east); then the heading (a uniform when random, else a normal for
    /// [`Self::AroundRelease`], nothing for a square without random heading). The square's order
    /// is the one campaigns always used, so the paper's protocol reproduces earlier results.
    pub fn draw(
        &self,
        rng: &mut impl RngCore,
        release: DVec2,
        heading_deg: f64,
    ) -> (DrawnStart, f64) {
        match *self {
            Self::PaperSquare {
                half_width_m,
                random_heading,
            } => {
                let start = if half_width_m > 0.0 {
                    DrawnStart::WindFixed(DVec2::new(
                        uniform(rng, -half_width_m, half_width_m),
                        uniform(rng, -half_width_m, half_width_m),
                    ))
                } else {
                    DrawnStart::WindFixed(DVec2::ZERO)
                };
                let heading = if random_heading {
                    rad_to_deg(uniform(rng, 0.0, TWO_PI))
                } else {
                    heading_deg
                };
                (start, heading)
            }
            Self::AroundRelease {
                heading_sigma_deg,
                random_heading,
                ..
            } => {
                let (sn, se) = self.sigmas().unwrap_or((0.0, 0.0));
                let dn = sn * standard_normal(rng);
                let de = se * standard_normal(rng);
                let heading = if random_heading {
                    rad_to_deg(uniform(rng, 0.0, TWO_PI))
                } else {
                    heading_deg + rad_to_deg(deg_to_rad(heading_sigma_deg) * standard_normal(rng))
                };
                (DrawnStart::Ground(release + DVec2::new(dn, de)), heading)
            }
        }
    }
}

/// The release fields of campaign documents written before `release_dispersion` existed.
/// A document naming either reads as it always did: `position_square_m` > 0 is the paper's square
/// of that side (half-width = side / 2) in the wind-fixed frame; 0 keeps the scenario's release
/// point; `random_heading` (default true, the old default) draws the heading uniformly. The one
/// absent takes its old default (800 m, true).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LegacyRelease {
    /// Old `position_square_m`.
    pub position_square_m: Option<f64>,
    /// Old `random_heading`.
    pub random_heading: Option<bool>,
}

impl LegacyRelease {
    /// The dispersion the old fields meant, or `None` when the document names neither.
    pub fn dispersion(&self) -> Result<Option<ReleaseDispersion>> {
        if self.position_square_m.is_none() && self.random_heading.is_none() {
            return Ok(None);
        }
        let side = self.position_square_m.unwrap_or(800.0);
        check_range("campaign.position_square_m", side, 0.0, 100_000.0)?;
        let random_heading = self.random_heading.unwrap_or(true);
        Ok(Some(if side > 0.0 {
            ReleaseDispersion::PaperSquare {
                half_width_m: 0.5 * side,
                random_heading,
            }
        } else {
            ReleaseDispersion::AroundRelease {
                sigma_north_m: Some(0.0),
                sigma_east_m: Some(0.0),
                cep_m: None,
                heading_sigma_deg: 0.0,
                random_heading,
            }
        }))
    }
}
