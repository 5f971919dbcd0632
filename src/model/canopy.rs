//! Canopy performance for planning (paper Sec. II.B.1, eqs. 17–22 and 77) and canopy presets.
//!
//! A canopy is described by the paper's three planning parameters — straight-glide L/D (γ_G),
//! glide airspeed V0 at a reference density, maximum turn rate ψ̇max — plus the control limits of
//! Table 2 and, for the truth simulation, the canopy area and suspended mass.
//!
//! [`Canopy`] holds SI values (radians, rad/s); [`CanopySpec`] is the edge form (degrees, JSON).

use serde::{Deserialize, Serialize};

use crate::error::{check_positive, check_range, invalid, Result};
use crate::frames::{deg_to_rad, rad_to_deg, GRAVITY};
use crate::model::atmosphere::isa_density;
use crate::model::brake::BrakeModel;

/// Range of the trim resultant-force coefficient C_R = 2 (m g / S) / (ρ_ref V0²) that
/// [`crate::model::aero`] is valid for: ram-air canopies fly at 0.6–1.2 (the presets 0.69–0.94);
/// outside the range the airspeed, mass and area describe no gliding canopy (V0 = 0.5 m/s with
/// Parafoil 1's loading needs C_R = 320, and the truth model then spins out).
pub const CANOPY_RESULTANT_RANGE: (f64, f64) = (0.3, 2.0);

/// Least straight-glide airspeed in the densest accepted air (ISA −500 m), m/s: the truth model's
/// fixed 0.1 s RK4 step resolves the phugoid (period ≈ 2π V / (g √2), 1.4 s at 3 m/s) with at
/// least a dozen steps per period.
pub const MIN_SEA_LEVEL_AIRSPEED: f64 = 3.0;

/// The canopy as users and JSON describe it (degrees, per-second fractions).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(deny_unknown_fields)]
pub struct CanopySpec {
    /// Display name.
    #[serde(default)]
    pub name: String,
    /// Straight equilibrium-glide lift-to-drag ratio L/D = −1/tan γ_G (eq. 17).
    pub glide_ratio: f64,
    /// Straight equilibrium-glide airspeed V0, m/s, at `reference_altitude_m` (eq. 20).
    pub airspeed_ms: f64,
    /// ISA altitude (m MSL) whose density V0 refers to. Default 0 (sea level).
    #[serde(default)]
    pub reference_altitude_m: f64,
    /// Maximum turn rate ψ̇max, degrees per second.
    pub max_turn_rate_deg_s: f64,
    /// Maximum bank-angle rate σ̇max, degrees per second.
    pub max_bank_rate_deg_s: f64,
    /// Maximum longitudinal-control rate ε̇max, brake fraction per second (0.2 = 20 %/s).
    pub max_brake_rate_per_s: f64,
    /// Bank response time constant τ_σ, seconds (eq. 7).
    pub bank_time_constant_s: f64,
    /// Longitudinal response time constant τ_ε, seconds (eq. 8).
    pub brake_time_constant_s: f64,
    /// Fraction of ψ̇max the planner may use (Sec. VI: 0.8).
    #[serde(default = "default_planning_fraction")]
    pub planning_turn_fraction: f64,
    /// Canopy area S, m² (truth simulation, eqs. 9–10).
    pub area_m2: f64,
    /// Suspended mass (payload + canopy), kg.
    pub mass_kg: f64,
    /// Symmetric brake fraction at trim (ε = 0). Default 0.7.
    #[serde(default = "default_trim_brake")]
    pub trim_brake: f64,
    /// Least symmetric brake the longitudinal controller may command. Default 0.5.
    #[serde(default = "default_min_brake")]
    pub min_brake: f64,
    /// Most symmetric brake the longitudinal controller may command. Default 0.9.
    #[serde(default = "default_max_brake")]
    pub max_brake: f64,
    /// How C_L and C_D change with brake in the truth model (a reading of Sec. VI; see
    /// [`BrakeModel`]). Default `rising-ld`.
    #[serde(default)]
    pub brake_model: BrakeModel,
}

fn default_planning_fraction() -> f64 {
    0.8
}
fn default_trim_brake() -> f64 {
    0.7
}
fn default_min_brake() -> f64 {
    0.5
}
fn default_max_brake() -> f64 {
    0.9
}

/// A validated canopy in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Canopy {
    /// Display name.
    pub name: String,
    /// Straight-glide L/D.
    pub glide_ratio: f64,
    /// V0, m/s, at `reference_density`.
    pub airspeed: f64,
    /// Density V0 refers to, kg/m³.
    pub reference_density: f64,
    /// ψ̇max, rad/s.
    pub max_turn_rate: f64,
    /// σ̇max, rad/s.
    pub max_bank_rate: f64,
    /// ε̇max, brake fraction per second.
    pub max_brake_rate: f64,
    /// τ_σ, s.
    pub bank_time_constant: f64,
    /// τ_ε, s.
    pub brake_time_constant: f64,
    /// Fraction of ψ̇max used for planning.
    pub planning_turn_fraction: f64,
    /// S, m².
    pub area: f64,
    /// m, kg.
    pub mass: f64,
    /// Brake fraction at ε = 0.
    pub trim_brake: f64,
    /// Brake range for longitudinal control.
    pub min_brake: f64,
    /// Brake range for longitudinal control.
    pub max_brake: f64,
    /// C_L, C_D against brake (truth model and the guidance's nominal brake curve).
    pub brake_model: BrakeModel,
}

impl CanopySpec {
    /// Validates every field (finite, physical ranges) and converts to SI.
    pub fn build(&self) -> Result<Canopy> {
        let f = |n: &str| format!("canopy.{n}");
        check_range(&f("glide_ratio"), self.glide_ratio, 0.3, 20.0)?;
        check_range(&f("airspeed_ms"), self.airspeed_ms, 0.5, 100.0)?;
        check_range(
            &f("reference_altitude_m"),
            self.reference_altitude_m,
            -500.0,
            20_000.0,
        )?;
        check_range(
            &f("max_turn_rate_deg_s"),
            self.max_turn_rate_deg_s,
            0.5,
            180.0,
        )?;
        check_positive(&f("max_bank_rate_deg_s"), self.max_bank_rate_deg_s, 360.0)?;
        check_positive(&f("max_brake_rate_per_s"), self.max_brake_rate_per_s, 10.0)?;
        check_range(
            &f("bank_time_constant_s"),
            self.bank_time_constant_s,
            0.01,
            60.0,
        )?;
        check_range(
            &f("brake_time_constant_s"),
            self.brake_time_constant_s,
            0.01,
            60.0,
        )?;
        check_range(
            &f("planning_turn_fraction"),
            self.planning_turn_fraction,
            0.1,
            1.0,
        )?;
        check_range(&f("area_m2"), self.area_m2, 0.05, 5_000.0)?;
        check_range(&f("mass_kg"), self.mass_kg, 0.05, 100_000.0)?;
        check_range(&f("trim_brake"), self.trim_brake, 0.0, 1.0)?;
        check_range(&f("min_brake"), self.min_brake, 0.0, 1.0)?;
        check_range(&f("max_brake"), self.max_brake, 0.0, 1.0)?;
        if !(self.min_brake <= self.trim_brake && self.trim_brake <= self.max_brake) {
            return Err(invalid(
                &f("trim_brake"),
                format!(
                    "must lie between min_brake {} and max_brake {}, got {}",
                    self.min_brake, self.max_brake, self.trim_brake
                ),
            ));
        }
        let canopy = Canopy {
            name: self.name.clone(),
            glide_ratio: self.glide_ratio,
            airspeed: self.airspeed_ms,
            reference_density: isa_density(self.reference_altitude_m),
            max_turn_rate: deg_to_rad(self.max_turn_rate_deg_s),
            max_bank_rate: deg_to_rad(self.max_bank_rate_deg_s),
            max_brake_rate: self.max_brake_rate_per_s,
            bank_time_constant: self.bank_time_constant_s,
            brake_time_constant: self.brake_time_constant_s,
            planning_turn_fraction: self.planning_turn_fraction,
            area: self.area_m2,
            mass: self.mass_kg,
            trim_brake: self.trim_brake,
            min_brake: self.min_brake,
            max_brake: self.max_brake,
            brake_model: self.brake_model,
        };
        // The truth model's validity (see `CANOPY_RESULTANT_RANGE`, `MIN_SEA_LEVEL_AIRSPEED`).
        let loading = canopy.mass * GRAVITY / canopy.area;
        let resultant =
            2.0 * loading / (canopy.reference_density * canopy.airspeed * canopy.airspeed);
        let (lo, hi) = CANOPY_RESULTANT_RANGE;
        if !(lo..=hi).contains(&resultant) {
            // V0 = sqrt(2 (m g / S) / (ρ_ref C_R)).
            let v = |cr: f64| libm::sqrt(2.0 * loading / (canopy.reference_density * cr));
            return Err(invalid(
                &f("airspeed_ms"),
                format!(
                    "{} m/s with {} kg on {} m² needs a force coefficient C_R = {resultant:.3}; \
                     the aerodynamic model holds for {lo} ≤ C_R ≤ {hi}, i.e. V0 between {:.2} \
                     and {:.2} m/s for this wing loading",
                    self.airspeed_ms,
                    self.mass_kg,
                    self.area_m2,
                    v(hi),
                    v(lo)
                ),
            ));
        }
        let slowest = canopy.straight_airspeed(isa_density(-500.0));
        if slowest < MIN_SEA_LEVEL_AIRSPEED {
            return Err(invalid(
                &f("airspeed_ms"),
                format!(
                    "{} m/s at {} m flies {slowest:.2} m/s in the densest accepted air (ISA −500 m); \
                     the simulation holds from {MIN_SEA_LEVEL_AIRSPEED} m/s",
                    self.airspeed_ms, self.reference_altitude_m
                ),
            ));
        }
        // The planning turn rate must be reachable below 85° of bank at the reference density.
        let perf = canopy.performance(canopy.reference_density);
        if !(perf.max_bank.is_finite() && perf.max_bank < deg_to_rad(85.0)) {
            return Err(invalid(
                &f("max_turn_rate_deg_s"),
                format!(
                    "{} °/s needs more than 85° of bank at {} m/s",
                    self.max_turn_rate_deg_s, self.airspeed_ms
                ),
            ));
        }
        Ok(canopy)
    }
}

impl Canopy {
    /// The edge form of this canopy.
    pub fn spec(&self) -> CanopySpec {
        CanopySpec {
            name: self.name.clone(),
            glide_ratio: self.glide_ratio,
            airspeed_ms: self.airspeed,
            reference_altitude_m: crate::model::atmosphere::isa_altitude_for_density(
                self.reference_density,
            ),
            max_turn_rate_deg_s: rad_to_deg(self.max_turn_rate),
            max_bank_rate_deg_s: rad_to_deg(self.max_bank_rate),
            max_brake_rate_per_s: self.max_brake_rate,
            bank_time_constant_s: self.bank_time_constant,
            brake_time_constant_s: self.brake_time_constant,
            planning_turn_fraction: self.planning_turn_fraction,
            area_m2: self.area,
            mass_kg: self.mass,
            trim_brake: self.trim_brake,
            min_brake: self.min_brake,
            max_brake: self.max_brake,
            brake_model: self.brake_model,
        }
    }

    /// k_G = −tan γ_G = D/L: altitude lost per metre flown straight (eq. 17).
    #[inline]
    pub fn glide_slope(&self) -> f64 {
        1.0 / self.glide_ratio
    }

    /// γ_G, radians (negative).
    #[inline]
    pub fn glide_angle(&self) -> f64 {
        -libm::atan(self.glide_slope())
    }

    /// Straight-glide airspeed V_G at density `rho` (eq. 20: constant dynamic pressure).
    #[inline]
    pub fn straight_airspeed(&self, rho: f64) -> f64 {
        self.airspeed * libm::sqrt(self.reference_density / rho)
    }

    /// Straight-glide sink rate V_G |sin γ_G| at density `rho`, m/s.
    #[inline]
    pub fn straight_sink_rate(&self, rho: f64) -> f64 {
        let k = self.glide_slope();
        self.straight_airspeed(rho) * k / libm::sqrt(1.0 + k * k)
    }

    /// Planning performance at density `rho` with the full ψ̇max (`fraction` = 1) or the planning
    /// fraction ([`Canopy::performance`]).
    pub fn performance_with_fraction(&self, rho: f64, fraction: f64) -> Performance {
        let k = self.glide_slope();
        let v_g = self.straight_airspeed(rho);
        let mut perf = Performance {
            glide_slope: k,
            straight_airspeed: v_g,
            cos_glide_angle: 1.0 / libm::sqrt(1.0 + k * k),
            max_bank: 0.0,
            min_radius: f64::INFINITY,
            max_turn_rate: self.max_turn_rate * fraction,
        };
        perf.max_bank = perf.bank_for_turn_rate(perf.max_turn_rate);
        perf.min_radius = perf.radius(perf.max_bank);
        perf
    }

    /// Planning performance at density `rho`, limited to `planning_turn_fraction` of ψ̇max (Sec. VI).
    pub fn performance(&self, rho: f64) -> Performance {
        self.performance_with_fraction(rho, self.planning_turn_fraction)
    }

    /// Minimum horizontal turn radius at full ψ̇max and the reference density (eq. 77 with V and γ
    /// from eqs. 18 and 22 at the bank that gives ψ̇max through eq. 19).
    pub fn min_turn_radius(&self) -> f64 {
        self.performance_with_fraction(self.reference_density, 1.0)
            .min_radius
    }
}

/// The reduced-order planning model at one density (eqs. 17–22, 77): everything the planners need,
/// as plain numbers, copied by value into per-step code.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Performance {
    /// k_G = D/L = −tan γ_G.
    pub glide_slope: f64,
    /// V_G, m/s (eq. 20).
    pub straight_airspeed: f64,
    /// cos γ_G.
    pub cos_glide_angle: f64,
    /// Largest bank σ the planner may use, radians.
    pub max_bank: f64,
    /// Horizontal turn radius at `max_bank`, m.
    pub min_radius: f64,
    /// Turn rate at `max_bank`, rad/s.
    pub max_turn_rate: f64,
}

impl Performance {
    /// k_T(σ) = −tan γ(σ) = k_G / cos σ (eq. 18): altitude lost per metre flown in a turn.
    #[inline]
    pub fn turn_slope(&self, bank: f64) -> f64 {
        self.glide_slope / libm::cos(bank)
    }

    /// γ(σ), radians (negative), eq. 18.
    #[inline]
    pub fn glide_angle(&self, bank: f64) -> f64 {
        -libm::atan(self.turn_slope(bank))
    }

    /// cos² γ(σ) = cos²σ / (cos²σ + k_G²).
    #[inline]
    fn cos2_gamma(&self, bank: f64) -> f64 {
        let c = libm::cos(bank);
        let c2 = c * c;
        c2 / (c2 + self.glide_slope * self.glide_slope)
    }

    /// Airspeed in a steady turn at bank σ (eq. 22).
    #[inline]
    pub fn airspeed(&self, bank: f64) -> f64 {
        let cos_gamma = libm::sqrt(self.cos2_gamma(bank));
        self.straight_airspeed * libm::sqrt(cos_gamma / (self.cos_glide_angle * libm::cos(bank)))
    }

    /// Turn rate ψ̇ = g tan σ / V (eq. 19), rad/s.
    #[inline]
    pub fn turn_rate(&self, bank: f64) -> f64 {
        GRAVITY * libm::tan(bank) / self.airspeed(bank)
    }

    /// Horizontal turn radius r = V² cos γ / (g tan σ) (eq. 77), m. Infinite at σ = 0.
    #[inline]
    pub fn radius(&self, bank: f64) -> f64 {
        // With eq. 22, V² cos γ / tan σ = V_G² cos²γ / (cos γ_G sin σ).
        let s = libm::sin(bank);
        if s <= 0.0 {
            return f64::INFINITY;
        }
        self.straight_airspeed * self.straight_airspeed * self.cos2_gamma(bank)
            / (self.cos_glide_angle * GRAVITY * s)
    }

    /// Horizontal curvature 1/r at bank σ (signed with σ), 1/m.
    #[inline]
    pub fn curvature(&self, bank: f64) -> f64 {
        let s = libm::sin(bank);
        s * self.cos_glide_angle * GRAVITY
            / (self.straight_airspeed * self.straight_airspeed * self.cos2_gamma(bank))
    }

    /// Bank σ that gives horizontal curvature `kappa` (signed: positive = right turn), inverse of
    /// [`Performance::curvature`]; saturates at ±89°.
    pub fn bank_for_curvature(&self, kappa: f64) -> f64 {
        if kappa == 0.0 || !kappa.is_finite() {
            return 0.0;
        }
        let target = libm::fabs(kappa);
        let limit = deg_to_rad(89.0);
        if self.curvature(limit) <= target {
            return limit.copysign(kappa);
        }
        // curvature(σ) is increasing on (0, π/2): safeguarded Newton on σ.
        let (mut lo, mut hi) = (0.0, limit);
        let mut s =
            libm::asin((target / self.curvature(core::f64::consts::FRAC_PI_2 * 0.999)).min(1.0));
        s = s.clamp(1e-9, limit);
        for _ in 0..60 {
            let f = self.curvature(s) - target;
            if f > 0.0 {
                hi = s;
            } else {
                lo = s;
            }
            let h = 1e-7;
            let df = (self.curvature(s + h) - self.curvature(s - h)) / (2.0 * h);
            let mut next = if df > 0.0 {
                s - f / df
            } else {
                0.5 * (lo + hi)
            };
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            if libm::fabs(next - s) < 1e-14 {
                s = next;
                break;
            }
            s = next;
        }
        s.copysign(kappa)
    }

    /// k(κ): altitude lost per metre of horizontal path at curvature κ (eq. 18 through σ(κ)).
    #[inline]
    pub fn slope_for_curvature(&self, kappa: f64) -> f64 {
        self.turn_slope(self.bank_for_curvature(kappa))
    }

    /// Bank σ that gives turn rate ψ̇ (eq. 19 with eq. 22), radians; saturates at 89°.
    pub fn bank_for_turn_rate(&self, turn_rate: f64) -> f64 {
        let limit = deg_to_rad(89.0);
        if turn_rate <= 0.0 {
            return 0.0;
        }
        if self.turn_rate(limit) <= turn_rate {
            return limit;
        }
        let (mut lo, mut hi) = (0.0f64, limit);
        // turn_rate(σ) is increasing; bisection is plenty (called once per performance).
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.turn_rate(mid) < turn_rate {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-15 {
                break;
            }
        }
        0.5 * (lo + hi)
    }

    /// τ (altitude) lost per radian of turn at bank σ: r(σ) k_T(σ).
    #[inline]
    pub fn tau_per_radian(&self, bank: f64) -> f64 {
        self.radius(bank) * self.turn_slope(bank)
    }

    /// τ_360 at the planning limit: altitude to complete one full turn (Sec. III.C).
    #[inline]
    pub fn tau_360(&self) -> f64 {
        crate::frames::TWO_PI * self.tau_per_radian(self.max_bank)
    }

    /// Maximum horizontal curvature the planner may use, 1/m.
    #[inline]
    pub fn max_curvature(&self) -> f64 {
        1.0 / self.min_radius
    }
}

/// Named canopy presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(rename_all = "kebab-case")]
pub enum Preset {
    /// The paper's Parafoil 1.
    #[serde(rename = "parafoil-1")]
    Parafoil1,
    /// The paper's Parafoil 2.
    #[serde(rename = "parafoil-2")]
    Parafoil2,
    /// Snowflake-class micro parafoil.
    Snowflake,
    /// X-38-class large parafoil.
    #[serde(rename = "x-38")]
    X38,
}

impl Preset {
    /// All presets, in display order.
    pub const ALL: [Preset; 4] = [
        Preset::Parafoil1,
        Preset::Parafoil2,
        Preset::Snowflake,
        Preset::X38,
    ];

    /// Kebab-case identifier used in JSON and on the command line.
    pub fn id(self) -> &'static str {
        match self {
            Preset::Parafoil1 => "parafoil-1",
            Preset::Parafoil2 => "parafoil-2",
            Preset::Snowflake => "snowflake",
            Preset::X38 => "x-38",
        }
    }

    /// Looks up a preset by its identifier.
    pub fn from_id(id: &str) -> Result<Preset> {
        Preset::ALL
            .into_iter()
            .find(|p| p.id() == id)
            .ok_or_else(|| {
                invalid(
                    "canopy.preset",
                    format!(
                        "unknown preset {id:?}; known: parafoil-1, parafoil-2, snowflake, x-38"
                    ),
                )
            })
    }

    /// The preset's parameters.
    pub fn spec(self) -> CanopySpec {
        // γ_G = −25.2° for both of the paper's canopies: L/D = 1/tan 25.2°.
        let paper_ld = 1.0 / libm::tan(deg_to_rad(25.2));
        match self {
            // Paper Table 2 and Sec. VI: 25 m² at 5 kg/m², V0 9.27 m/s, ψ̇max 30°/s.
            Preset::Parafoil1 => CanopySpec {
                name: "Parafoil 1 (paper, Table 2)".into(),
                glide_ratio: paper_ld,
                airspeed_ms: 9.27,
                reference_altitude_m: 0.0,
                max_turn_rate_deg_s: 30.0,
                max_bank_rate_deg_s: 30.0,
                max_brake_rate_per_s: 0.20,
                bank_time_constant_s: 1.0,
                brake_time_constant_s: 0.8,
                planning_turn_fraction: 0.8,
                area_m2: 25.0,
                mass_kg: 125.0,
                trim_brake: 0.7,
                min_brake: 0.5,
                max_brake: 0.9,
                brake_model: BrakeModel::RisingLd,
            },
            // Paper Table 2 and Sec. VI: 560 m² at 20 kg/m², V0 18.5 m/s, ψ̇max 10°/s.
            Preset::Parafoil2 => CanopySpec {
                name: "Parafoil 2 (paper, Table 2)".into(),
                glide_ratio: paper_ld,
                airspeed_ms: 18.5,
                reference_altitude_m: 0.0,
                max_turn_rate_deg_s: 10.0,
                max_bank_rate_deg_s: 5.0,
                max_brake_rate_per_s: 0.10,
                bank_time_constant_s: 2.0,
                brake_time_constant_s: 2.0,
                planning_turn_fraction: 0.8,
                area_m2: 560.0,
                mass_kg: 11_200.0,
                trim_brake: 0.7,
                min_brake: 0.5,
                max_brake: 0.9,
                brake_model: BrakeModel::RisingLd,
            },
            // Snowflake (NPS micro-parafoil, ≈2 kg): published sink 3.66 m/s and forward speed
            // 7.2 m/s (L/D ≈ 1.97, airspeed 8.08 m/s), minimum turn radius ≈ 15.2 m, which at
            // 8 m/s is ≈ 28°/s. Area chosen so that trim C_R ≈ 0.93, as for the paper's canopies;
            // control limits assumed like Parafoil 1's (servo-driven lines).
            Preset::Snowflake => CanopySpec {
                name: "Snowflake-class micro parafoil".into(),
                glide_ratio: 7.2 / 3.66,
                airspeed_ms: libm::hypot(7.2, 3.66),
                reference_altitude_m: 0.0,
                max_turn_rate_deg_s: 28.0,
                max_bank_rate_deg_s: 40.0,
                max_brake_rate_per_s: 0.25,
                bank_time_constant_s: 0.6,
                brake_time_constant_s: 0.6,
                planning_turn_fraction: 0.8,
                area_m2: 0.52,
                mass_kg: 2.0,
                trim_brake: 0.7,
                min_brake: 0.5,
                max_brake: 0.9,
                brake_model: BrakeModel::RisingLd,
            },
            // X-38 parafoil (7,500 ft² ≈ 697 m², ≈10 t): flight data sink 5.73 m/s, horizontal
            // 17.37 m/s, L/D 3.0 (Cerimele et al.). Turn rate and control limits assumed like
            // Parafoil 2 (large, slow winches): 8°/s.
            Preset::X38 => CanopySpec {
                name: "X-38-class large parafoil".into(),
                glide_ratio: 17.37 / 5.73,
                airspeed_ms: libm::hypot(17.37, 5.73),
                reference_altitude_m: 0.0,
                max_turn_rate_deg_s: 8.0,
                max_bank_rate_deg_s: 5.0,
                max_brake_rate_per_s: 0.10,
                bank_time_constant_s: 2.0,
                brake_time_constant_s: 2.0,
                planning_turn_fraction: 0.8,
                area_m2: 697.0,
                mass_kg: 10_000.0,
                trim_brake: 0.7,
                min_brake: 0.5,
                max_brake: 0.9,
                brake_model: BrakeModel::RisingLd,
            },
        }
    }

    /// The preset, validated.
    pub fn canopy(self) -> Canopy {
        // Presets are constants checked by the tests below; a failure here is a programming error.
        self.spec().build().expect("canopy presets are valid")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_glide_angle_and_airspeed() {
        for p in [Preset::Parafoil1, Preset::Parafoil2] {
            let c = p.canopy();
            assert!((rad_to_deg(c.glide_angle()) + 25.2).abs() < 1e-9);
            let perf = c.performance(c.reference_density);
            assert_eq!(perf.straight_airspeed, c.airspeed);
        }
        assert_eq!(Preset::Parafoil1.canopy().airspeed, 9.27);
        assert_eq!(Preset::Parafoil2.canopy().airspeed, 18.5);
    }

    /// The paper quotes 15.7 m (P1) and 98.1 m (P2). Our figure is eq. 77 with V and γ from
    /// eqs. 18 and 22 at the bank that gives the *full* ψ̇max through eq. 19, at sea-level density:
    /// 16.4 m (+4.5 %) and 97.0 m (−1.1 %). No closed form we tried reproduces both quoted figures
    /// exactly (V0/ψ̇max gives 17.7/106; V0 cos γ_G/ψ̇max 16.0/95.9); the paper likely measured them
    /// in its truth simulation with its brake-dependent aerodynamics.
    #[test]
    fn minimum_turn_radius_within_five_percent_of_paper() {
        let r1 = Preset::Parafoil1.canopy().min_turn_radius();
        let r2 = Preset::Parafoil2.canopy().min_turn_radius();
        assert!((r1 / 15.7 - 1.0).abs() < 0.05, "P1 radius {r1}");
        assert!((r2 / 98.1 - 1.0).abs() < 0.05, "P2 radius {r2}");
    }

    #[test]
    fn planning_limits_use_eighty_percent() {
        let c = Preset::Parafoil1.canopy();
        let perf = c.performance(c.reference_density);
        assert!((perf.turn_rate(perf.max_bank) - 0.8 * c.max_turn_rate).abs() < 1e-9);
        assert!(perf.min_radius > c.min_turn_radius());
    }

    #[test]
    fn turning_steepens_the_glide_eq18() {
        let c = Preset::Parafoil1.canopy();
        let perf = c.performance(c.reference_density);
        let s = deg_to_rad(20.0);
        assert!((perf.turn_slope(s) - perf.glide_slope / libm::cos(s)).abs() < 1e-15);
        assert!(perf.airspeed(s) > perf.straight_airspeed);
        assert!((perf.radius(s) * perf.curvature(s) - 1.0).abs() < 1e-12);
        // r = V² cos γ / (g tan σ), eq. 77 directly.
        let v = perf.airspeed(s);
        let r = v * v * libm::cos(perf.glide_angle(s)) / (GRAVITY * libm::tan(s));
        assert!((perf.radius(s) / r - 1.0).abs() < 1e-12);
    }

    #[test]
    fn bank_for_curvature_inverts() {
        let c = Preset::Parafoil2.canopy();
        let perf = c.performance(1.0);
        for deg in [0.5, 5.0, 15.0, 30.0, 60.0] {
            let s = deg_to_rad(deg);
            let k = perf.curvature(s);
            assert!((perf.bank_for_curvature(k) - s).abs() < 1e-10, "{deg}");
            assert!((perf.bank_for_curvature(-k) + s).abs() < 1e-10, "{deg}");
        }
        assert_eq!(perf.bank_for_curvature(0.0), 0.0);
    }

    #[test]
    fn validation_names_the_field() {
        let mut s = Preset::Parafoil1.spec();
        s.glide_ratio = f64::NAN;
        assert!(s
            .build()
            .unwrap_err()
            .to_string()
            .contains("canopy.glide_ratio"));
        let mut s = Preset::Parafoil1.spec();
        s.mass_kg = -1.0;
        assert!(s
            .build()
            .unwrap_err()
            .to_string()
            .contains("canopy.mass_kg"));
        let mut s = Preset::Parafoil1.spec();
        s.trim_brake = 0.95;
        assert!(s
            .build()
            .unwrap_err()
            .to_string()
            .contains("canopy.trim_brake"));
        assert!(Preset::from_id("nope").is_err());
    }

    #[test]
    fn all_presets_valid_and_roundtrip() {
        for p in Preset::ALL {
            let c = p.spec().build().unwrap();
            let back = c.spec().build().unwrap();
            assert!((back.reference_density - c.reference_density).abs() < 1e-9);
            assert_eq!(Preset::from_id(p.id()).unwrap(), p);
        }
    }
}
