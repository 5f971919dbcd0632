//! The closed-loop drop (paper Sec. VI): truth model + unknown wind error + navigation errors +
//! a guidance law, from release to touchdown.
//!
//! Loop: at every guidance time t_k = k / rate (default 10 Hz, a common rate for parafoil
//! autopilots and fast compared with τ_σ = 1 s), the navigation model measures the truth, the law
//! returns a command, a record row is written, and the truth is integrated with RK4 to t_{k+1} in
//! n = ⌈period / max_step⌉ equal substeps (one 0.1 s step at 10 Hz with the default step) with the command
//! held (the step is also kept at or below a quarter of the shortest of τ_σ, τ_ε). Touchdown is located inside the step where h crosses 0 (cubic Hermite, see
//! [`TruthModel::touchdown`]) and written as the final record row.
//!
//! Flight-time limit: unless the set-up gives one, a flight that has not touched down after
//! 1.5 × release height / least straight-glide sink rate (over the brake range, at the densest air
//! of the flown altitude band, truth canopy) + 10 s has failed ([`FlightFailure::NoTouchdown`]):
//! a gliding canopy sinks at least that fast, so the 50 % covers turns, phugoid swings and wind
//! errors with room to spare. The wind error is drawn and the record reserved over that bound.
//! The bound is capped at [`MAX_FLIGHT_TIME`] (6 h), and a drop that cannot land within it even
//! at its fastest straight-glide sink (thinnest air of the band) is refused before it is flown
//! ([`crate::Error::InvalidParameter`] naming `drop.release_height_m`): the work of a flight
//! grows with its length, and no gliding parachute descends for longer.
//!
//! Failures are typed ([`crate::Error::Flight`] with a [`FlightFailure`]): a guidance law returning
//! a non-finite command, a truth state that is non-finite (diverged) or outside what a gliding
//! canopy can do (airspeed beyond [`AIRSPEED_LIMIT_FACTOR`] × the fastest equilibrium glide in
//! the flown band, climbing above the release height by more than the kinetic energy allows,
//! |γ| ≥ 90°), or no touchdown in time.
//!
//! Bounded memory: the record keeps at most [`MAX_RECORD_ROWS`] rows. When the flight-time bound
//! times the guidance rate exceeds it, every k-th guidance cycle is recorded (k the least that
//! fits; the touchdown row always), so a record is at most ~10 MB whatever the scenario asks.
//!
//! Randomness: one seed; the wind error draws from ChaCha8 stream 1 and the navigation errors from
//! stream 2 of that seed, so switching one on or off leaves the other unchanged.

use glam::DVec2;
use rand_chacha::ChaCha8Rng;
use rand_core::SeedableRng;
use serde::{Deserialize, Serialize};

use crate::error::{
    check_finite, check_positive, check_range, flight_failure, FlightFailure, Result,
};
use crate::frames::{heading_of, wrap_two_pi};
use crate::guidance::{GuidanceLaw, Phase};
use crate::model::canopy::Canopy;
use crate::sim::navigation::{NavigationErrorConfig, NavigationModel};
use crate::sim::truth::{Controls, TruthFactors, TruthModel, TruthState, DEFAULT_STEP};
use crate::sim::wind_error::{Gaussian, TruthWind, WindError, WindErrorConfig, MAX_DURATION};

// The wind error is drawn over the flight-time bound.
const _: () = assert!(MAX_FLIGHT_TIME <= MAX_DURATION);
use crate::wind::profile::WindProfile;

/// Default guidance rate, Hz.
pub const DEFAULT_GUIDANCE_RATE: f64 = 10.0;
/// Most rows a [`FlightRecord`] holds (see the module docs: longer flights are decimated).
pub const MAX_RECORD_ROWS: usize = 100_000;

/// A truth airspeed above this multiple of the fastest straight equilibrium glide of the flown
/// band (least brake, thinnest air) is an impossible state: a canopy in a dive or spiral stays
/// well within 2× (the drag grows with V²).
pub const AIRSPEED_LIMIT_FACTOR: f64 = 3.0;

/// Everything that defines one drop.
#[derive(Debug, Clone, PartialEq)]
pub struct DropSetup {
    /// The nominal canopy (what the guidance is told).
    pub canopy: Canopy,
    /// Truth dispersions of the canopy (mass, C_L, C_D factors).
    pub dispersions: TruthFactors,
    /// The a priori wind profile; the truth wind is this plus the wind error.
    pub wind: WindProfile,
    /// The unknown wind error.
    pub wind_error: WindErrorConfig,
    /// Navigation errors.
    pub navigation: NavigationErrorConfig,
    /// Release point north of the target, m.
    pub release_north: f64,
    /// Release point east of the target, m.
    pub release_east: f64,
    /// Release height above the target's ground level, m.
    pub release_height: f64,
    /// Release heading, radians clockwise from north.
    pub release_heading: f64,
    /// Seed of every random draw of this drop.
    pub seed: u64,
    /// Guidance rate, Hz (default 10).
    pub guidance_rate_hz: f64,
    /// Largest RK4 step, s (default 0.1; the loop also caps it at min(τ_σ, τ_ε)/4).
    pub max_step: f64,
    /// Whether the longitudinal channel is used (false: ε_com forced to 0).
    pub longitudinal_control: bool,
    /// Abort with an error when no touchdown happens within this time, s; `None`: the bound
    /// derived from the scenario (module docs).
    pub max_flight_time: Option<f64>,
}

impl DropSetup {
    /// A drop with no dispersions, no wind error and perfect navigation, longitudinal control on.
    pub fn nominal(
        canopy: Canopy,
        wind: WindProfile,
        release: DVec2,
        release_height: f64,
        release_heading: f64,
    ) -> Self {
        Self {
            canopy,
            dispersions: TruthFactors::default(),
            wind,
            wind_error: WindErrorConfig::none(),
            navigation: NavigationErrorConfig::none(),
            release_north: release.x,
            release_east: release.y,
            release_height,
            release_heading,
            seed: 0,
            guidance_rate_hz: DEFAULT_GUIDANCE_RATE,
            max_step: DEFAULT_STEP,
            longitudinal_control: true,
            max_flight_time: None,
        }
    }

    /// Checks every field; errors name the field (`drop.<field>`).
    pub fn validate(&self) -> Result<()> {
        self.dispersions.validate("drop.dispersions")?;
        self.wind_error.validate("drop.wind_error")?;
        self.navigation.validate("drop.navigation")?;
        check_range("drop.release_north_m", self.release_north, -1e6, 1e6)?;
        check_range("drop.release_east_m", self.release_east, -1e6, 1e6)?;
        check_positive("drop.release_height_m", self.release_height, 30_000.0)?;
        check_finite("drop.release_heading", self.release_heading)?;
        check_range("drop.guidance_rate_hz", self.guidance_rate_hz, 0.1, 1_000.0)?;
        check_range("drop.max_step_s", self.max_step, 1e-4, 1.0)?;
        if let Some(t) = self.max_flight_time {
            check_range("drop.max_flight_time_s", t, 1.0, MAX_FLIGHT_TIME)?;
        }
        Ok(())
    }
}

/// Longest flight simulated, s (module docs): 6 h.
pub const MAX_FLIGHT_TIME: f64 = 21_600.0;

/// Time histories of one drop, one row per guidance cycle plus a touchdown row.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct FlightRecord {
    /// Time, s.
    pub t: Vec<f64>,
    /// Truth north, m.
    pub north: Vec<f64>,
    /// Truth east, m.
    pub east: Vec<f64>,
    /// Truth height AGL, m.
    pub height: Vec<f64>,
    /// Truth heading ψ, radians in [0, 2π).
    pub heading: Vec<f64>,
    /// Truth pseudo bank σ, radians.
    pub bank: Vec<f64>,
    /// Truth longitudinal control ε.
    pub brake_increment: Vec<f64>,
    /// Guidance phase.
    pub phase: Vec<Phase>,
    /// Altitude margin η reported by the law (NaN when none).
    pub altitude_margin: Vec<f64>,
    /// Along-track error reported by the law, m (NaN when none).
    pub along_track_error: Vec<f64>,
    /// Cross-track error reported by the law, m (NaN when none).
    pub cross_track_error: Vec<f64>,
}

impl FlightRecord {
    /// An empty record.
    pub fn new() -> Self {
        Self::default()
    }

    /// Empties every history, keeping the allocated capacity.
    pub fn clear(&mut self) {
        self.t.clear();
        self.north.clear();
        self.east.clear();
        self.height.clear();
        self.heading.clear();
        self.bank.clear();
        self.brake_increment.clear();
        self.phase.clear();
        self.altitude_margin.clear();
        self.along_track_error.clear();
        self.cross_track_error.clear();
    }

    /// Makes room for at least `rows` rows in total (no-op when already large enough).
    pub fn reserve(&mut self, rows: usize) {
        let extra = rows.saturating_sub(self.t.len());
        self.t.reserve(extra);
        self.north.reserve(extra);
        self.east.reserve(extra);
        self.height.reserve(extra);
        self.heading.reserve(extra);
        self.bank.reserve(extra);
        self.brake_increment.reserve(extra);
        self.phase.reserve(extra);
        self.altitude_margin.reserve(extra);
        self.along_track_error.reserve(extra);
        self.cross_track_error.reserve(extra);
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether the record has no rows.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Rows the record can hold without reallocating.
    pub fn capacity(&self) -> usize {
        self.t.capacity()
    }

    fn push(&mut self, t: f64, s: &TruthState, status: &crate::guidance::GuidanceStatus) {
        self.t.push(t);
        self.north.push(s.north);
        self.east.push(s.east);
        self.height.push(s.height);
        self.heading.push(wrap_two_pi(s.heading));
        self.bank.push(s.bank);
        self.brake_increment.push(s.brake_increment);
        self.phase.push(status.phase);
        self.altitude_margin.push(status.altitude_margin);
        self.along_track_error.push(status.along_track_error);
        self.cross_track_error.push(status.cross_track_error);
    }
}

/// The result of one drop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DropOutcome {
    /// Touchdown point (north, east), m; the target is the origin.
    pub landing: DVec2,
    /// Distance from the target at touchdown, m.
    pub miss_distance: f64,
    /// Ground-frame heading of the air-relative velocity at touchdown, radians in [0, 2π).
    pub final_heading: f64,
    /// Direction of the ground velocity at touchdown, radians in [0, 2π).
    pub final_track: f64,
    /// Horizontal ground speed at touchdown, m/s.
    pub touchdown_ground_speed: f64,
    /// Vertical (sink) speed at touchdown, m/s.
    pub touchdown_vertical_speed: f64,
    /// Time from release to touchdown, s.
    pub flight_time: f64,
    /// RK4 steps taken (the last one partial).
    pub steps: usize,
    /// Guidance cycles run.
    pub guidance_cycles: usize,
    /// Travel of the bank command over the flight, radians: the sum of its changes from cycle
    /// to cycle (as clamped to the canopy's limits), from wings level at release. With
    /// [`DropOutcome::brake_travel`], the control effort a miss distance does not show: how
    /// much the winches move (the paper's reason for minimum control energy).
    pub bank_travel: f64,
    /// Travel of the brake increment command over the flight (fractions of full brake, as
    /// clamped), from none at release; zero without longitudinal control.
    pub brake_travel: f64,
}

/// What the flown altitude band allows (module docs): the flight-time limit and the limits of
/// a possible truth state.
#[derive(Debug, Clone, Copy)]
struct FlightLimits {
    /// Flight-time limit, s.
    max_time: f64,
    /// Largest possible airspeed, m/s.
    max_airspeed: f64,
    /// Highest possible height AGL, m.
    max_height: f64,
    /// The least time the descent can take (straight glide at the fastest sink of the brake
    /// range, in the thinnest air of the band), s.
    min_descent_time: f64,
}

/// The limits of a drop: the densest and thinnest air of the band (nine levels from the ground
/// to the release height), the least sink and the fastest glide over the brake range.
fn flight_limits(setup: &DropSetup, truth: &TruthModel, env: &TruthWind) -> FlightLimits {
    let c = &setup.canopy;
    let (mut dense, mut thin) = (env.density(0.0), env.density(0.0));
    for i in 1..=8 {
        let rho = env.density(setup.release_height * i as f64 / 8.0);
        dense = dense.max(rho);
        thin = thin.min(rho);
    }
    let mut min_sink = f64::INFINITY;
    let mut max_sink = 0.0f64;
    let mut max_speed = 0.0f64;
    for i in 0..=10 {
        let brake = c.min_brake + (c.max_brake - c.min_brake) * i as f64 / 10.0;
        let aero = truth.aerodynamics();
        let (v, g) = aero.equilibrium_glide(brake, dense, truth.mass(), c.area);
        min_sink = min_sink.min(-v * libm::sin(g));
        let (v_thin, g_thin) = aero.equilibrium_glide(brake, thin, truth.mass(), c.area);
        max_speed = max_speed.max(v_thin);
        max_sink = max_sink.max(-v_thin * libm::sin(g_thin));
    }
    let derived = if min_sink > 0.0 && min_sink.is_finite() {
        (1.5 * setup.release_height / min_sink + 10.0).min(MAX_FLIGHT_TIME)
    } else {
        MAX_FLIGHT_TIME
    };
    let min_descent_time = if max_sink > 0.0 && max_sink.is_finite() {
        setup.release_height / max_sink
    } else {
        f64::INFINITY
    };
    let max_airspeed = AIRSPEED_LIMIT_FACTOR * max_speed;
    FlightLimits {
        max_time: setup.max_flight_time.unwrap_or(derived),
        max_airspeed,
        // All the kinetic energy of the fastest possible state turned into height, and 10 m.
        max_height: setup.release_height
            + max_airspeed * max_airspeed / (2.0 * crate::frames::GRAVITY)
            + 10.0,
        min_descent_time,
    }
}

/// The failure, if any, of truth state `s` at time `t` (module docs).
fn check_state(s: &TruthState, limits: &FlightLimits, t: f64) -> Result<()> {
    let finite = [
        s.airspeed,
        s.flight_path_angle,
        s.heading,
        s.north,
        s.east,
        s.height,
        s.bank,
        s.brake_increment,
    ]
    .iter()
    .all(|x| x.is_finite());
    if !finite {
        return Err(flight_failure(
            FlightFailure::Diverged,
            format!(
                "the truth simulation diverged at t = {t:.2} s (airspeed {}, height {})",
                s.airspeed, s.height
            ),
        ));
    }
    let possible = s.airspeed > 0.0
        && s.airspeed <= limits.max_airspeed
        && s.height <= limits.max_height
        && s.flight_path_angle.abs() < core::f64::consts::FRAC_PI_2;
    if !possible {
        return Err(flight_failure(
            FlightFailure::ImpossibleState,
            format!(
                "impossible truth state at t = {t:.2} s: airspeed {:.3} m/s (limit {:.1}), height \
                 {:.1} m (limit {:.1}), flight-path angle {:.1}°",
                s.airspeed,
                limits.max_airspeed,
                s.height,
                limits.max_height,
                crate::frames::rad_to_deg(s.flight_path_angle)
            ),
        ));
    }
    Ok(())
}

/// The flight-time bound of a drop (module docs), s: an error naming `drop.release_height_m`
/// when even the fastest descent would outlast [`MAX_FLIGHT_TIME`]. Cheap (eleven equilibrium glides); [`fly`] checks it
/// before flying, and a scenario layer can check it at validation.
pub fn flight_time_bound(setup: &DropSetup) -> Result<f64> {
    setup.validate()?;
    let truth = TruthModel::new(&setup.canopy, &setup.dispersions)?;
    let calm = TruthWind::new(setup.wind.clone(), WindError::none(), setup.release_height)?;
    let limits = flight_limits(setup, &truth, &calm);
    check_flight_time(setup, &limits)?;
    Ok(limits.max_time)
}

fn check_flight_time(setup: &DropSetup, limits: &FlightLimits) -> Result<()> {
    if limits.min_descent_time > MAX_FLIGHT_TIME {
        return Err(crate::Error::InvalidParameter {
            field: "drop.release_height_m".into(),
            message: format!(
                "{:.0} m above the ground with this canopy takes at least {:.1} h to descend (its \
                 fastest straight-glide sink, in the thinnest air of the drop); at most {:.0} h \
                 of flight are simulated: release lower, or give the canopy's real sink rate",
                setup.release_height,
                limits.min_descent_time / 3600.0,
                MAX_FLIGHT_TIME / 3600.0
            ),
        });
    }
    Ok(())
}

/// Flies one drop of `setup` under `law`, writing the time histories into `record` (cleared
/// first; its capacity is reused; at most [`MAX_RECORD_ROWS`] rows). Errors name the bad field;
/// a flight that fails is an [`crate::Error::Flight`] with its [`FlightFailure`] (module docs).
pub fn fly(
    setup: &DropSetup,
    law: &mut dyn GuidanceLaw,
    record: &mut FlightRecord,
) -> Result<DropOutcome> {
    setup.validate()?;
    let truth = TruthModel::new(&setup.canopy, &setup.dispersions)?;
    let mut wind_rng = ChaCha8Rng::seed_from_u64(setup.seed);
    wind_rng.set_stream(1);
    let mut nav_rng = ChaCha8Rng::seed_from_u64(setup.seed);
    nav_rng.set_stream(2);
    let period = 1.0 / setup.guidance_rate_hz;
    let c = &setup.canopy;
    let max_step = setup
        .max_step
        .min(0.25 * c.bank_time_constant.min(c.brake_time_constant));
    let substeps = (libm::ceil(period / max_step - 1e-9) as usize).max(1);
    let dt = period / substeps as f64;
    // The wind error is drawn over the flight-time bound (beyond it, it is held).
    let calm = TruthWind::new(setup.wind.clone(), WindError::none(), setup.release_height)?;
    let limits = flight_limits(setup, &truth, &calm);
    check_flight_time(setup, &limits)?;
    let bound = limits.max_time;
    let error = WindError::new(
        &setup.wind_error,
        setup.canopy.airspeed,
        bound,
        &mut Gaussian::new(wind_rng),
    )?;
    let env = calm.with_error(error);
    let mut navigation = NavigationModel::new(&setup.navigation, nav_rng)?;
    record.clear();
    // Cycles the limit allows (+1 for the release row); every `stride`-th is recorded.
    let cycles = libm::ceil(bound * setup.guidance_rate_hz) as usize + 1;
    let stride = cycles.div_ceil(MAX_RECORD_ROWS - 1).max(1);
    record.reserve(cycles.div_ceil(stride) + 1);

    let mut state = truth.equilibrium(
        env.density(setup.release_height),
        setup.release_north,
        setup.release_east,
        setup.release_height,
        setup.release_heading,
    );
    let mut steps = 0usize;
    let mut cycle = 0usize;
    let mut last_controls = Controls {
        bank: 0.0,
        brake_increment: 0.0,
    };
    let (mut bank_travel, mut brake_travel) = (0.0, 0.0);
    loop {
        let t = cycle as f64 * period;
        if t > bound {
            return Err(flight_failure(
                FlightFailure::NoTouchdown,
                format!(
                    "no touchdown within {bound:.1} s (drop.max_flight_time_s; height still \
                     {:.1} m)",
                    state.height
                ),
            ));
        }
        let ground_velocity = TruthModel::ground_velocity(&state, env.wind(state.height, t));
        let nav = navigation.measure(t, &state, ground_velocity);
        let command = law.update(&nav);
        if !(command.bank.is_finite() && command.longitudinal.is_finite()) {
            return Err(flight_failure(
                FlightFailure::NonFiniteCommand,
                format!(
                    "the guidance law returned a non-finite command (bank {}, longitudinal {}) at t = {t} s",
                    command.bank, command.longitudinal
                ),
            ));
        }
        let status = law.status();
        if cycle.is_multiple_of(stride) {
            record.push(t, &state, &status);
        }
        let controls = truth.clamp_controls(Controls {
            bank: command.bank,
            brake_increment: if setup.longitudinal_control {
                command.longitudinal
            } else {
                0.0
            },
        });
        bank_travel += libm::fabs(controls.bank - last_controls.bank);
        brake_travel += libm::fabs(controls.brake_increment - last_controls.brake_increment);
        last_controls = controls;
        cycle += 1;
        for j in 0..substeps {
            let ts = t + j as f64 * dt;
            let step = truth.rk4_step(&state, &controls, &env, ts, dt);
            let next = step.end;
            steps += 1;
            check_state(&next, &limits, ts + dt)?;
            if next.height <= 0.0 {
                let (td, theta) = truth.touchdown(&step, &controls, &env);
                let t_td = ts + theta * dt;
                check_state(&td, &limits, t_td)?;
                record.push(t_td, &td, &status);
                let wind = env.wind(0.0, t_td);
                let vg = TruthModel::ground_velocity(&td, wind);
                let landing = td.position();
                return Ok(DropOutcome {
                    landing,
                    miss_distance: landing.length(),
                    final_heading: wrap_two_pi(td.heading),
                    final_track: heading_of(vg),
                    touchdown_ground_speed: vg.length(),
                    touchdown_vertical_speed: td.sink_rate(),
                    flight_time: t_td,
                    steps,
                    guidance_cycles: cycle,
                    bank_travel,
                    brake_travel,
                });
            }
            state = next;
        }
    }
}

/// FNV-1a (64-bit) over the bit patterns of every number in `record` and `outcome`: equal hashes
/// mean bit-identical flights (for determinism tests).
pub fn flight_hash(record: &FlightRecord, outcome: &DropOutcome) -> u64 {
    use core::hash::Hasher;
    let mut h = crate::random::Fnv1a::default();
    let mut eat = |x: u64| h.write(&x.to_le_bytes());
    for v in [
        &record.t,
        &record.north,
        &record.east,
        &record.height,
        &record.heading,
        &record.bank,
        &record.brake_increment,
        &record.altitude_margin,
        &record.along_track_error,
        &record.cross_track_error,
    ] {
        for x in v.iter() {
            eat(x.to_bits());
        }
    }
    for p in &record.phase {
        eat(*p as u64);
    }
    for x in [
        outcome.landing.x,
        outcome.landing.y,
        outcome.miss_distance,
        outcome.final_heading,
        outcome.final_track,
        outcome.touchdown_ground_speed,
        outcome.touchdown_vertical_speed,
        outcome.flight_time,
        outcome.bank_travel,
        outcome.brake_travel,
    ] {
        eat(x.to_bits());
    }
    eat(outcome.steps as u64);
    eat(outcome.guidance_cycles as u64);
    h.finish()
}
