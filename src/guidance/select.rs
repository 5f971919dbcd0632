//! `Guidance`: one embeddable stepping object over every guidance law (`Guidance::new(config)`,
//! then `update(navigation) -> Command` each cycle), so a flight computer, a hardware-in-the-loop
//! rig, the simulator and the page all run the same code.

use crate::error::Result;
use crate::guidance::baseline::{DirectHoming, TApproach, TApproachConfig};
use crate::guidance::paper::{PaperGuidance, PaperGuidanceConfig};
use crate::guidance::variant::Law;
use crate::guidance::{Command, GuidanceLaw, GuidanceStatus, Navigation};
use crate::model::canopy::Canopy;
use crate::wind::profile::WindProfile;

/// What every guidance law is told before release.
#[derive(Debug, Clone)]
pub struct GuidanceConfig {
    /// Which law (with the paper guidance's settings and additions).
    pub law: Law,
    /// The canopy as known (nominal).
    pub canopy: Canopy,
    /// The a priori wind.
    pub wind: WindProfile,
    /// Required final heading, radians (ground frame).
    pub final_heading: f64,
    /// Longitudinal control available.
    pub longitudinal_control: bool,
}

/// Any guidance law.
#[derive(Debug, Clone)]
pub enum Guidance {
    /// The paper's planner and tracking controller.
    Paper(Box<PaperGuidance>),
    /// Direct homing baseline.
    Homing(Box<DirectHoming>),
    /// T-approach baseline.
    TApproach(Box<TApproach>),
}

impl Guidance {
    /// Builds the law (validates the configuration).
    pub fn new(config: GuidanceConfig) -> Result<Self> {
        Ok(match config.law {
            Law::Paper(settings) => {
                Guidance::Paper(Box::new(PaperGuidance::new(PaperGuidanceConfig {
                    canopy: config.canopy,
                    wind: config.wind,
                    final_heading: config.final_heading,
                    settings,
                    longitudinal_control: config.longitudinal_control,
                })?))
            }
            Law::Homing => {
                Guidance::Homing(Box::new(DirectHoming::new(&config.canopy, &config.wind)))
            }
            Law::TApproach => Guidance::TApproach(Box::new(TApproach::new(
                &config.canopy,
                &config.wind,
                config.final_heading,
                TApproachConfig {
                    longitudinal_control: config.longitudinal_control,
                    ..TApproachConfig::default()
                },
            ))),
        })
    }

    /// One guidance cycle ([`GuidanceLaw::update`]) that refuses to hand out a non-finite
    /// command: a bank or brake that is NaN or infinite is an [`crate::Error::Flight`]
    /// ([`crate::error::FlightFailure::NonFiniteCommand`]) naming the values and the time.
    pub fn try_update(&mut self, nav: &Navigation) -> Result<Command> {
        let command = self.update(nav);
        if command.bank.is_finite() && command.longitudinal.is_finite() {
            Ok(command)
        } else {
            Err(crate::error::flight_failure(
                crate::error::FlightFailure::NonFiniteCommand,
                format!(
                    "the guidance law returned a non-finite command (bank {}, longitudinal {}) \
                     at t = {} s",
                    command.bank, command.longitudinal, nav.time
                ),
            ))
        }
    }

    /// The paper guidance inside, if that is the law.
    pub fn paper(&self) -> Option<&PaperGuidance> {
        match self {
            Guidance::Paper(p) => Some(p),
            _ => None,
        }
    }
}

impl GuidanceLaw for Guidance {
    fn update(&mut self, nav: &Navigation) -> Command {
        match self {
            Guidance::Paper(g) => g.update(nav),
            Guidance::Homing(g) => g.update(nav),
            Guidance::TApproach(g) => g.update(nav),
        }
    }

    fn status(&self) -> GuidanceStatus {
        match self {
            Guidance::Paper(g) => g.status(),
            Guidance::Homing(g) => g.status(),
            Guidance::TApproach(g) => g.status(),
        }
    }
}
