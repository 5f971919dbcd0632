//! Probability of reaching the target from a grid of release points (beyond the paper: drop
//! planning), with the planning model rather than the full flight.
//!
//! A *realisation* draws, from one seed (ChaCha8, [`crate::random`]):
//! - a wind error: a constant bias added to the whole sounding, each of north/east
//!   N(0, `wind_error_mps`²);
//! - the canopy: mass × (1 + N(0, `mass_sigma`²)) and C_L × (1 + N(0, `lift_sigma`²)) (C_D
//!   unchanged), both clamped to [0.5, 1.5] as in the Monte Carlo; its trim glide (V, γ) is the
//!   truth model's equilibrium ([`crate::model::aero::Aerodynamics::equilibrium_glide`]), so L/D
//!   scales with C_L and the airspeed with √(mass / C_R);
//! - the deployment: fall and inflation times × (1 + N(0, σ²)), aircraft ground speed
//!   + N(0, σ²), heading + N(0, σ²);
//! - a release error N(0, `release_sigma_m`²) north and east.
//!
//! The realisations are common to every grid point (common random numbers: the map is smooth
//! and a point's probability does not depend on the grid). For realisation r the opening state
//! of a release at p is p + e_r + Δ_r (release error and deployment offset, which do not depend
//! on p because the wind depends on height only), at height h_r with heading ψ_r, and its
//! wind-fixed start (eqs. 30–31) is that plus D_r(h_r): the a priori drift scaled by the nominal
//! over the realisation's sink rate (the sink ratio of two trim glides is the same at every
//! density) plus the bias times the realisation's descent time T_r(h_r) = ∫ dh / sink_r. The
//! point counts as reached when η (eq. 65, [`crate::planning::dubins::altitude_margin_for`] with
//! the realisation's performance) ≥ the reserve. What this leaves out: the wind error of the
//! closed-loop Monte Carlo is a random walk with gusts, not a constant bias; guidance and
//! tracking errors; navigation errors. A guidance that flares ([`ReachSetup::flare_height`])
//! plans to the flare height, short of the target by the float: the height comes off the height
//! to lose and each realisation's float from it (its canopy's, in its biased wind) moves the
//! start. The check against closed-loop Monte Carlo is
//! `tests/reach_vs_montecarlo.rs`.
//!
//! Speed: a point whose straight-line τ lower bound k_G |x| exceeds the realisation's height
//! budget is counted unreachable without the Dubins synthesis (every path from x to the target
//! is at least |x| long and loses at least k_G per metre).

use glam::DVec2;
use rand_chacha::ChaCha8Rng;
use rand_core::SeedableRng;
use serde::{Deserialize, Serialize};

use crate::deployment::{self, BiasedAir, DeploymentSpec, ReleaseState};
use crate::error::{check_positive, check_range, invalid, Result};
use crate::frames::{deg_to_rad, PlanningFrame};
use crate::model::aero::Aerodynamics;
use crate::model::canopy::{Canopy, Performance};
use crate::model::flare;
use crate::planning::dubins::{self, Config};
use crate::random::standard_normal;
use crate::wind::drift::DriftTable;
use crate::wind::profile::WindProfile;

/// Most realisations per map.
pub const MAX_REALISATIONS: usize = 100_000;
/// Most cells on a side.
pub const MAX_RESOLUTION: usize = 1001;

/// The dispersions and grid of a reach map (scenario `reach_map`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(deny_unknown_fields, default)]
pub struct ReachMapSpec {
    /// Realisations per grid point.
    pub realisations: usize,
    /// Seed of the realisations.
    pub seed: u64,
    /// Grid centre, m north of the target.
    pub centre_north_m: f64,
    /// Grid centre, m east of the target.
    pub centre_east_m: f64,
    /// Half the side of the square grid, m.
    pub half_width_m: f64,
    /// Points per side (the grid includes its edges).
    pub resolution: usize,
    /// η required at opening (0: just reachable).
    pub reserve: f64,
    /// 1σ of the constant wind bias, north and east each, m/s.
    #[serde(alias = "wind_error_ms")]
    pub wind_error_mps: f64,
    /// 1σ of the mass factor.
    pub mass_sigma: f64,
    /// 1σ of the C_L factor (L/D and airspeed follow).
    pub lift_sigma: f64,
    /// 1σ of the fall- and inflation-time factors.
    pub deployment_time_sigma: f64,
    /// 1σ of the aircraft ground speed, m/s.
    #[serde(alias = "ground_speed_sigma_ms")]
    pub ground_speed_sigma_mps: f64,
    /// 1σ of the aircraft heading, degrees.
    pub heading_sigma_deg: f64,
    /// 1σ of the release point, north and east each, m.
    pub release_sigma_m: f64,
}

impl Default for ReachMapSpec {
    fn default() -> Self {
        Self {
            realisations: 200,
            seed: 1,
            centre_north_m: 0.0,
            centre_east_m: 0.0,
            half_width_m: 3000.0,
            resolution: 101,
            reserve: 0.0,
            wind_error_mps: 2.0,
            mass_sigma: 0.1,
            lift_sigma: 0.05,
            deployment_time_sigma: 0.2,
            ground_speed_sigma_mps: 2.0,
            heading_sigma_deg: 3.0,
            release_sigma_m: 50.0,
        }
    }
}

impl ReachMapSpec {
    /// Validates, naming the field at fault.
    pub fn validate(&self) -> Result<()> {
        if !(1..=MAX_REALISATIONS).contains(&self.realisations) {
            return Err(invalid(
                "reach_map.realisations",
                format!("must be 1 to {MAX_REALISATIONS}, got {}", self.realisations),
            ));
        }
        if !(2..=MAX_RESOLUTION).contains(&self.resolution) {
            return Err(invalid(
                "reach_map.resolution",
                format!("must be 2 to {MAX_RESOLUTION}, got {}", self.resolution),
            ));
        }
        if self.seed > crate::random::SEED_MASK {
            return Err(invalid("reach_map.seed", "must be below 2^53"));
        }
        check_range(
            "reach_map.centre_north_m",
            self.centre_north_m,
            -500_000.0,
            500_000.0,
        )?;
        check_range(
            "reach_map.centre_east_m",
            self.centre_east_m,
            -500_000.0,
            500_000.0,
        )?;
        check_positive("reach_map.half_width_m", self.half_width_m, 500_000.0)?;
        check_range("reach_map.reserve", self.reserve, 0.0, 1e4)?;
        check_range("reach_map.wind_error_mps", self.wind_error_mps, 0.0, 50.0)?;
        check_range("reach_map.mass_sigma", self.mass_sigma, 0.0, 0.5)?;
        check_range("reach_map.lift_sigma", self.lift_sigma, 0.0, 0.5)?;
        check_range(
            "reach_map.deployment_time_sigma",
            self.deployment_time_sigma,
            0.0,
            0.5,
        )?;
        check_range(
            "reach_map.ground_speed_sigma_mps",
            self.ground_speed_sigma_mps,
            0.0,
            50.0,
        )?;
        check_range(
            "reach_map.heading_sigma_deg",
            self.heading_sigma_deg,
            0.0,
            90.0,
        )?;
        check_range(
            "reach_map.release_sigma_m",
            self.release_sigma_m,
            0.0,
            10_000.0,
        )?;
        Ok(())
    }

    /// Grid point (i_north, i_east), edges included.
    #[inline]
    pub fn point(&self, i_north: usize, i_east: usize) -> DVec2 {
        let step = 2.0 * self.half_width_m / (self.resolution - 1) as f64;
        DVec2::new(
            self.centre_north_m - self.half_width_m + i_north as f64 * step,
            self.centre_east_m - self.half_width_m + i_east as f64 * step,
        )
    }
}

/// The truth of one realisation as the closed-loop check needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RealisationDraw {
    /// Constant wind bias, toward (north, east), m/s.
    pub wind_bias: DVec2,
    /// True mass / nominal.
    pub mass_factor: f64,
    /// True C_L / nominal.
    pub lift_factor: f64,
    /// Fall-time factor.
    pub fall_time_factor: f64,
    /// Inflation-time factor.
    pub inflation_time_factor: f64,
    /// Aircraft ground-speed error, m/s.
    pub ground_speed_error: f64,
    /// Aircraft heading error, radians.
    pub heading_error: f64,
    /// Release point error (north, east), m.
    pub release_error: DVec2,
}

/// Draws realisation `index` of a map seeded `seed` (pure function of both).
pub fn draw(spec: &ReachMapSpec, index: usize) -> RealisationDraw {
    let mut rng = ChaCha8Rng::seed_from_u64(crate::random::run_seed(spec.seed, index as u64));
    let mut n = || standard_normal(&mut rng);
    let wind_bias = DVec2::new(n(), n()) * spec.wind_error_mps;
    let mass_factor = (1.0 + spec.mass_sigma * n()).clamp(0.5, 1.5);
    let lift_factor = (1.0 + spec.lift_sigma * n()).clamp(0.5, 1.5);
    let fall_time_factor = (1.0 + spec.deployment_time_sigma * n()).clamp(0.2, 3.0);
    let inflation_time_factor = (1.0 + spec.deployment_time_sigma * n()).clamp(0.2, 3.0);
    let ground_speed_error = spec.ground_speed_sigma_mps * n();
    let heading_error = deg_to_rad(spec.heading_sigma_deg) * n();
    let release_error = DVec2::new(n(), n()) * spec.release_sigma_m;
    RealisationDraw {
        wind_bias,
        mass_factor,
        lift_factor,
        fall_time_factor,
        inflation_time_factor,
        ground_speed_error,
        heading_error,
        release_error,
    }
}

/// The true canopy of a realisation: mass and trim glide of the dispersed truth model.
pub(crate) fn dispersed_canopy(nominal: &Canopy, mass_factor: f64, lift_factor: f64) -> Canopy {
    let mut c = nominal.clone();
    c.mass = nominal.mass * mass_factor;
    let aero = Aerodynamics::for_canopy(nominal).dispersed(lift_factor, 1.0);
    let (v, gamma) = aero.equilibrium_glide(
        nominal.trim_brake,
        nominal.reference_density,
        c.mass,
        c.area,
    );
    c.airspeed = v;
    c.glide_ratio = 1.0 / libm::tan(-gamma);
    c
}

/// What a realisation contributes to every grid point.
#[derive(Debug, Clone, Copy)]
pub struct Realisation {
    /// Wind-fixed start minus the release point (release error + deployment + drift + the
    /// flare's offset), m.
    pub offset: DVec2,
    /// Opening height AGL, m.
    pub height: f64,
    /// Height the plan from the opening has to lose: the opening height less the flare's, m.
    pub plan_height: f64,
    /// Opening heading in the planning frame, radians.
    pub psi: f64,
    /// Planning performance of the realisation's canopy.
    pub performance: Performance,
    /// η threshold as a height: τ_min must not exceed this, m.
    pub tau_budget: f64,
}

/// Inputs shared by every realisation.
#[derive(Debug, Clone, Copy)]
pub struct ReachSetup<'a> {
    /// The nominal canopy.
    pub canopy: &'a Canopy,
    /// The a priori wind.
    pub wind: &'a WindProfile,
    /// Its drift table for the nominal canopy.
    pub drift: &'a DriftTable,
    /// Planning frame.
    pub frame: &'a PlanningFrame,
    /// The deployment (`None`: the canopy flies at trim at release, heading the aircraft's).
    pub deployment: Option<&'a DeploymentSpec>,
    /// Aircraft at release, with its position at the origin.
    pub aircraft: ReleaseState,
    /// The height the guidance's plans end at and its landing flare starts (the nominal
    /// canopy's, [`crate::model::flare::flare_height`]; `None`: no flare). Each realisation
    /// floats from there as its own canopy does, in its biased wind ([`flare::flare_from`]).
    pub flare_height: Option<f64>,
}

/// Descent time from `h` to the ground at the nominal straight-glide sink rate, s (composite
/// Simpson, 64 intervals).
fn descent_time(drift: &DriftTable, h: f64) -> f64 {
    let n = 64;
    let dh = h / n as f64;
    let mut s = 0.0;
    for k in 0..=n {
        let w = if k == 0 || k == n {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        };
        s += w / drift.sink_rate(k as f64 * dh);
    }
    s * dh / 3.0
}

/// The truth of realisation `d` from a release at `release`: its canopy and its opening state
/// (position, height AGL, heading) in the biased wind.
pub(crate) fn realisation_opening(
    setup: &ReachSetup<'_>,
    d: &RealisationDraw,
    release: DVec2,
) -> Result<(Canopy, DVec2, f64, f64)> {
    let canopy = dispersed_canopy(setup.canopy, d.mass_factor, d.lift_factor);
    let air = BiasedAir {
        air: setup.wind,
        bias: d.wind_bias,
    };
    let released = release + d.release_error;
    let (open_pos, height, heading) = match setup.deployment {
        Some(dep) => {
            let mut dep = *dep;
            dep.fall_time_s *= d.fall_time_factor;
            dep.inflation_time_s *= d.inflation_time_factor;
            let aircraft = ReleaseState {
                position: released,
                ground_speed: (setup.aircraft.ground_speed + d.ground_speed_error).max(0.0),
                heading: setup.aircraft.heading + d.heading_error,
                height: setup.aircraft.height,
            };
            let o = deployment::deploy(
                &dep,
                canopy.mass,
                deployment::canopy_drag_area(&canopy),
                &air,
                &aircraft,
            )?;
            (o.position(), o.height_agl_m, o.heading)
        }
        None => (
            released,
            setup.aircraft.height,
            setup.aircraft.heading + d.heading_error,
        ),
    };
    Ok((canopy, open_pos, height, heading))
}

/// Builds realisation `index`. Errors come from the deployment (ground reached first) or a
/// flare that cannot be predicted for the realisation's canopy.
pub fn realisation(
    setup: &ReachSetup<'_>,
    spec: &ReachMapSpec,
    index: usize,
) -> Result<Realisation> {
    let d = draw(spec, index);
    let (canopy, open_pos, height, heading) = realisation_opening(setup, &d, DVec2::ZERO)?;
    let nominal_sink = setup
        .canopy
        .straight_sink_rate(setup.canopy.reference_density);
    let sink_ratio = nominal_sink / canopy.straight_sink_rate(canopy.reference_density);
    let drift = setup.drift.drift(height) * sink_ratio
        + d.wind_bias * descent_time(setup.drift, height) * sink_ratio;
    let performance = canopy.performance(setup.wind.density(0.5 * height));
    let margin_height = spec.reserve * performance.tau_360();
    let flare = match setup.flare_height {
        Some(flare_height) => Some(
            flare::flare_from(
                &canopy,
                setup.wind.density(0.0),
                flare_height,
                setup.frame.final_heading,
                |h| setup.wind.wind(h) + d.wind_bias,
            )
            .ok_or_else(|| {
                invalid(
                    "canopy",
                    "the flare of a dispersed canopy cannot be predicted",
                )
            })?,
        ),
        None => None,
    };
    let (offset, plan_height) = flare::plan_from(flare.as_ref(), open_pos + drift, height);
    Ok(Realisation {
        offset,
        height,
        plan_height,
        psi: setup.frame.heading_to_planning(heading),
        performance,
        tau_budget: plan_height - margin_height,
    })
}

/// The planning-frame start of realisation `r` opening from `w` (the release point plus its
/// offset).
#[inline]
fn start_config(r: &Realisation, frame: &PlanningFrame, w: DVec2) -> Config {
    let p = frame.to_planning(w);
    Config {
        x: p.x,
        y: p.y,
        psi: r.psi,
    }
}

/// η of realisation `r` for a release at `point`.
#[inline]
pub fn margin(r: &Realisation, frame: &PlanningFrame, point: DVec2) -> f64 {
    let start = start_config(r, frame, point + r.offset);
    dubins::altitude_margin_for(&r.performance, start, r.plan_height).map_or(f64::NAN, |m| m.eta)
}

/// Whether realisation `r` reaches the target (η ≥ reserve) from a release at `point`.
#[inline]
pub fn reaches(r: &Realisation, frame: &PlanningFrame, point: DVec2) -> bool {
    let w = point + r.offset;
    if r.performance.glide_slope * w.length() > r.tau_budget {
        return false;
    }
    match dubins::altitude_margin_for(&r.performance, start_config(r, frame, w), r.plan_height) {
        Ok(m) => m.tau_min <= r.tau_budget,
        Err(_) => false,
    }
}

/// Share of `realisations` reaching the target from `point`.
pub fn probability(realisations: &[Realisation], frame: &PlanningFrame, point: DVec2) -> f64 {
    let hits = realisations
        .iter()
        .filter(|r| reaches(r, frame, point))
        .count();
    hits as f64 / realisations.len().max(1) as f64
}

/// A contour line piece (north, east) to (north, east).
pub type Segment = [DVec2; 2];

/// Marching squares: the pieces of the level set `values = level` of a grid of `n × n`
/// values (index `i_north * n + i_east`) at points `point(i_north, i_east)`, linear along cell
/// edges. Saddle cells take the pairing given by the cell-centre mean. NaN cells are skipped.
pub fn contour(
    values: &[f64],
    n: usize,
    level: f64,
    point: impl Fn(usize, usize) -> DVec2,
    out: &mut Vec<Segment>,
) {
    out.clear();
    if n < 2 || values.len() < n * n {
        return;
    }
    let at = |i: usize, j: usize| values[i * n + j];
    let cross = |(ia, ja): (usize, usize), (ib, jb): (usize, usize)| {
        let (va, vb) = (at(ia, ja), at(ib, jb));
        let t = ((level - va) / (vb - va)).clamp(0.0, 1.0);
        point(ia, ja) + (point(ib, jb) - point(ia, ja)) * t
    };
    for i in 0..n - 1 {
        for j in 0..n - 1 {
            // Corners counter-clockwise: 0 (i, j), 1 (i, j+1), 2 (i+1, j+1), 3 (i+1, j).
            let c = [(i, j), (i, j + 1), (i + 1, j + 1), (i + 1, j)];
            let v = c.map(|(a, b)| at(a, b));
            if v.iter().any(|x| x.is_nan()) {
                continue;
            }
            let above = v.map(|x| x >= level);
            // Edge k joins corner k and k+1.
            let crossing: [bool; 4] = core::array::from_fn(|k| above[k] != above[(k + 1) % 4]);
            let edge = |k: usize| cross(c[k], c[(k + 1) % 4]);
            let mut edges = [0usize; 4];
            let mut count = 0;
            for (k, &x) in crossing.iter().enumerate() {
                if x {
                    edges[count] = k;
                    count += 1;
                }
            }
            match count {
                2 => out.push([edge(edges[0]), edge(edges[1])]),
                4 => {
                    let centre_above = 0.25 * (v[0] + v[1] + v[2] + v[3]) >= level;
                    // Join so the centre's side stays connected.
                    if centre_above == above[0] {
                        out.push([edge(0), edge(1)]);
                        out.push([edge(2), edge(3)]);
                    } else {
                        out.push([edge(3), edge(0)]);
                        out.push([edge(1), edge(2)]);
                    }
                }
                _ => {}
            }
        }
    }
}
