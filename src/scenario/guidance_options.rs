//! The scenario's `guidance_options`: per-switch overrides of the paper guidance's additions
//! ([`crate::guidance::variant::Additions`]), mapped onto them by [`GuidanceOptions::apply`].
//! Its own file for the size of `scenario.rs`.

use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::guidance::variant::Additions;

/// Switches of the paper guidance's additions that override those of `guidance` (`paper`: all
/// off, `adaptive`: all on); absent = the base's. Names and meanings:
/// [`crate::guidance::variant::Additions`] (README, "Departures from the paper").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(deny_unknown_fields, default)]
pub struct GuidanceOptions {
    /// [`Additions::wind_error_estimate`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_error_estimate: Option<bool>,
    /// [`Additions::periodic_replanning`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub periodic_replanning: Option<bool>,
    /// [`Additions::final_heading_relaxation`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub final_heading_relaxation: Option<bool>,
    /// [`Additions::measured_cross_track_rate`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub measured_cross_track_rate: Option<bool>,
    /// [`Additions::short_middle_ccc`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub short_middle_ccc: Option<bool>,
    /// [`Additions::stay_near_min_energy`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stay_near_min_energy: Option<bool>,
    /// [`Additions::bank_feed_forward`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bank_feed_forward: Option<bool>,
    /// [`Additions::energy_height`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub energy_height: Option<bool>,
    /// [`Additions::eta_at_planning_rate`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eta_at_planning_rate: Option<bool>,
    /// [`Additions::wind_error_full_horizon`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_error_full_horizon: Option<bool>,
    /// [`Additions::wind_error_kalman`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_error_kalman: Option<bool>,
    /// [`Additions::relaxation_nearest_heading`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relaxation_nearest_heading: Option<bool>,
    /// [`Additions::wind_error_gate`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_error_gate: Option<bool>,
    /// [`Additions::cross_track_rate_gate`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cross_track_rate_gate: Option<bool>,
    /// [`Additions::landing_heading_fence`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub landing_heading_fence: Option<bool>,
    /// [`Additions::stay_near_gate`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stay_near_gate: Option<bool>,
    /// [`Additions::performance_estimate`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub performance_estimate: Option<bool>,
    /// [`Additions::cross_track_rate_blend`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cross_track_rate_blend: Option<bool>,
    /// [`Additions::short_dubins_approach`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub short_dubins_approach: Option<bool>,
    /// [`Additions::late_plan_hold`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub late_plan_hold: Option<bool>,
    /// [`Additions::landing_flare`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub landing_flare: Option<bool>,
    /// [`Additions::stretched_dubins_fallback`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stretched_dubins_fallback: Option<bool>,
    /// [`Additions::landing_fence_radius_budget`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub landing_fence_radius_budget: Option<bool>,
    /// [`Additions::lateral_final_glide`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lateral_final_glide: Option<bool>,
    /// [`Additions::turn_drift`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub turn_drift: Option<bool>,
    /// [`Additions::strong_wind_reserve`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub strong_wind_reserve: Option<bool>,
}

impl GuidanceOptions {
    /// `base` with the switches given here replaced.
    pub fn apply(&self, base: Additions) -> Additions {
        let mut out = base;
        let mut given = *self;
        for name in Additions::NAMES {
            if let (Some(Some(on)), Ok(slot)) =
                (given.slot_mut(name).copied(), out.switch_mut(name))
            {
                *slot = on;
            }
        }
        out
    }

    /// Sets the switch `name` ([`Additions::NAMES`]) to `on`.
    pub fn set(&mut self, name: &str, on: bool) -> Result<()> {
        match self.slot_mut(name) {
            Some(slot) => {
                *slot = Some(on);
                Ok(())
            }
            // The guidance's own list names the known switches.
            None => {
                let mut probe = Additions::PAPER;
                probe.switch_mut(name).map(|_| ())
            }
        }
    }

    /// The override of the switch `name`, `None` for a name that is no switch.
    fn slot_mut(&mut self, name: &str) -> Option<&mut Option<bool>> {
        Some(match name {
            "wind_error_estimate" => &mut self.wind_error_estimate,
            "periodic_replanning" => &mut self.periodic_replanning,
            "final_heading_relaxation" => &mut self.final_heading_relaxation,
            "measured_cross_track_rate" => &mut self.measured_cross_track_rate,
            "short_middle_ccc" => &mut self.short_middle_ccc,
            "stay_near_min_energy" => &mut self.stay_near_min_energy,
            "bank_feed_forward" => &mut self.bank_feed_forward,
            "energy_height" => &mut self.energy_height,
            "eta_at_planning_rate" => &mut self.eta_at_planning_rate,
            "wind_error_full_horizon" => &mut self.wind_error_full_horizon,
            "wind_error_kalman" => &mut self.wind_error_kalman,
            "relaxation_nearest_heading" => &mut self.relaxation_nearest_heading,
            "wind_error_gate" => &mut self.wind_error_gate,
            "cross_track_rate_gate" => &mut self.cross_track_rate_gate,
            "landing_heading_fence" => &mut self.landing_heading_fence,
            "stay_near_gate" => &mut self.stay_near_gate,
            "performance_estimate" => &mut self.performance_estimate,
            "cross_track_rate_blend" => &mut self.cross_track_rate_blend,
            "short_dubins_approach" => &mut self.short_dubins_approach,
            "late_plan_hold" => &mut self.late_plan_hold,
            "landing_flare" => &mut self.landing_flare,
            "stretched_dubins_fallback" => &mut self.stretched_dubins_fallback,
            "landing_fence_radius_budget" => &mut self.landing_fence_radius_budget,
            "lateral_final_glide" => &mut self.lateral_final_glide,
            "turn_drift" => &mut self.turn_drift,
            "strong_wind_reserve" => &mut self.strong_wind_reserve,
            _ => return None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_switch_has_an_override_and_each_sets_only_its_own() {
        for name in Additions::NAMES {
            let mut given = GuidanceOptions::default();
            given.set(name, true).unwrap();
            let mut expected = Additions::PAPER;
            *expected.switch_mut(name).unwrap() = true;
            assert_eq!(given.apply(Additions::PAPER), expected, "{name}");
            let mut off = GuidanceOptions::default();
            off.set(name, false).unwrap();
            let mut expected = Additions::ADAPTIVE;
            *expected.switch_mut(name).unwrap() = false;
            assert_eq!(off.apply(Additions::ADAPTIVE), expected, "{name}");
        }
        assert_eq!(
            GuidanceOptions::default().apply(Additions::ADAPTIVE),
            Additions::ADAPTIVE
        );
        assert!(GuidanceOptions::default()
            .set("no_such_switch", true)
            .is_err());
    }
}
