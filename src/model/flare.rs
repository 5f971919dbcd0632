//! The landing flare: full brake pulled from the straight trim glide a few seconds above the
//! ground (not in the paper; [`crate::guidance::variant::Additions::landing_flare`]).
//!
//! More brake gives more lift ([`crate::model::aero`]): pulled quickly, the lift exceeds the
//! weight before the glide has slowed, the flight path rounds out (γ̇ > 0 in eq. 2) and the sink
//! rate falls below even the full-brake equilibrium; held, the airspeed then decays toward the
//! full-brake glide. The prediction integrates the truth's longitudinal equations in straight
//! flight (eqs. 1, 2 and 8 with σ = 0, the brake's lag and rate limit as in
//! [`crate::sim::truth`]) from the trim glide, for the nominal canopy in calm air at one density,
//! and gives what the guidance needs: how much longer and further in the air the flare flies
//! than the trim glide over the same height (the wind's share is the time times the wind), and
//! the touchdown speeds it gives.

use glam::DVec2;

use crate::frames::GRAVITY;
use crate::model::aero::Aerodynamics;
use crate::model::canopy::Canopy;

/// Integration step of the prediction, s: half the truth's 0.1 s (the flare lasts a few seconds
/// and its touchdown is found by interpolation within a step; the table is predicted again each
/// time the performance estimate changes, so it has to be cheap: ~20 µs).
const STEP: f64 = 0.05;

/// The flare height as a multiple of the time the brake needs to reach full travel from trim
/// (its rate limit plus one time constant) times the trim sink rate: 1.3 gives Parafoil 1 about
/// 2.3 s (9 m) and Parafoil 2 about 5.2 s (43 m). Chosen on seed 3 of the experiment (README,
/// "Issue 19", `landing_flare`).
pub const FLARE_TIME_FACTOR: f64 = 1.3;

/// What the flare from a height does, against the straight trim glide over that height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlarePrediction {
    /// Height at which full brake is commanded, m.
    pub height: f64,
    /// Time from the flare's start to touchdown, s.
    pub duration: f64,
    /// Horizontal air-relative distance flown from the flare's start to touchdown, m.
    pub air_distance: f64,
    /// Time the trim glide takes over the same height, s.
    pub glide_duration: f64,
    /// Horizontal air-relative distance of the trim glide over the same height, m.
    pub glide_air_distance: f64,
    /// Horizontal airspeed at touchdown, m/s.
    pub touchdown_horizontal: f64,
    /// Sink rate at touchdown, m/s (positive down).
    pub touchdown_sink: f64,
}

impl FlarePrediction {
    /// The flare's extra horizontal air distance over the trim glide's, m.
    pub fn extra_air_distance(&self) -> f64 {
        self.air_distance - self.glide_air_distance
    }

    /// The flare's extra time in the air over the trim glide's, s (the wind carries the canopy
    /// this much longer).
    pub fn extra_duration(&self) -> f64 {
        self.duration - self.glide_duration
    }
}

/// A flare as a plan records it, for the fronts to draw (ground frame, m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannedFlare {
    /// Height where the plan ends and the flare starts, m.
    pub height: f64,
    /// What the guidance added to the plan's wind-fixed start beside eq. 30's drift: its
    /// reference, turned to the ground with the drift alone, is this far off the flown one.
    pub offset: DVec2,
    /// The flare's ground displacement from its start to touchdown: its air distance along the
    /// final heading and the wind over its duration.
    pub float: DVec2,
}

impl PlannedFlare {
    /// Where a plan that ends in this flare starts and how much height it has to lose: the
    /// wind-fixed start `start` (north, east; eq. 30) moved by [`Self::offset`], and `tau_f`
    /// less the flare height. The drop-planning margins (CARP, release windows, reach and
    /// margin maps) take η from there, as the guidance does.
    pub fn plan_from(&self, start: DVec2, tau_f: f64) -> (DVec2, f64) {
        (start + self.offset, tau_f - self.height)
    }
}

/// The flare a guidance with the landing flare plans from the release for `canopy` (nominal
/// factors: no performance estimate yet), landing along `final_heading` (radians, ground frame)
/// at the ground's density `rho`, in the wind `wind_at(h)` (toward, m/s) and nothing booked for
/// wind error: the nominal flare of its [`FlareTable`] ([`planned`]). `None` for a canopy the
/// prediction cannot fly.
pub fn release_flare(
    canopy: &Canopy,
    rho: f64,
    final_heading: f64,
    wind_at: impl Fn(f64) -> DVec2,
) -> Option<PlannedFlare> {
    let flare = FlareTable::new(canopy, (1.0, 1.0), rho)?.nominal_flare();
    Some(planned(&flare, final_heading, wind_at))
}

/// The flare of a canopy `canopy` other than the one the guidance plans with (a reach map's
/// realisation) from `height`, the guidance's flare height (its window is the nominal canopy's
/// whatever the canopy, [`FlareTable`]): the float predicted for that canopy, as the guidance's
/// performance estimate comes to predict it ([`planned`]). `None` for inputs
/// [`predict_flare`] refuses.
pub fn flare_from(
    canopy: &Canopy,
    rho: f64,
    height: f64,
    final_heading: f64,
    wind_at: impl Fn(f64) -> DVec2,
) -> Option<PlannedFlare> {
    let flare = predict_flare(canopy, (1.0, 1.0), rho, height)?;
    Some(planned(&flare, final_heading, wind_at))
}

/// `flare` as a plan books it: its height, and its air distance along `final_heading` plus the
/// wind of its layer (`wind_at` at half its height) over its extra time (the offset) and over
/// its whole time (the float).
pub fn planned(
    flare: &FlarePrediction,
    final_heading: f64,
    wind_at: impl Fn(f64) -> DVec2,
) -> PlannedFlare {
    let along = crate::frames::heading_unit(final_heading) * flare.air_distance;
    let wind = wind_at(0.5 * flare.height);
    PlannedFlare {
        height: flare.height,
        offset: along + wind * flare.extra_duration(),
        float: along + wind * flare.duration,
    }
}

/// [`PlannedFlare::plan_from`] of an optional flare (none: `start` and `tau_f` unchanged).
pub fn plan_from(flare: Option<&PlannedFlare>, start: DVec2, tau_f: f64) -> (DVec2, f64) {
    flare.map_or((start, tau_f), |f| f.plan_from(start, tau_f))
}

/// Lowest and highest flare height the timed flare may choose, as fractions of the nominal
/// [`flare_height`]: lower, the rounding-out has not yet taken the horizontal speed below the
/// trim glide's (Parafoil 1 touches down faster than trim from flares shorter than about 1.8 s);
/// higher floats further with no along-track control.
pub const FLARE_WINDOW: (f64, f64) = (0.8, 1.3);

/// Number of heights [`FlareTable`] predicts across [`FLARE_WINDOW`].
pub const FLARE_TABLE_LEN: usize = 11;

/// Flares predicted from heights evenly spaced across [`FLARE_WINDOW`] around a nominal height,
/// lowest first: the choices of a flare timed to end on the target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlareTable {
    /// The nominal flare height, m ([`flare_height`]): the plans end there.
    pub nominal: f64,
    /// The predictions, heights ascending.
    pub flares: [FlarePrediction; FLARE_TABLE_LEN],
}

impl FlareTable {
    /// The table for `canopy` with lift and drag factors `factors` ([`aero_factors`]) at density
    /// `rho` around the nominal canopy's flare height ([`flare_height`]); `None` where
    /// [`predict_flare`] is.
    pub fn new(canopy: &Canopy, factors: (f64, f64), rho: f64) -> Option<FlareTable> {
        let nominal = flare_height(canopy, rho);
        let heights: [f64; FLARE_TABLE_LEN] = core::array::from_fn(|i| {
            let u = i as f64 / (FLARE_TABLE_LEN - 1) as f64;
            (FLARE_WINDOW.0 + u * (FLARE_WINDOW.1 - FLARE_WINDOW.0)) * nominal
        });
        let mut found = [None; FLARE_TABLE_LEN];
        if !predict_flares(canopy, factors, rho, &heights, &mut found) {
            return None;
        }
        let mut flares = [found[0]?; FLARE_TABLE_LEN];
        for (f, g) in flares.iter_mut().zip(found) {
            *f = g?;
        }
        Some(FlareTable { nominal, flares })
    }

    /// The lowest height of the window, m: the flare starts here at the latest.
    pub fn lowest(&self) -> f64 {
        self.flares[0].height
    }

    /// The highest height of the window, m: the flare starts here at the earliest.
    pub fn highest(&self) -> f64 {
        self.flares[FLARE_TABLE_LEN - 1].height
    }

    /// The flare from the nominal height (the middle of the window is not the nominal: the
    /// window is wider above it), linearly interpolated.
    pub fn nominal_flare(&self) -> FlarePrediction {
        self.at(self.nominal)
    }

    /// The flare from height `h`, linearly interpolated in the table (held at its ends).
    pub fn at(&self, h: f64) -> FlarePrediction {
        let n = FLARE_TABLE_LEN;
        let (lo, hi) = (self.lowest(), self.highest());
        let u = ((h - lo) / (hi - lo)).clamp(0.0, 1.0) * (n - 1) as f64;
        let i = (u as usize).min(n - 2);
        let t = u - i as f64;
        let (a, b) = (&self.flares[i], &self.flares[i + 1]);
        let lerp = |x: f64, y: f64| x + t * (y - x);
        FlarePrediction {
            height: lerp(a.height, b.height),
            duration: lerp(a.duration, b.duration),
            air_distance: lerp(a.air_distance, b.air_distance),
            glide_duration: lerp(a.glide_duration, b.glide_duration),
            glide_air_distance: lerp(a.glide_air_distance, b.glide_air_distance),
            touchdown_horizontal: lerp(a.touchdown_horizontal, b.touchdown_horizontal),
            touchdown_sink: lerp(a.touchdown_sink, b.touchdown_sink),
        }
    }
}

/// Longitudinal state of the prediction: airspeed, flight-path angle, height lost since the
/// flare's start, horizontal air distance and brake increment.
#[derive(Clone, Copy)]
struct State {
    airspeed: f64,
    gamma: f64,
    lost: f64,
    distance: f64,
    brake: f64,
}

/// The canopy's default flare height, m: [`FLARE_TIME_FACTOR`] × (full travel from trim at the
/// brake's rate limit + its time constant) × the trim sink rate at density `rho`.
pub fn flare_height(canopy: &Canopy, rho: f64) -> f64 {
    let aero = Aerodynamics::for_canopy(canopy);
    let (v, gamma) = aero.equilibrium_glide(canopy.trim_brake, rho, canopy.mass, canopy.area);
    let travel = (canopy.max_brake - canopy.trim_brake) / canopy.max_brake_rate;
    FLARE_TIME_FACTOR * (travel + canopy.brake_time_constant) * (-v * libm::sin(gamma))
}

/// The lift and drag factors (on C_L and C_D) of a canopy whose straight trim glide is `a` times
/// the nominal airspeed at `s` times the nominal sink rate (the performance estimate's factors,
/// `crate::model::canopy::Performance::scaled`): the sine of the glide angle is s/a of the
/// nominal's, which sets C_D/C_L, and the airspeed goes as the resultant coefficient to the −½
/// power. In eqs. 1–2 the forces enter over the mass, so a mass factor m flies as lift and drag
/// factors 1/m and the factors stand for either. (1, 1) for factors that are not positive and
/// finite, or a glide they would make vertical.
pub fn aero_factors(canopy: &Canopy, a: f64, s: f64) -> (f64, f64) {
    let usable = |f: f64| f > 0.0 && f.is_finite();
    if !(usable(a) && usable(s)) {
        return (1.0, 1.0);
    }
    let (cl, cd) = Aerodynamics::for_canopy(canopy).coefficients(canopy.trim_brake);
    let resultant = libm::sqrt(cl * cl + cd * cd);
    let sin_glide = s / a * cd / resultant;
    if sin_glide >= 1.0 {
        return (1.0, 1.0);
    }
    // tan γ' / tan γ: the factor on C_D/C_L.
    let slope = sin_glide / libm::sqrt(1.0 - sin_glide * sin_glide) / (cd / cl);
    let lift = resultant / libm::sqrt(cl * cl + slope * slope * cd * cd) / (a * a);
    (lift, lift * slope)
}

/// Predicts the flare of `canopy` with lift and drag factors `factors` ([`aero_factors`]) from
/// `height` m (full brake commanded there) at density `rho`, from the trim glide. `None` for a
/// height, density or factor that is not positive and finite, or a canopy whose brake cannot go
/// past trim.
pub fn predict_flare(
    canopy: &Canopy,
    factors: (f64, f64),
    rho: f64,
    height: f64,
) -> Option<FlarePrediction> {
    let mut out = [None];
    predict_flares(canopy, factors, rho, &[height], &mut out).then_some(())?;
    out[0]
}

/// [`predict_flare`] from each of `heights` (ascending) into `out`, from one integration: at
/// one density the flare's time history does not depend on the height it starts from, only
/// where it ends (the height lost reaching the start height). False (and `out` untouched past
/// what was found) where [`predict_flare`] would give `None` for any of them.
fn predict_flares(
    canopy: &Canopy,
    factors: (f64, f64),
    rho: f64,
    heights: &[f64],
    out: &mut [Option<FlarePrediction>],
) -> bool {
    let usable = |x: f64| x > 0.0 && x.is_finite();
    let full = canopy.max_brake - canopy.trim_brake;
    let ascending = heights.windows(2).all(|w| w[0] <= w[1]);
    let Some(&top) = heights.last() else {
        return true;
    };
    if !(heights.iter().all(|&h| usable(h))
        && ascending
        && usable(rho)
        && usable(full)
        && usable(factors.0)
        && usable(factors.1))
    {
        return false;
    }
    let aero = Aerodynamics::for_canopy(canopy).dispersed(factors.0, factors.1);
    let (v0, gamma0) = aero.equilibrium_glide(canopy.trim_brake, rho, canopy.mass, canopy.area);
    let derivative = |s: &State| {
        let (cl, cd) = aero.coefficients(canopy.trim_brake + s.brake);
        let q_s = 0.5 * rho * s.airspeed * s.airspeed * canopy.area;
        let (sg, cg) = libm::sincos(s.gamma);
        let weight = canopy.mass * GRAVITY;
        State {
            airspeed: -(q_s * cd + weight * sg) / canopy.mass,
            gamma: (q_s * cl - weight * cg) / (canopy.mass * s.airspeed.max(0.1)),
            lost: -s.airspeed * sg,
            distance: s.airspeed * cg,
            brake: ((full - s.brake) / canopy.brake_time_constant)
                .clamp(-canopy.max_brake_rate, canopy.max_brake_rate),
        }
    };
    let add = |s: &State, d: &State, k: f64| State {
        airspeed: s.airspeed + k * d.airspeed,
        gamma: s.gamma + k * d.gamma,
        lost: s.lost + k * d.lost,
        distance: s.distance + k * d.distance,
        brake: s.brake + k * d.brake,
    };
    let mut s = State {
        airspeed: v0,
        gamma: gamma0,
        lost: 0.0,
        distance: 0.0,
        brake: 0.0,
    };
    let trim_sink = -v0 * libm::sin(gamma0);
    let glide_speed = v0 * libm::cos(gamma0);
    // The flare lands sooner than ten times the trim glide's time (its sink rate never falls
    // below a tenth of trim's for long); the bound keeps a degenerate canopy finite.
    let max_steps = (10.0 * top / trim_sink / STEP) as usize + 10;
    let mut t = 0.0;
    let mut next_height = 0;
    for _ in 0..max_steps {
        let k1 = derivative(&s);
        let k2 = derivative(&add(&s, &k1, 0.5 * STEP));
        let k3 = derivative(&add(&s, &k2, 0.5 * STEP));
        let k4 = derivative(&add(&s, &k3, STEP));
        let rk4 = |a: f64, b1: f64, b2: f64, b3: f64, b4: f64| {
            a + STEP / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4)
        };
        let next = State {
            airspeed: rk4(
                s.airspeed,
                k1.airspeed,
                k2.airspeed,
                k3.airspeed,
                k4.airspeed,
            ),
            gamma: rk4(s.gamma, k1.gamma, k2.gamma, k3.gamma, k4.gamma),
            lost: rk4(s.lost, k1.lost, k2.lost, k3.lost, k4.lost),
            distance: rk4(
                s.distance,
                k1.distance,
                k2.distance,
                k3.distance,
                k4.distance,
            ),
            brake: rk4(s.brake, k1.brake, k2.brake, k3.brake, k4.brake),
        };
        // Every start height whose touchdown falls inside this step: linear in the height lost.
        while next_height < heights.len() && next.lost >= heights[next_height] {
            let height = heights[next_height];
            let f = (height - s.lost) / (next.lost - s.lost);
            let lerp = |a: f64, b: f64| a + f * (b - a);
            let (v, gamma) = (lerp(s.airspeed, next.airspeed), lerp(s.gamma, next.gamma));
            let glide_duration = height / trim_sink;
            out[next_height] = Some(FlarePrediction {
                height,
                duration: t + f * STEP,
                air_distance: lerp(s.distance, next.distance),
                glide_duration,
                glide_air_distance: glide_speed * glide_duration,
                touchdown_horizontal: v * libm::cos(gamma),
                touchdown_sink: -v * libm::sin(gamma),
            });
            next_height += 1;
        }
        if next_height == heights.len() {
            return true;
        }
        s = next;
        t += STEP;
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::canopy::Preset;

    fn presets() -> [Canopy; 2] {
        [Preset::Parafoil1.canopy(), Preset::Parafoil2.canopy()]
    }

    #[test]
    fn flare_lands_softer_and_floats() {
        for c in presets() {
            let rho = c.reference_density;
            let h = flare_height(&c, rho);
            let p = predict_flare(&c, (1.0, 1.0), rho, h).expect("prediction");
            let glide_sink = p.height / p.glide_duration;
            let glide_speed = p.glide_air_distance / p.glide_duration;
            // Softer on both axes than the trim glide, and longer in the air.
            assert!(p.touchdown_sink < 0.8 * glide_sink, "{}: {p:?}", c.name);
            assert!(p.touchdown_horizontal < glide_speed, "{}: {p:?}", c.name);
            assert!(
                p.extra_duration() > 0.0 && p.extra_air_distance() > 0.0,
                "{p:?}"
            );
        }
    }

    #[test]
    fn a_flare_from_very_low_changes_little() {
        let c = Preset::Parafoil1.canopy();
        let rho = c.reference_density;
        let p = predict_flare(&c, (1.0, 1.0), rho, 0.05).expect("prediction");
        assert!(p.extra_air_distance().abs() < 1e-3 && p.extra_duration().abs() < 1e-3);
    }

    #[test]
    fn aero_factors_fly_the_performance_factors() {
        // The lift and drag factors found for (a, s) give a trim glide a times as fast and s
        // times the sink rate of the nominal one.
        let c = Preset::Parafoil1.canopy();
        let rho = c.reference_density;
        let nominal = Aerodynamics::for_canopy(&c);
        let (v0, g0) = nominal.equilibrium_glide(c.trim_brake, rho, c.mass, c.area);
        for (a, s) in [(1.0, 1.0), (1.05, 1.05), (0.97, 1.04), (1.03, 0.94)] {
            let (fl, fd) = aero_factors(&c, a, s);
            let (v, g) =
                nominal
                    .dispersed(fl, fd)
                    .equilibrium_glide(c.trim_brake, rho, c.mass, c.area);
            let sink = |v: f64, g: f64| -v * libm::sin(g);
            assert!(
                (v / v0 - a).abs() < 2e-3,
                "({a}, {s}): airspeed × {}",
                v / v0
            );
            assert!(
                (sink(v, g) / sink(v0, g0) - s).abs() < 2e-3,
                "({a}, {s}): sink × {}",
                sink(v, g) / sink(v0, g0)
            );
        }
        assert_eq!(aero_factors(&c, f64::NAN, 1.0), (1.0, 1.0));
        assert_eq!(aero_factors(&c, 0.1, 5.0), (1.0, 1.0));
    }

    #[test]
    fn prediction_agrees_with_the_truth_model() {
        // The truth model (RK4 at 0.1 s, Hermite touchdown) flying full brake from the trim
        // glide at the flare height in calm air lands where the prediction says.
        use crate::sim::truth::{Controls, TruthFactors, TruthModel};
        use crate::sim::wind_error::{TruthWind, WindError};
        use crate::wind::profile::WindProfile;
        for c in presets() {
            let env = TruthWind::new(WindProfile::calm(), WindError::none(), 200.0).unwrap();
            let truth = TruthModel::new(&c, &TruthFactors::default()).unwrap();
            let h = flare_height(&c, env.density(0.0));
            // The prediction's single density: the truth's at half the flare height.
            let p = predict_flare(&c, (1.0, 1.0), env.density(0.5 * h), h).unwrap();
            let mut state = truth.equilibrium(env.density(h), 0.0, 0.0, h, 0.0);
            let full = Controls {
                bank: 0.0,
                brake_increment: c.max_brake - c.trim_brake,
            };
            let (mut t, dt) = (0.0, 0.1);
            let landed = loop {
                let step = truth.rk4_step(&state, &full, &env, t, dt);
                if step.end.height <= 0.0 {
                    let (touch, th) = truth.touchdown(&step, &full, &env);
                    break (touch, t + th * dt);
                }
                state = step.end;
                t += dt;
            };
            let (touch, time) = landed;
            assert!(
                (touch.north - p.air_distance).abs() < 0.01 * p.air_distance,
                "{}: truth {:.2} m, predicted {:.2} m",
                c.name,
                touch.north,
                p.air_distance
            );
            assert!(
                (time - p.duration).abs() < 0.01 * p.duration,
                "{}: {time} s",
                c.name
            );
        }
    }

    #[test]
    fn the_table_is_the_single_predictions() {
        // One integration for the whole table: each entry as its own prediction gives.
        for c in presets() {
            let table = FlareTable::new(&c, (1.02, 0.97), 1.2).unwrap();
            for f in table.flares {
                let single = predict_flare(&c, (1.02, 0.97), 1.2, f.height).unwrap();
                assert!((single.air_distance - f.air_distance).abs() < 1e-9, "{f:?}");
                assert!((single.duration - f.duration).abs() < 1e-9, "{f:?}");
            }
            assert!(table.lowest() < table.nominal && table.nominal < table.highest());
        }
    }

    #[test]
    fn unusable_inputs_give_none() {
        let c = Preset::Parafoil1.canopy();
        for (rho, h) in [
            (1.2, 0.0),
            (1.2, f64::NAN),
            (0.0, 5.0),
            (1.2, f64::INFINITY),
        ] {
            assert!(predict_flare(&c, (1.0, 1.0), rho, h).is_none(), "{rho} {h}");
        }
        let mut stuck = c.clone();
        stuck.max_brake = stuck.trim_brake;
        assert!(predict_flare(&stuck, (1.0, 1.0), 1.2, 5.0).is_none());
    }
}
