//! The drop of a prepared scenario: where the guided flight starts (the release, or the opening
//! state after a deployment), the truth set-up ([`drop_setup`]) and the guidance configuration
//! ([`guidance_config`]) that `simulate`, the stepping `Guidance` binding and the CARP
//! closed-loop check fly. A Monte Carlo run still assembles its own from the drawn dispersions
//! (`montecarlo::Campaign`, with [`canopy_start_for`] from here); that its replay through
//! `simulate` lands where the campaign says is held by tests/montecarlo_acceptance.rs.

use glam::DVec2;

use super::Prepared;
use crate::deployment::{self, DeploymentSpec, Opening, ReleaseState};
use crate::error::Result;
use crate::model::canopy::Canopy;
use crate::scenario::Scenario;
use crate::wind::profile::WindProfile;

/// The drop-planning part of a prepared scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct DropConfig {
    /// The aircraft at the scenario's release point.
    pub aircraft: ReleaseState,
    /// The deployment, when the scenario has one.
    pub deployment: Option<DeploymentSpec>,
    /// The opening state of the scenario's release (a priori wind, nominal canopy); without a
    /// deployment, the release itself.
    pub opening: Opening,
}

fn no_deployment_opening(release: &ReleaseState) -> Opening {
    Opening {
        north_m: release.position.x,
        east_m: release.position.y,
        height_agl_m: release.height,
        heading: release.heading,
        heading_deg: crate::frames::heading_to_deg(release.heading),
        time_s: 0.0,
        altitude_loss_m: 0.0,
        inflation_start_s: 0.0,
        ground_speed_ms: release.ground_speed,
        sink_ms: 0.0,
    }
}

impl DropConfig {
    /// `None` when the scenario has no `aircraft`.
    pub fn new(s: &Scenario, wind: &WindProfile, canopy: &Canopy) -> Result<Option<Self>> {
        let Some(a) = &s.aircraft else {
            return Ok(None);
        };
        let position = DVec2::new(s.release.north_m, s.release.east_m);
        let aircraft = ReleaseState::from_aircraft(a, position, wind.ground_elevation())?;
        let deployment = s.deployment.as_ref().map(|d| d.build()).transpose()?;
        let opening = open(deployment.as_ref(), canopy, wind, &aircraft)?;
        Ok(Some(Self {
            aircraft,
            deployment,
            opening,
        }))
    }
}

/// The opening state of a release (`deployment` `None`: the release itself).
pub fn open(
    deployment: Option<&DeploymentSpec>,
    canopy: &Canopy,
    wind: &WindProfile,
    release: &ReleaseState,
) -> Result<Opening> {
    match deployment {
        Some(d) => deployment::deploy(
            d,
            canopy.mass,
            deployment::canopy_drag_area(canopy),
            wind,
            release,
        ),
        None => Ok(no_deployment_opening(release)),
    }
}

/// Where the guided flight of a Monte Carlo run starts: (position, height AGL, heading) for a
/// release at `release` in `wind`; `heading` overrides the aircraft's (a drawn heading).
/// Without `aircraft`: the release itself at the scenario's release height.
pub fn canopy_start_for(
    prepared: &Prepared,
    wind: &WindProfile,
    release: DVec2,
    heading: f64,
    heading_drawn: bool,
) -> Result<(DVec2, f64, f64)> {
    let Some(cfg) = &prepared.drop else {
        return Ok((release, prepared.scenario.release.altitude_agl_m, heading));
    };
    let mut aircraft = cfg.aircraft;
    aircraft.position = release;
    if heading_drawn {
        aircraft.heading = heading;
    }
    let o = open(cfg.deployment.as_ref(), &prepared.canopy, wind, &aircraft)?;
    Ok((o.position(), o.height_agl_m, o.heading))
}

/// The drop set-up of a scenario (truth = a priori wind + the scenario's errors).
pub fn drop_setup(prepared: &Prepared) -> crate::sim::drop::DropSetup {
    use crate::sim::drop::DropSetup;
    let s = &prepared.scenario;
    let (start, height, heading) = prepared.canopy_start();
    let mut setup = DropSetup::nominal(
        prepared.canopy.clone(),
        prepared.wind.clone(),
        start,
        height,
        heading,
    );
    setup.dispersions = crate::sim::truth::Dispersions {
        mass_factor: s.errors.mass_factor,
        lift_factor: s.errors.lift_factor,
        drag_factor: s.errors.drag_factor,
    };
    if s.errors.wind_error_fraction > 0.0 || s.errors.gust_ms > 0.0 {
        setup.wind_error = crate::sim::wind_error::WindErrorConfig {
            enabled: true,
            bound_fraction: s.errors.wind_error_fraction,
            model: s.errors.wind_error_model,
            gust_sigma_ms: s.errors.gust_ms,
            ..Default::default()
        };
    }
    if s.errors.navigation {
        setup.navigation = crate::sim::navigation::NavigationErrorConfig::default();
    }
    setup.seed = s.seed;
    setup.longitudinal_control = s.longitudinal_control;
    setup.guidance_rate_hz = s.options.guidance_rate_hz;
    setup
}

/// The guidance configuration of a scenario.
pub fn guidance_config(prepared: &Prepared) -> crate::guidance::select::GuidanceConfig {
    crate::guidance::select::GuidanceConfig {
        law: prepared.scenario.guidance_law(prepared.scenario.guidance),
        canopy: prepared.canopy.clone(),
        wind: prepared.wind.clone(),
        final_heading: prepared.final_heading,
        longitudinal_control: prepared.scenario.longitudinal_control,
    }
}
