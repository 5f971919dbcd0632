//! Canopy performance for planning (paper Sec. II.B.1, eqs. 17–22 and 77).
//!
//! A canopy is described by the paper's three planning parameters — straight-glide L/D (γ_G),
//! glide airspeed V0 at a reference density, maximum turn rate ψ̇max — plus the control limits of
//! Table 2 and, for the truth simulation, the canopy area and suspended mass.
//!
//! [`Canopy`] holds SI values (radians, rad/s). Its edge form (degrees, JSON), its validation and
//! the named presets are input, in the scenario layer: `scenario::canopy::{CanopySpec, Preset}`.

use crate::frames::{deg_to_rad, GRAVITY};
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

impl Canopy {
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
    pub(crate) fn straight_airspeed(&self, rho: f64) -> f64 {
        self.airspeed * libm::sqrt(self.reference_density / rho)
    }

    /// Straight-glide sink rate V_G |sin γ_G| at density `rho`, m/s.
    #[inline]
    pub(crate) fn straight_sink_rate(&self, rho: f64) -> f64 {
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
    /// This performance for a canopy whose straight glide is `airspeed_factor` × as fast over
    /// the air mass (horizontally) and sinks `sink_factor` × as fast (both > 0; otherwise
    /// unchanged): k_G by sink / horizontal (eq. 17), V_G so that V_G cos γ_G is the scaled
    /// horizontal speed (then V_G sin γ_G is the scaled sink rate), and the bank and radius of
    /// the same turn-rate limit again (eqs. 19, 77).
    pub fn scaled(&self, airspeed_factor: f64, sink_factor: f64) -> Performance {
        let mut p = *self;
        let usable = |f: f64| f > 0.0 && f.is_finite();
        if !(usable(airspeed_factor) && usable(sink_factor)) {
            return p;
        }
        p.glide_slope *= sink_factor / airspeed_factor;
        p.cos_glide_angle = 1.0 / libm::sqrt(1.0 + p.glide_slope * p.glide_slope);
        p.straight_airspeed *= airspeed_factor * self.cos_glide_angle / p.cos_glide_angle;
        p.max_bank = p.bank_for_turn_rate(p.max_turn_rate);
        p.min_radius = p.radius(p.max_bank);
        p
    }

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

    /// The straight glide's sink rate V_G cos γ_G k_G, m/s.
    #[inline]
    pub fn straight_sink_rate(&self) -> f64 {
        self.straight_airspeed * self.cos_glide_angle * self.glide_slope
    }

    /// The sink rate at bank `bank`, V(σ) |sin γ(σ)| (eqs. 18–20), m/s.
    #[inline]
    pub fn sink_rate(&self, bank: f64) -> f64 {
        self.airspeed(bank) * libm::fabs(libm::sin(self.glide_angle(bank)))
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
    pub(crate) fn turn_rate(&self, bank: f64) -> f64 {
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
    pub(crate) fn bank_for_curvature(&self, kappa: f64) -> f64 {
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
            let (f, df) = self.curvature_residual(s, target);
            if f > 0.0 {
                hi = s;
            } else {
                lo = s;
            }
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

    /// [`Performance::bank_for_curvature`] by plain Newton from `guess`, the bank of a nearby
    /// curvature (the previous sample of a reference): two or three iterations instead of the
    /// safeguarded iteration's six or more from its generic start. Falls back to the safeguarded
    /// inverse when Newton leaves (0°, 89°) or does not settle in a few steps.
    pub(crate) fn bank_for_curvature_from(&self, kappa: f64, guess: f64) -> f64 {
        let limit = deg_to_rad(89.0);
        let mut s = libm::fabs(guess);
        if kappa == 0.0 || !kappa.is_finite() || !(s > 0.0 && s < limit) || guess * kappa < 0.0 {
            return self.bank_for_curvature(kappa);
        }
        let target = libm::fabs(kappa);
        for _ in 0..6 {
            let (f, df) = self.curvature_residual(s, target);
            let next = s - f / df;
            if !(next > 0.0 && next < limit) {
                break;
            }
            if libm::fabs(next - s) < 1e-14 {
                return next.copysign(kappa);
            }
            s = next;
        }
        self.bank_for_curvature(kappa)
    }

    /// The bank that gives curvature `kappa` (signed), by two Newton steps from `guess` (the
    /// reference's own bank at the planning density, a few per cent off): the guidance's bank
    /// feed-forward every cycle, where the exact inverse [`Performance::bank_for_curvature`]
    /// would cost a safeguarded iteration. Takes the exact inverse when the guess is unusable or
    /// Newton leaves (−π/2, π/2), where eqs. 19–22 have no airspeed (a curvature planned at a
    /// denser level, flown in thin air).
    pub(crate) fn bank_near(&self, kappa: f64, guess: f64) -> f64 {
        if kappa == 0.0 || !kappa.is_finite() {
            return 0.0;
        }
        let limit = 0.5 * self.max_bank + 0.5 * core::f64::consts::FRAC_PI_2;
        if !guess.is_finite() || guess.abs() >= limit || guess * kappa <= 0.0 {
            return self.bank_for_curvature(kappa);
        }
        let mut sigma = guess;
        for _ in 0..2 {
            let (f, df) = self.curvature_residual(sigma, kappa);
            sigma -= f / df;
        }
        if sigma.is_nan() || sigma.abs() >= limit {
            return self.bank_for_curvature(kappa);
        }
        sigma
    }

    /// κ(σ) − `target` and dκ/dσ at bank `s` (either sign), with κ(σ) = A sin σ (cos²σ + k²) /
    /// cos²σ and A = g cos γ_G / V_G² ([`Performance::curvature`], eq. 77 with eq. 22): one sincos.
    #[inline]
    fn curvature_residual(&self, s: f64, target: f64) -> (f64, f64) {
        let a = self.cos_glide_angle * GRAVITY / (self.straight_airspeed * self.straight_airspeed);
        let k2 = self.glide_slope * self.glide_slope;
        let (sn, cs) = libm::sincos(s);
        let c2 = cs * cs;
        (
            a * sn * (c2 + k2) / c2 - target,
            a * (cs + k2 * (c2 + 2.0 * sn * sn) / (c2 * cs)),
        )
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
    pub(crate) fn tau_per_radian(&self, bank: f64) -> f64 {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::rad_to_deg;
    use crate::scenario::canopy::{CanopySpec, Preset};

    #[test]
    fn scaled_performance_flies_the_dispersed_canopy() {
        let c = Preset::Parafoil1.canopy();
        let nominal = c.performance(1.1);
        assert_eq!(nominal.scaled(1.0, 1.0), nominal);
        // A heavy canopy: 5 % faster and 5 % quicker to sink, the same glide; at the same turn
        // rate limit it needs more bank, and its radius r = V cos γ / ψ̇ grows by a little more
        // than 5 % (at the steeper bank the turn's airspeed grows more, eq. 22).
        let heavy = nominal.scaled(1.05, 1.05);
        assert!((heavy.straight_airspeed / nominal.straight_airspeed - 1.05).abs() < 1e-12);
        assert!((heavy.glide_slope - nominal.glide_slope).abs() < 1e-15);
        let b = heavy.max_bank;
        assert!((heavy.turn_rate(b) - nominal.max_turn_rate).abs() < 1e-9);
        assert!(b > nominal.max_bank);
        let kinematic = heavy.airspeed(b) * libm::cos(heavy.glide_angle(b)) / heavy.turn_rate(b);
        assert!((heavy.min_radius / kinematic - 1.0).abs() < 1e-9);
        let grown = heavy.min_radius / nominal.min_radius;
        assert!(grown > 1.05 && grown < 1.06, "{grown}");
        // A draggy canopy: the same horizontal speed, 6 % quicker to sink: a glide slope 6 %
        // steeper, and the straight glide's horizontal speed and sink rate scaled exactly.
        let draggy = nominal.scaled(1.0, 1.06);
        assert!((draggy.glide_slope / nominal.glide_slope - 1.06).abs() < 1e-12);
        let k = draggy.glide_slope;
        assert!((draggy.cos_glide_angle - 1.0 / libm::sqrt(1.0 + k * k)).abs() < 1e-15);
        let speeds = |p: &Performance| {
            let gamma = p.glide_angle(0.0);
            (
                p.airspeed(0.0) * libm::cos(gamma),
                -p.airspeed(0.0) * libm::sin(gamma),
            )
        };
        let ((h0, v0), (h1, v1)) = (speeds(&nominal), speeds(&draggy));
        assert!((h1 / h0 - 1.0).abs() < 1e-12 && (v1 / v0 - 1.06).abs() < 1e-12);
        let ((h2, v2), _) = (speeds(&nominal.scaled(0.97, 1.04)), ());
        assert!((h2 / h0 - 0.97).abs() < 1e-12 && (v2 / v0 - 1.04).abs() < 1e-12);
        // Nonsense factors leave it alone.
        for (a, q) in [
            (0.0, 1.0),
            (1.0, -1.0),
            (f64::NAN, 1.0),
            (1.0, f64::INFINITY),
        ] {
            assert_eq!(nominal.scaled(a, q), nominal);
        }
    }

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
    fn bank_for_curvature_from_a_nearby_bank_is_the_inverse() {
        let perf = Preset::Parafoil1.canopy().performance(1.1);
        for deg in [0.5, 5.0, 15.0, 30.0, 60.0, 88.0] {
            let kappa = perf.curvature(deg_to_rad(deg));
            let exact = perf.bank_for_curvature(kappa);
            // From a guess a few degrees off, from the exact bank and from the other side.
            for guess in [deg - 3.0, deg, deg + 0.7].map(deg_to_rad) {
                let near = perf.bank_for_curvature_from(kappa, guess);
                assert!(
                    (near - exact).abs() < 1e-12,
                    "{deg}° from {guess}: {near} vs {exact}"
                );
                let near = perf.bank_for_curvature_from(-kappa, -guess);
                assert!((near + exact).abs() < 1e-12, "{deg}°, left");
            }
        }
        // A useless guess (wrong side, zero, beyond the limit, NaN) falls back to the inverse.
        let kappa = perf.curvature(deg_to_rad(20.0));
        for guess in [-0.3, 0.0, 2.0, f64::NAN] {
            assert_eq!(
                perf.bank_for_curvature_from(kappa, guess),
                perf.bank_for_curvature(kappa)
            );
        }
        assert_eq!(perf.bank_for_curvature_from(0.0, 0.2), 0.0);
        assert_eq!(perf.bank_for_curvature_from(f64::INFINITY, 0.2), 0.0);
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
            let back = CanopySpec::of(&c).build().unwrap();
            assert!((back.reference_density - c.reference_density).abs() < 1e-9);
            assert_eq!(Preset::from_id(p.id()).unwrap(), p);
        }
    }
}
