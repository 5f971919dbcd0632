//! The paper's brake curve, L/D against symmetric brake (Sec. VI: 1.7 / 2.1 / 2.9 at 50 / 70 /
//! 90 %), and which way it is read ([`BrakeModel`]). Its own file so that the canopy
//! specification (which names the reading) and the aerodynamics (which evaluate it) both use it
//! without naming each other in a circle; [`crate::model::aero`] documents the model.

/// L/D of the paper's brake curve at brake fraction δ.
#[inline]
pub(crate) fn paper_ld(brake: f64) -> f64 {
    2.45 - 4.0 * brake + 5.0 * brake * brake
}

/// Which way L/D changes with brake (a reading of Sec. VI; [`crate::model::aero`] explains it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(rename_all = "kebab-case")]
pub enum BrakeModel {
    /// More brake, higher L/D: 1.7 / 2.1 / 2.9 at 50 / 70 / 90 % (default).
    #[default]
    RisingLd,
    /// More brake, lower L/D: 2.9 / 2.1 / 1.7 at 50 / 70 / 90 %.
    FallingLd,
}

impl BrakeModel {
    /// True for the default (serialisation skips it).
    pub fn is_default(&self) -> bool {
        *self == BrakeModel::default()
    }

    /// The brake fraction at which the paper's parabola is read for brake `brake` about trim
    /// `trim`.
    #[inline]
    pub(crate) fn curve_brake(self, brake: f64, trim: f64) -> f64 {
        match self {
            BrakeModel::RisingLd => brake,
            BrakeModel::FallingLd => 2.0 * trim - brake,
        }
    }
}
