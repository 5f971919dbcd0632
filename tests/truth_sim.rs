//! Truth simulation: equilibrium, convergence of the RK4 integration, touchdown location, wind
//! stronger than the airspeed, determinism, validation.

use glam::DVec2;
use parafoil_planner::frames::{deg_to_rad, heading_from_deg, wind_toward};
use parafoil_planner::guidance::baseline::DirectHoming;
use parafoil_planner::guidance::{Command, GuidanceLaw, GuidanceStatus, Navigation, Phase};
use parafoil_planner::scenario::canopy::Preset;
use parafoil_planner::sim::drop::{flight_hash, fly, DropSetup, FlightRecord};
use parafoil_planner::sim::navigation::NavigationErrorConfig;
use parafoil_planner::sim::truth::{Controls, TruthFactors, TruthModel, DEFAULT_STEP};
use parafoil_planner::sim::wind_error::{Gaussian, TruthWind, WindError, WindErrorConfig};
use parafoil_planner::wind::profile::{WindLevel, WindProfile};
use rand_chacha::ChaCha8Rng;
use rand_core::SeedableRng;

/// A law that holds one command.
struct Hold(Command);

impl GuidanceLaw for Hold {
    fn update(&mut self, _nav: &Navigation) -> Command {
        self.0
    }
    fn status(&self) -> GuidanceStatus {
        GuidanceStatus {
            phase: Phase::Homing,
            altitude_margin: f64::NAN,
            along_track_error: f64::NAN,
            cross_track_error: f64::NAN,
        }
    }
}

fn p1_setup(wind: WindProfile, release: DVec2, heading_deg: f64) -> DropSetup {
    DropSetup::nominal(
        Preset::Parafoil1.canopy(),
        wind,
        release,
        600.0,
        heading_from_deg(heading_deg),
    )
}

#[test]
fn straight_glide_covers_height_times_glide_ratio() {
    let setup = p1_setup(WindProfile::calm(), DVec2::ZERO, 90.0);
    let mut record = FlightRecord::new();
    let out = fly(&setup, &mut Hold(Command::default()), &mut record).unwrap();
    // γ stays near γ_G while V follows the density (eq. 20): distance ≈ h · L/D. The lag of V
    // behind the rising density (a slow phugoid) flattens the path slightly: +0.6 m here.
    let range = 600.0 * setup.canopy.glide_ratio;
    assert!(
        (out.landing.y - range).abs() < 1.0,
        "{:?} vs {range}",
        out.landing
    );
    assert!(out.landing.x.abs() < 1e-9);
    assert!((out.final_heading - heading_from_deg(90.0)).abs() < 1e-12);
    let sink = 9.27 * libm::sin(deg_to_rad(25.2));
    assert!((out.touchdown_vertical_speed - sink).abs() < 0.02);
    // Constant wind only adds its drift over the flight time.
    let wind = WindProfile::constant(0.0, 5.0, 0.0).unwrap();
    let windy = fly(
        &p1_setup(wind, DVec2::ZERO, 90.0),
        &mut Hold(Command::default()),
        &mut record,
    )
    .unwrap();
    assert!((windy.landing.x + 5.0 * windy.flight_time).abs() < 1e-6);
    assert!((windy.landing.y - out.landing.y).abs() < 1e-6);
    assert!((windy.flight_time - out.flight_time).abs() < 1e-9);
}

#[test]
fn touchdown_is_interpolated_to_zero_height() {
    let setup = p1_setup(WindProfile::calm(), DVec2::new(-800.0, 300.0), 0.0);
    let mut record = FlightRecord::new();
    let law = &mut DirectHoming::new(&setup.canopy, &setup.wind);
    let out = fly(&setup, law, &mut record).unwrap();
    let n = record.len();
    assert_eq!(record.height[n - 1], 0.0);
    assert!(record.height[n - 2] > 0.0);
    let dt = record.t[n - 1] - record.t[n - 2];
    assert!(dt > 0.0 && dt <= 0.1 + 1e-12);
    // Neither a guidance time nor an integration-step time.
    assert!((out.flight_time / 0.05 - libm::round(out.flight_time / 0.05)).abs() > 1e-6);
    assert_eq!(out.flight_time, record.t[n - 1]);
    assert_eq!(out.guidance_cycles, n - 1);
}

/// Open-loop flight with piecewise-constant commands switching on multiples of 0.1 s, constant
/// wind plus a wind error (1 s knots): the right-hand side is smooth between knots, so RK4 must
/// show fourth-order convergence of the landing point.
fn open_loop_landing(dt: f64) -> DVec2 {
    let canopy = Preset::Parafoil1.canopy();
    let model = TruthModel::new(
        &canopy,
        &TruthFactors {
            mass_factor: 1.1,
            lift_factor: 0.97,
            drag_factor: 1.04,
        },
    )
    .unwrap();
    let env = TruthWind::new(
        WindProfile::constant(300.0, 4.0, 0.0).unwrap(),
        WindError::new(
            &WindErrorConfig::paper(),
            canopy.airspeed,
            400.0,
            &mut Gaussian::new(ChaCha8Rng::seed_from_u64(5)),
        )
        .unwrap(),
        400.0,
    )
    .unwrap();
    let mut s = model.equilibrium(env.density(400.0), 0.0, 0.0, 400.0, 1.0);
    let mut t = 0.0;
    let mut k = 0usize;
    loop {
        let c = Controls {
            bank: if t < 20.0 - 1e-9 {
                deg_to_rad(20.0)
            } else {
                deg_to_rad(5.0)
            },
            brake_increment: if t < 10.0 - 1e-9 { 0.0 } else { 0.1 },
        };
        let step = model.rk4_step(&s, &c, &env, t, dt);
        let next = step.end;
        if next.height <= 0.0 {
            let (td, _) = model.touchdown(&step, &c, &env);
            return td.position();
        }
        s = next;
        k += 1;
        t = k as f64 * dt;
    }
}

#[test]
fn rk4_converges_at_fourth_order() {
    let steps = [0.1, 0.05, 0.025, 0.0125];
    let p: Vec<DVec2> = steps.iter().map(|&dt| open_loop_landing(dt)).collect();
    let e: Vec<f64> = p.windows(2).map(|w| (w[0] - w[1]).length()).collect();
    eprintln!("landing differences per halving: {e:?}");
    // At the default step the landing point is converged to well under a millimetre.
    assert!(e[1] < 1e-3, "{e:?}");
    for w in e.windows(2) {
        let ratio = w[0] / w[1];
        assert!((10.0..26.0).contains(&ratio), "ratio {ratio}, {e:?}");
    }
}

/// Closed loop (homing, 10 Hz, rate limits active) from out of reach, so the flight does not end
/// in pursuit loops over the target, which amplify any difference.
#[test]
fn closed_loop_step_halving_changes_little() {
    let wind = WindProfile::new(
        vec![
            WindLevel {
                height_agl: 0.0,
                toward: wind_toward(250.0, 3.0),
            },
            WindLevel {
                height_agl: 400.0,
                toward: wind_toward(290.0, 8.0),
            },
        ],
        vec![],
        0.0,
    )
    .unwrap();
    let mut setup = p1_setup(wind, DVec2::new(1400.0, -700.0), 200.0);
    setup.wind_error = WindErrorConfig::paper();
    let mut record = FlightRecord::new();
    let mut landings = Vec::new();
    for step in [DEFAULT_STEP, 0.5 * DEFAULT_STEP] {
        setup.max_step = step;
        let mut law = DirectHoming::new(&setup.canopy, &setup.wind);
        landings.push(fly(&setup, &mut law, &mut record).unwrap().landing);
    }
    let d = (landings[0] - landings[1]).length();
    eprintln!("closed loop, default step vs half: {d} m");
    // Rate-limit and ψ̇-limit switchings inside a step lower the order locally; still sub-centimetre
    // (8 mm from 0.1 s to 0.05 s, 0.06 mm from 0.05 s to 0.025 s when measured).
    assert!(d < 0.02, "{d}");
}

/// Wind stronger than the airspeed (9.27 m/s) between 200 and 450 m.
fn gale() -> WindProfile {
    let lvl = |h: f64, from: f64, s: f64| WindLevel {
        height_agl: h,
        toward: wind_toward(from, s),
    };
    WindProfile::new(
        vec![
            lvl(0.0, 270.0, 4.0),
            lvl(200.0, 280.0, 14.0),
            lvl(450.0, 300.0, 15.0),
            lvl(600.0, 300.0, 6.0),
        ],
        vec![],
        0.0,
    )
    .unwrap()
}

#[test]
fn wind_stronger_than_airspeed_works() {
    let mut setup = p1_setup(gale(), DVec2::new(300.0, -600.0), 45.0);
    setup.wind_error = WindErrorConfig::paper();
    setup.navigation = NavigationErrorConfig::table3();
    let mut record = FlightRecord::new();
    let mut law = DirectHoming::new(&setup.canopy, &setup.wind);
    let out = fly(&setup, &mut law, &mut record).unwrap();
    assert!(out.landing.is_finite() && out.miss_distance.is_finite());
    assert!(out.touchdown_ground_speed.is_finite() && out.flight_time > 100.0);
    for v in [&record.north, &record.east, &record.height, &record.bank] {
        assert!(v.iter().all(|x| x.is_finite()));
    }
    // Blown backwards somewhere: ground speed opposite the heading while the gale blows.
    let backwards = record
        .north
        .windows(2)
        .zip(record.east.windows(2))
        .zip(&record.heading)
        .any(|((n, e), &psi)| {
            let v = DVec2::new(n[1] - n[0], e[1] - e[0]);
            v.dot(DVec2::new(libm::cos(psi), libm::sin(psi))) < 0.0
        });
    assert!(backwards);
}

#[test]
fn same_seed_same_flight() {
    let mut setup = p1_setup(gale(), DVec2::new(-300.0, 200.0), 123.0);
    setup.wind_error = WindErrorConfig {
        gust_sigma_mps: 0.8,
        ..WindErrorConfig::paper()
    };
    setup.navigation = NavigationErrorConfig::table3();
    setup.dispersions = TruthFactors {
        mass_factor: 0.93,
        lift_factor: 1.02,
        drag_factor: 0.98,
    };
    setup.seed = 42;
    let mut hashes = Vec::new();
    let mut record = FlightRecord::new();
    for seed in [42, 42, 43] {
        setup.seed = seed;
        let mut law = DirectHoming::new(&setup.canopy, &setup.wind);
        let out = fly(&setup, &mut law, &mut record).unwrap();
        hashes.push(flight_hash(&record, &out));
    }
    assert_eq!(hashes[0], hashes[1]);
    assert_ne!(hashes[0], hashes[2]);
}

#[test]
fn record_capacity_is_reused_and_sized_once() {
    let setup = p1_setup(WindProfile::calm(), DVec2::new(500.0, 500.0), 0.0);
    let mut record = FlightRecord::new();
    let mut law = DirectHoming::new(&setup.canopy, &setup.wind);
    fly(&setup, &mut law, &mut record).unwrap();
    let cap = record.capacity();
    assert!(cap >= record.len());
    // Every column was reserved up front: none grew past the first reservation.
    assert_eq!(record.north.capacity(), cap);
    let mut law = DirectHoming::new(&setup.canopy, &setup.wind);
    fly(&setup, &mut law, &mut record).unwrap();
    assert_eq!(record.capacity(), cap);
    record.clear();
    assert!(record.is_empty() && record.capacity() == cap);
}

#[test]
fn longitudinal_off_forces_trim() {
    let mut setup = p1_setup(WindProfile::calm(), DVec2::ZERO, 0.0);
    let hold = Command {
        bank: 0.0,
        longitudinal: 0.2,
    };
    let mut record = FlightRecord::new();
    let braked = fly(&setup, &mut Hold(hold), &mut record).unwrap();
    assert!(record.brake_increment.iter().any(|&e| e > 0.19));
    setup.longitudinal_control = false;
    let trim = fly(&setup, &mut Hold(hold), &mut record).unwrap();
    assert!(record.brake_increment.iter().all(|&e| e == 0.0));
    // More brake flattens the glide (L/D 2.9 at 90 % brake): it flies further.
    assert!(
        braked.landing.x > trim.landing.x + 300.0,
        "{braked:?} {trim:?}"
    );
}

#[test]
fn bad_inputs_are_named() {
    let mut record = FlightRecord::new();
    let base = p1_setup(WindProfile::calm(), DVec2::ZERO, 0.0);
    let cases: Vec<(DropSetup, &str)> = vec![
        (
            DropSetup {
                release_height: f64::NAN,
                ..base.clone()
            },
            "drop.release_height_m",
        ),
        (
            DropSetup {
                guidance_rate_hz: 0.0,
                ..base.clone()
            },
            "drop.guidance_rate_hz",
        ),
        (
            DropSetup {
                dispersions: TruthFactors {
                    mass_factor: f64::INFINITY,
                    ..TruthFactors::default()
                },
                ..base.clone()
            },
            "drop.dispersions.mass_factor",
        ),
        (
            DropSetup {
                navigation: NavigationErrorConfig {
                    altitude_correlation_time_s: 0.0,
                    ..NavigationErrorConfig::table3()
                },
                ..base.clone()
            },
            "drop.navigation.altitude_correlation_time_s",
        ),
        (
            DropSetup {
                max_flight_time: Some(10.0),
                ..base.clone()
            },
            "drop.max_flight_time_s",
        ),
    ];
    for (setup, field) in cases {
        let e = fly(&setup, &mut Hold(Command::default()), &mut record).unwrap_err();
        assert!(e.to_string().contains(field), "{e} (wanted {field})");
    }
    let nan = Command {
        bank: f64::NAN,
        longitudinal: 0.0,
    };
    let e = fly(&base, &mut Hold(nan), &mut record).unwrap_err();
    assert!(e.to_string().contains("non-finite-command"), "{e}");
}

/// A law that alternates between two commands, cycle by cycle.
struct Alternate(Command, Command, usize);

impl GuidanceLaw for Alternate {
    fn update(&mut self, _nav: &Navigation) -> Command {
        self.2 += 1;
        if self.2 % 2 == 1 {
            self.0
        } else {
            self.1
        }
    }
    fn status(&self) -> GuidanceStatus {
        Hold(self.0).status()
    }
}

#[test]
fn control_travel_sums_the_commands_changes() {
    let setup = p1_setup(WindProfile::calm(), DVec2::ZERO, 0.0);
    let mut record = FlightRecord::new();
    // A held command moves the controls once, at release: from wings level and no brake.
    let hold = Command {
        bank: 0.2,
        longitudinal: 0.1,
    };
    let held = fly(&setup, &mut Hold(hold), &mut record).unwrap();
    assert_eq!(held.bank_travel, 0.2);
    assert_eq!(held.brake_travel, 0.1);
    // Alternating every cycle, it moves by the difference each cycle after the first.
    let other = Command {
        bank: -0.1,
        longitudinal: 0.0,
    };
    let out = fly(&setup, &mut Alternate(hold, other, 0), &mut record).unwrap();
    let changes = (out.guidance_cycles - 1) as f64;
    assert!((out.bank_travel - (0.2 + 0.3 * changes)).abs() < 1e-9 * changes);
    assert!((out.brake_travel - (0.1 + 0.1 * changes)).abs() < 1e-9 * changes);
    // What counts is what the actuators get: clamped commands, and no brake without
    // longitudinal control.
    let mut lateral = setup.clone();
    lateral.longitudinal_control = false;
    let wild = Command {
        bank: 10.0,
        longitudinal: 5.0,
    };
    let clamped = fly(&lateral, &mut Hold(wild), &mut record).unwrap();
    assert!(
        clamped.bank_travel < core::f64::consts::FRAC_PI_2,
        "{}",
        clamped.bank_travel
    );
    assert_eq!(clamped.brake_travel, 0.0);
}
