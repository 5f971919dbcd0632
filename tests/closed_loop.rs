//! Closed-loop acceptance (issue 5): whole drops through `api::simulate` with the paper guidance
//! (`guidance::select::Guidance`) on the 6-DOF-free truth model of `sim::drop::fly`. Measured
//! figures are printed (`-- --nocapture`).

mod common;
use common::soundings_dir;
#[path = "common/goldens.rs"]
mod goldens;

use glam::DVec2;
use parafoil_planner::api::{self, FlightOutput, Prepared};
use parafoil_planner::scenario::canopy::Preset;
use parafoil_planner::scenario::wind_source::WindSource;
use parafoil_planner::scenario::Scenario;

fn scenario(preset: Preset, wind: WindSource) -> Scenario {
    let json = format!(
        r#"{{ "canopy": {{ "preset": "{}" }}, "wind": {{ "kind": "constant", "from_deg": 0,
        "speed_mps": 0 }}, "final_heading_deg": 0 }}"#,
        preset.id()
    );
    let mut s = Scenario::from_json(&json).unwrap();
    s.wind = wind;
    s
}

/// Places the release so that, in the wind-fixed planning frame, the canopy starts at `planning`
/// heading `heading_deg` (ground) with altitude margin `eta`: h = τ_min + η τ_360 (iterated twice
/// because the planning density depends on h, and the drift on h).
fn place_release(mut s: Scenario, planning: DVec2, heading_deg: f64, eta: f64) -> Prepared {
    s.release.heading_deg = heading_deg;
    s.release.altitude_agl_m = 1000.0;
    for _ in 0..3 {
        let p = Prepared::new(s.clone()).unwrap();
        let h = s.release.altitude_agl_m;
        let ground = p.drift.to_ground(p.frame.to_ground(planning), h);
        s.release.north_m = ground.x;
        s.release.east_m = ground.y;
        let p = Prepared::new(s.clone()).unwrap();
        let out = api::plan(&p).unwrap();
        s.release.altitude_agl_m = (out.tau_min_m + eta * out.tau_360_m).clamp(50.0, 14_000.0);
    }
    Prepared::new(s).unwrap()
}

fn otx_sounding() -> WindSource {
    let text = std::fs::read_to_string(soundings_dir().join("uwyo-otx-2021021112.html")).unwrap();
    WindSource::Sounding {
        text,
        pick: None,
        ground_elevation_m: None,
        station: None,
        time: None,
    }
}

fn assert_finite(out: &FlightOutput) {
    for (name, series) in out.series() {
        for (i, v) in series.iter().enumerate() {
            // η is not defined in the final approach and flare (the guidance reports NaN there
            // by design: no plan is made any more).
            if name == "altitude_margin" && out.phase[i] >= 4 {
                continue;
            }
            assert!(v.is_finite(), "{name}[{i}] = {v}");
        }
    }
    for v in [
        out.landing_north_m,
        out.landing_east_m,
        out.miss_m,
        out.final_heading_deg,
        out.heading_error_deg,
        out.touchdown_horizontal_mps,
        out.touchdown_vertical_mps,
        out.flight_time_s,
    ] {
        assert!(v.is_finite());
    }
}

/// Issue 5: every preset lands within 1 m with under 5° of heading error. Measured (calm / OTX
/// sounding, η = 3) with `adaptive`'s landing flare (session 14): Parafoil 1 0.23 / 0.12 m,
/// Parafoil 2 0.28 / 0.15 m, Snowflake 0.06 / 0.09 m, X-38 0.29 / 0.34 m; the worst over
/// η = 1.5, 3, 4.5 is X-38 at η = 1.5 (0.37 / 0.64 m); heading errors ≤ 1.9°. (Without the
/// flare: at most 0.30 m and 0.4°; the float has no along-track control but its timing.)
const MISS_BOUND_M: f64 = 1.0;

fn nominal_drops(wind: impl Fn() -> WindSource, label: &str) -> Vec<(Preset, f64, f64, f64)> {
    let mut rows = Vec::new();
    for (preset, target_eta) in Preset::ALL
        .into_iter()
        .flat_map(|p| [1.5, 3.0, 4.5].map(|e| (p, e)))
    {
        let p = place_release(
            scenario(preset, wind()),
            DVec2::new(-300.0, -200.0),
            45.0,
            target_eta,
        );
        let out = api::simulate(&p).unwrap();
        assert_finite(&out);
        let eta = out.initial_plan.as_ref().unwrap().altitude_margin;
        println!(
            "{label}: {:<10} h0 {:>7.1} m, η {:.2}, miss {:.3} m, heading error {:.3}°, {} plans",
            preset.id(),
            p.scenario.release.altitude_agl_m,
            eta,
            out.miss_m,
            out.heading_error_deg,
            out.plans.len()
        );
        assert!(eta > 1.0 && eta <= 5.0, "{label} {}: η {eta}", preset.id());
        rows.push((preset, eta, out.miss_m, out.heading_error_deg));
    }
    rows
}

#[test]
fn nominal_drop_of_each_preset_lands_on_target_in_calm_air() {
    let calm = || WindSource::Constant {
        from_deg: 0.0,
        speed_mps: 0.0,
        ground_elevation_m: None,
    };
    for (preset, _, miss, head) in nominal_drops(calm, "calm") {
        assert!(miss < MISS_BOUND_M, "{}: miss {miss} m", preset.id());
        assert!(head < 5.0, "{}: heading error {head}°", preset.id());
    }
}

#[test]
fn nominal_drop_of_each_preset_lands_on_target_in_a_real_sounding() {
    for (preset, _, miss, head) in nominal_drops(otx_sounding, "OTX 2021-02-11 12Z") {
        assert!(miss < MISS_BOUND_M, "{}: miss {miss} m", preset.id());
        assert!(head < 5.0, "{}: heading error {head}°", preset.id());
    }
}

#[test]
fn wind_stronger_than_the_airspeed_completes_without_nan() {
    let json = r#"{
        "canopy": { "preset": "parafoil-1" },
        "wind": { "kind": "table", "levels": [
            { "height_agl_m": 0, "from_deg": 270, "speed_mps": 4 },
            { "height_agl_m": 300, "from_deg": 270, "speed_mps": 8 },
            { "height_agl_m": 500, "from_deg": 270, "speed_mps": 15 },
            { "height_agl_m": 2000, "from_deg": 270, "speed_mps": 15 } ] },
        "release": { "north_m": 0, "east_m": -1500, "altitude_agl_m": 1200, "heading_deg": 90 },
        "seed": 3
    }"#;
    let p = Prepared::from_json(json).unwrap();
    assert!(p.wind.max_speed() > p.canopy.airspeed);
    let out = api::simulate(&p).unwrap();
    assert_finite(&out);
    let plan = out.initial_plan.as_ref().unwrap();
    println!(
        "15 m/s aloft (> V0 = {:.2} m/s): initial plan {} η {:.2} reachable {}; miss {:.2} m, \
         heading error {:.2}°, {} plans, flight {:.1} s",
        p.canopy.airspeed,
        plan.kind,
        plan.altitude_margin,
        plan.reachable,
        out.miss_m,
        out.heading_error_deg,
        out.plans.len(),
        out.flight_time_s
    );
    assert!(out.flight_time_s > 0.0 && out.height_agl_m.last().copied() == Some(0.0));
}

/// A long drop (1500 m) with the paper's wind error on: the tracking errors the guidance sees.
fn long_drop(longitudinal: bool, seed: u64) -> FlightOutput {
    let mut s = scenario(
        Preset::Parafoil1,
        WindSource::Constant {
            from_deg: 270.0,
            speed_mps: 5.0,
            ground_elevation_m: None,
        },
    );
    s.final_heading_deg = None;
    s.release.north_m = -400.0;
    s.release.east_m = -300.0;
    s.release.altitude_agl_m = 1500.0;
    s.release.heading_deg = 120.0;
    s.errors.wind_error_fraction = 0.2;
    s.longitudinal_control = longitudinal;
    s.seed = seed;
    api::simulate(&Prepared::new(s).unwrap()).unwrap()
}

fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for x in v {
        sum += x * x;
        n += 1;
    }
    libm::sqrt(sum / n.max(1) as f64)
}

/// Rows while a plan is being tracked (not the final approach or flare).
fn tracked(out: &FlightOutput) -> impl Iterator<Item = usize> + '_ {
    (0..out.t_s.len()).filter(|&i| out.phase[i] < 4)
}

#[test]
fn tracking_error_is_bounded_and_longitudinal_control_shrinks_along_track_error() {
    let mut rms_on_all = 0.0;
    let mut rms_off_all = 0.0;
    // Six seeds: seed 6 is the drop in which the performance estimate once read the first
    // plan's brake swing as a 7 % sink error (127 m off the reference; `PERFORMANCE_LEARNING_S`).
    for seed in 1..=6 {
        let on = long_drop(true, seed);
        let off = long_drop(false, seed);
        assert_finite(&on);
        assert_finite(&off);
        let max_cross = tracked(&on)
            .map(|i| on.cross_track_m[i].abs())
            .fold(0.0, f64::max);
        let rms_on = rms(tracked(&on).map(|i| on.along_track_m[i]));
        let rms_off = rms(tracked(&off).map(|i| off.along_track_m[i]));
        println!(
            "1500 m, wind error 0.2 V0, seed {seed}: max |cross-track| {max_cross:.2} m, \
             RMS along-track with/without longitudinal control {rms_on:.2} / {rms_off:.2} m, \
             misses {:.2} / {:.2} m, plans {} / {}",
            on.miss_m,
            off.miss_m,
            on.plans.len(),
            off.plans.len()
        );
        // The bound: the replanning threshold plus what the booked wind error (issue 19's
        // whole-descent booking, which follows the estimate no faster than V0 moves it) can add
        // before the next plan at the 0.2 Hz rate limit. Measured: 47.9, 32.2, 29.1, 33.4, 37.9
        // and 26.0 m (seeds 1–6; 38.6, 33.7, 29.1, 32.9, 31.0 and 26.3 m without
        // `cross_track_rate_blend`, whose lower eq.-102 damping lets the first minute's
        // cross-track error run further before the filter finds the wind error; 35.8 and 34.0 m
        // for seeds 1 and 2 without `performance_estimate` too); 241 m (seed 1) when the booking
        // followed the estimate at once; under 25 m with the booking capped at τ_360's descent
        // (`wind_error_full_horizon` off).
        let airspeed = Preset::Parafoil1.canopy().airspeed;
        let bound = 10.0 + airspeed / 0.2;
        assert!(
            max_cross < bound,
            "seed {seed}: max cross-track {max_cross} ≥ {bound}"
        );
        rms_on_all += rms_on;
        rms_off_all += rms_off;
    }
    assert!(
        rms_on_all < rms_off_all,
        "along-track RMS with longitudinal control {rms_on_all} ≥ without {rms_off_all}"
    );
}

#[test]
fn same_scenario_and_seed_give_bit_identical_flights() {
    let a = long_drop(true, 5);
    let b = long_drop(true, 5);
    assert_eq!(a.hash, b.hash);
    assert_eq!(a.t_s.len(), b.t_s.len());
    assert!(a
        .north_m
        .iter()
        .zip(&b.north_m)
        .all(|(x, y)| x.to_bits() == y.to_bits()));
    assert_ne!(a.hash, long_drop(true, 6).hash);
}

/// The golden flight of tests/data/goldens.json (P1 from 600 m, 5 m/s wind, navigation errors
/// and the wind error on, seed 7): its hash, which tests/wasm.rs asserts in wasm too.
/// `scripts/update-goldens.sh` reads the line printed here.
#[test]
fn golden_flight_hash() {
    let out = api::simulate(&Prepared::from_json(&goldens::flight_scenario()).unwrap()).unwrap();
    println!("golden flight: hash {} miss {:.3} m", out.hash, out.miss_m);
    assert_eq!(out.hash, goldens::flight_hash());
}

/// Out of reach with the final heading, within reach without it: Parafoil 2 in calm air, 300 m
/// short of the target and flying at it at 300 m, told to land heading south (behind it). The
/// paper's rule homes (η < 0) and overflies (338.6 m miss with the earlier rule, which tried one
/// candidate heading once); the guidance gives the final heading up, plans a path that burns the
/// spare height and keeps the target (see the test for how near, by relaxation order).
#[test]
fn out_of_reach_final_heading_is_given_up_and_the_target_kept() {
    let mut s = scenario(
        Preset::Parafoil2,
        WindSource::Constant {
            from_deg: 0.0,
            speed_mps: 0.0,
            ground_elevation_m: None,
        },
    );
    s.final_heading_deg = Some(180.0);
    s.release.north_m = -300.0;
    s.release.east_m = 0.0;
    s.release.heading_deg = 0.0;
    s.release.altitude_agl_m = 300.0;
    // `cross_track_rate_blend` (session 12) flies this calm-air drop at eq. 102's lower damping
    // (ζ 0.58 for Parafoil 2, the filter finding no error): 39.6 and 30.2 m off for the two
    // orders below, within R_min but not what the relaxation alone does; it is held off here as
    // the replay tests of tests/experiment_options.rs hold later switches off (its P2 cost is in
    // the README's ablation).
    s.guidance_options.cross_track_rate_blend = Some(false);
    // `short_dubins_approach` and `late_plan_hold` (session 13) are held off likewise: they
    // replace homing plans, and the relaxation of a homing plan is what this test is about.
    s.guidance_options.short_dubins_approach = Some(false);
    s.guidance_options.late_plan_hold = Some(false);
    // `landing_flare` (session 14) likewise: its plans end at the flare height, short of the
    // target by the float, which moves this drop's margins.
    s.guidance_options.landing_flare = Some(false);
    // `landing_fence_radius_budget` (session 16) likewise: its wider budget lets the fence turn
    // this drop's last seconds toward the required heading (most-η order 7.8 → 17.5 m, 56° off;
    // nearest 24.4 → 31.8 m, 43° off), which is not the relaxation's doing.
    s.guidance_options.landing_fence_radius_budget = Some(false);
    // `stretched_dubins_fallback` (session 16) is left on: it changes nothing here (24.4 and
    // 7.8 m, as before it).
    let p = Prepared::new(s).unwrap();
    let first = api::plan(&p).unwrap();
    let out = api::simulate(&p).unwrap();
    assert_finite(&out);
    let kinds: Vec<&str> = out.plans.iter().map(|p| p.kind).collect();
    println!(
        "P2 300 m short at 300 m, final heading south: first plan {} (η {:.2}), plans {kinds:?} (η {:?}), miss {:.1} m, {:.0}° off",
        first.kind,
        first.altitude_margin,
        out.plans.iter().map(|p| p.altitude_margin).collect::<Vec<_>>(),
        out.miss_m,
        out.heading_error_deg
    );
    assert_eq!(first.kind, "homing");
    assert!(first.altitude_margin < 0.0);
    assert!(kinds.iter().any(|k| *k != "homing"), "{kinds:?}");
    // `adaptive` relaxes to the reachable heading nearest the required one
    // (`relaxation_nearest_heading`): here a plan with η 0.06 that the flight cannot hold, so it
    // lands 24.4 m off (44° off the heading), within R_min (97 m); taking the heading with most
    // η (η 0.47), the switch off, lands 7.8 m off (50°; 2.0 m and 60° before session 9's
    // minimum-control-energy grid change). The experiment's cells favour the nearest heading
    // (README, "Issue 19"); this drop is a counter-example on the miss.
    assert!(
        out.miss_m < p.canopy.min_turn_radius(),
        "miss {:.1} m",
        out.miss_m
    );
    let mut s = p.scenario.clone();
    s.guidance_options.relaxation_nearest_heading = Some(false);
    let most_eta = api::simulate(&Prepared::new(s).unwrap()).unwrap();
    println!(
        "with the most-η heading: miss {:.1} m, {:.0}° off, plans η {:?}",
        most_eta.miss_m,
        most_eta.heading_error_deg,
        most_eta
            .plans
            .iter()
            .map(|p| p.altitude_margin)
            .collect::<Vec<_>>()
    );
    assert!(most_eta.miss_m < 10.0, "miss {:.1} m", most_eta.miss_m);
}
