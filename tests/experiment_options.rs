//! The paper experiment's options for ablations (issue 19): `cases` picks cells, and
//! `guidance_options` reach every cell's guidance; `Campaign::replay` flies one run of a cell
//! again, as the cell flew it. Built-in synthetic winds, a few drops per cell.

mod common;

use parafoil_planner::experiment::{self, parse_cases, ExperimentOptions, CASES};
use parafoil_planner::guidance::variant::Additions;
use parafoil_planner::guidance::Phase;
use parafoil_planner::montecarlo::RunResult;
use parafoil_planner::scenario::canopy::Preset;
use parafoil_planner::scenario::{GuidanceKind, GuidanceOptions};
use parafoil_planner::sim::drop::FlightRecord;

fn options(
    guidances: Vec<GuidanceKind>,
    cases: &[&str],
    switches: GuidanceOptions,
) -> ExperimentOptions {
    ExperimentOptions {
        runs: 3,
        seed: 5,
        guidances,
        cases: cases.iter().map(|c| c.to_string()).collect(),
        guidance_options: switches,
        ..Default::default()
    }
}

fn landings(o: &ExperimentOptions) -> Vec<(String, Vec<RunResult>)> {
    let winds = experiment::synthetic_winds();
    experiment::run(&winds, o, 1, &mut |_, _| {})
        .unwrap()
        .cells
        .into_iter()
        .map(|c| (c.key, c.landings))
        .collect()
}

fn same_bits(a: &[RunResult], b: &[RunResult]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| {
            x.north_m.to_bits() == y.north_m.to_bits() && x.east_m.to_bits() == y.east_m.to_bits()
        })
}

#[test]
fn cases_pick_the_cells_and_unknown_ones_are_named() {
    let cells = landings(&options(
        vec![GuidanceKind::Adaptive],
        &["p1-wind"],
        Default::default(),
    ));
    let keys: Vec<&str> = cells.iter().map(|(k, _)| k.as_str()).collect();
    assert_eq!(
        keys,
        [
            "p1-wind/lateral-longitudinal/adaptive",
            "p1-wind/lateral/adaptive"
        ]
    );
    assert_eq!(
        parse_cases("p2-all, p1-wind,p2-all").unwrap(),
        ["p2-all", "p1-wind"]
    );
    let e = parse_cases("p1-wind,p3").unwrap_err().to_string();
    assert!(
        e.contains("--cases") && e.contains("\"p3\"") && e.contains("p1-aero"),
        "{e}"
    );
    assert!(parse_cases(" , ").is_err());
    assert_eq!(CASES.len(), 6);
}

#[test]
fn an_unknown_case_among_known_ones_is_named_by_the_library_too() {
    let o = options(
        vec![GuidanceKind::Adaptive],
        &["p1-wind", "p3"],
        Default::default(),
    );
    let e = experiment::run(&experiment::synthetic_winds(), &o, 1, &mut |_, _| {})
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("cases") && e.contains("\"p3\"") && e.contains("p1-aero"),
        "{e}"
    );
}

#[test]
fn guidance_options_reach_every_cell() {
    // `adaptive` with every switch off flies `paper`'s drops bit for bit; one new switch off
    // changes the drops with wind error.
    let mut all_off = GuidanceOptions::default();
    for name in Additions::NAMES {
        all_off.set(name, false).unwrap();
    }
    let paper = landings(&options(
        vec![GuidanceKind::Paper],
        &["p1-wind"],
        Default::default(),
    ));
    let off = landings(&options(
        vec![GuidanceKind::Adaptive],
        &["p1-wind"],
        all_off,
    ));
    let adaptive = landings(&options(
        vec![GuidanceKind::Adaptive],
        &["p1-wind"],
        Default::default(),
    ));
    let mut no_kalman = GuidanceOptions::default();
    no_kalman.set("wind_error_kalman", false).unwrap();
    let without = landings(&options(
        vec![GuidanceKind::Adaptive],
        &["p1-wind"],
        no_kalman,
    ));
    for i in 0..2 {
        assert!(same_bits(&paper[i].1, &off[i].1), "{}", paper[i].0);
        assert!(!same_bits(&adaptive[i].1, &paper[i].1), "{}", paper[i].0);
        assert!(!same_bits(&adaptive[i].1, &without[i].1), "{}", paper[i].0);
    }
}

#[test]
fn replay_flies_a_run_as_the_campaign_flew_it() {
    let o = options(
        vec![GuidanceKind::Adaptive],
        &["p1-all"],
        Default::default(),
    );
    let winds = experiment::synthetic_winds();
    let case = CASES.iter().find(|c| c.id == "p1-all").unwrap();
    let mut c = experiment::case_campaign(case, &winds, &o, true, GuidanceKind::Adaptive).unwrap();
    c.step(3);
    let mut record = FlightRecord::new();
    for run in 0..3 {
        let again = c.replay(run, &mut record).unwrap();
        let flown = &c.results()[run];
        assert_eq!(again.north_m.to_bits(), flown.north_m.to_bits());
        assert_eq!(again.wind_index, flown.wind_index);
        // The record is the flight: it ends on the ground at the landing point.
        assert_eq!(
            record.north.last().copied().map(f64::to_bits),
            Some(flown.north_m.to_bits())
        );
        assert!(record.height.last().is_some_and(|h| *h <= 1e-6));
    }
    let e = c.replay(3, &mut record).unwrap_err().to_string();
    assert!(e.contains("run") && e.contains("below 3"), "{e}");
}

/// Runs `runs` replayed in campaigns `a` and `b`, printed side by side under `labels` (heading
/// error, touchdown ground speed, miss): (run, result in `a`, result in `b`).
fn replay_pairs(
    a: &parafoil_planner::montecarlo::Campaign,
    b: &parafoil_planner::montecarlo::Campaign,
    runs: &[usize],
    labels: [&str; 2],
) -> Vec<(usize, RunResult, RunResult)> {
    let mut record = FlightRecord::new();
    let mut pairs = Vec::new();
    for &run in runs {
        let x = a.replay(run, &mut record).unwrap();
        let y = b.replay(run, &mut record).unwrap();
        let show = |r: &RunResult| {
            format!(
                "{:.1}° {:.1} m/s {:.1} m",
                r.heading_error_deg, r.touchdown_horizontal_mps, r.miss_m
            )
        };
        println!(
            "run {run}: {} {}; {} {}",
            labels[0],
            show(&x),
            labels[1],
            show(&y)
        );
        pairs.push((run, x, y));
    }
    pairs
}

/// The experiment's cell `case` (1,000 drops, seed 1, `adaptive`) with the switch `switch` set to
/// `on`.
fn seed_1_cell(
    winds: &[parafoil_planner::wind::profile::WindProfile],
    case: &str,
    longitudinal: bool,
    switch: &str,
    on: bool,
) -> parafoil_planner::montecarlo::Campaign {
    seed_1_cell_with(winds, case, longitudinal, &[(switch, on)])
}

/// [`seed_1_cell`] with several switches set. `landing_flare` (session 14),
/// `stretched_dubins_fallback` and `landing_fence_radius_budget` (session 16), `turn_drift` and
/// `lateral_final_glide` (session 17), `strong_wind_reserve` (session 18), the latest switches,
/// are off unless `set` names them:
/// these replays pin drops of the switches before them, which the flare's plans (ending at its
/// height, short of the target), the stretched plans, the wider fence, the turns' drift and the
/// final glide fly otherwise; their own effects are in the tests below and the README's
/// ablation.
fn seed_1_cell_with(
    winds: &[parafoil_planner::wind::profile::WindProfile],
    case: &str,
    longitudinal: bool,
    set: &[(&str, bool)],
) -> parafoil_planner::montecarlo::Campaign {
    let mut switches = GuidanceOptions::default();
    switches.set("landing_flare", false).unwrap();
    switches.set("stretched_dubins_fallback", false).unwrap();
    switches.set("landing_fence_radius_budget", false).unwrap();
    switches.set("turn_drift", false).unwrap();
    switches.set("lateral_final_glide", false).unwrap();
    switches.set("strong_wind_reserve", false).unwrap();
    for (switch, on) in set {
        switches.set(switch, *on).unwrap();
    }
    let o = ExperimentOptions {
        runs: 1000,
        seed: 1,
        guidance_options: switches,
        ..Default::default()
    };
    let case = CASES.iter().find(|c| c.id == case).unwrap();
    experiment::case_campaign(case, winds, &o, longitudinal, GuidanceKind::Adaptive).unwrap()
}

#[test]
fn nearest_heading_relaxation_turns_downwind_landings_crosswind() {
    // The two drops of the experiment (p1-all, lateral + longitudinal, seed 1, 1,000 drops) in
    // which the heading relaxation, taking the candidate with the most η, lands them 104–118° off
    // the required heading at 13.0–13.8 m/s over the ground, and taking the reachable heading
    // nearest the required one lands them 17–48° off at 4.1–5.4 m/s, within 5 m of the target
    // (0.6 and 2.7 m before). (Which drops these are moves with the flights' bits: runs 237, 491
    // and 726 until session 9, then 237 and 500 until `cross_track_rate_gate`.)
    // The fence (`landing_heading_fence`, which came later) is off in both: it would turn the
    // downwind landing of the most-η order back toward the wind by itself; so is
    // `performance_estimate`, `cross_track_rate_blend`, `short_dubins_approach` and
    // `late_plan_hold` (later still), which fly these drops otherwise.
    let winds = common::sounding_profiles();
    let campaign = |on: bool| {
        let set = [
            ("relaxation_nearest_heading", on),
            ("landing_heading_fence", false),
            ("performance_estimate", false),
            ("cross_track_rate_blend", false),
            ("short_dubins_approach", false),
            ("late_plan_hold", false),
        ];
        seed_1_cell_with(&winds, "p1-all", true, &set)
    };
    let (off, on) = (campaign(false), campaign(true));
    for (run, a, b) in replay_pairs(&off, &on, &[237, 503], ["most η", "nearest"]) {
        assert!(a.heading_error_deg > 90.0, "run {run}: {a:?}");
        assert!(b.heading_error_deg < 90.0, "run {run}: {b:?}");
        assert!(b.touchdown_horizontal_mps < a.touchdown_horizontal_mps);
        assert!(b.miss_m < 5.0, "run {run}: {b:?}");
    }
}

/// Means of the miss (m) and of the bank command's travel (degrees) over the first 200 drops of
/// the seed-1 p1-navigation cell, with `switch` on and off: ((miss, travel) on, (miss, travel) off).
fn navigation_drops_with_and_without(switch: &str, longitudinal: bool) -> [(f64, f64); 2] {
    first_drops_with_and_without("p1-navigation", switch, longitudinal)
}

/// [`navigation_drops_with_and_without`] for the cell `case`.
fn first_drops_with_and_without(case: &str, switch: &str, longitudinal: bool) -> [(f64, f64); 2] {
    let winds = common::sounding_profiles();
    let means = |on: bool| {
        let mut c = seed_1_cell(&winds, case, longitudinal, switch, on);
        c.step(200);
        let landed: Vec<_> = c.results().iter().filter(|r| !r.failed).collect();
        assert_eq!(landed.len(), 200);
        let mean = |f: &dyn Fn(&RunResult) -> f64| landed.iter().map(|r| f(r)).sum::<f64>() / 200.0;
        (mean(&|r| r.miss_m), mean(&|r| r.bank_travel_deg))
    };
    let (on, off) = (means(true), means(false));
    println!(
        "{case} {switch}, longitudinal {longitudinal}: on {:.3} m {:.0}°, off {:.3} m {:.0}°",
        on.0, on.1, off.0, off.1
    );
    [on, off]
}

#[test]
fn wind_error_gate_keeps_navigation_noise_out_of_the_plan() {
    // p1-navigation has no wind error: what the filter finds is the navigation's noise, which
    // booked over the whole descent moves the plan for nothing. Over the first 200 drops of the
    // experiment (seed 1) the gate takes the mean miss from 1.52 to 1.33 m (lateral +
    // longitudinal) and from 3.24 to 2.36 m (lateral only), every other switch on (session 10).
    // (With a wind error at the bound it books in full: README "Issue 19" has the ablation.)
    for longitudinal in [true, false] {
        let [on, off] = navigation_drops_with_and_without("wind_error_gate", longitudinal);
        assert!(
            on.0 < 0.95 * off.0,
            "longitudinal {longitudinal}: {on:?} vs {off:?}"
        );
    }
}

#[test]
fn cross_track_rate_gate_keeps_velocity_noise_out_of_the_tracking() {
    // With no wind error to take out, eq. 101's measured velocity brings only the GPS velocity's
    // noise and latency into the cross-track rate; the gate flies eq. 102 until the estimate is
    // significant. First 200 p1-navigation drops of seed 1 (every other switch on, as of
    // session 10): the bank travels 221° per drop instead of 406° (lateral + longitudinal, where
    // the mean miss is now 1.33 m against 1.31 m: since `stay_near_gate` the gate no longer
    // lowers it there) and 308° instead of 490° lateral only, where the miss is 2.36 m instead
    // of 2.71 m.
    for longitudinal in [true, false] {
        let [on, off] = navigation_drops_with_and_without("cross_track_rate_gate", longitudinal);
        if !longitudinal {
            assert!(on.0 < off.0, "lateral: {on:?} vs {off:?}");
        }
        assert!(
            on.1 < 0.75 * off.1,
            "longitudinal {longitudinal}: {on:?} vs {off:?}"
        );
    }
}

#[test]
fn landing_heading_fence_turns_downwind_landings_back_toward_the_wind() {
    // The two drops of the experiment (p1-all, lateral + longitudinal, seed 1, 1,000 drops) that
    // land more than 90° off the required heading without the fence: run 203 homes downwind on a
    // target it cannot reach into the wind (η < 0 from 40 s on) and lands 140° off at 12.0 m/s
    // over the ground, 17.4 m short; run 921 turns away from a 9 m/s surface wind in its last
    // 20 m and lands 90.5° off. With the fence they land 73° and 88° off; 203 then lands
    // 40.7 m off, the 23 m the fence is allowed to cost (`LANDING_FENCE_MISS_BUDGET`, 25 m),
    // 921 12.2 m (12.9 m). `performance_estimate`, `cross_track_rate_blend`,
    // `short_dubins_approach` and `late_plan_hold` (which came later, and fly these drops
    // otherwise) are off in both.
    let winds = common::sounding_profiles();
    let campaign = |on: bool| {
        let set = [
            ("landing_heading_fence", on),
            ("performance_estimate", false),
            ("cross_track_rate_blend", false),
            ("short_dubins_approach", false),
            ("late_plan_hold", false),
        ];
        seed_1_cell_with(&winds, "p1-all", true, &set)
    };
    let (off, on) = (campaign(false), campaign(true));
    for (run, a, b) in replay_pairs(&off, &on, &[203, 921], ["unfenced", "fenced"]) {
        assert!(a.heading_error_deg > 90.0, "run {run}: {a:?}");
        assert!(b.heading_error_deg < 90.0, "run {run}: {b:?}");
        assert!(b.touchdown_horizontal_mps < a.touchdown_horizontal_mps);
        assert!(
            b.miss_m - a.miss_m
                <= parafoil_planner::guidance::landing_fence::LANDING_FENCE_MISS_BUDGET,
            "run {run}: {a:?} → {b:?}"
        );
    }
}

#[test]
fn stay_near_gate_plans_the_least_energy_winding_when_no_error_is_found() {
    // p1-navigation has no wind or canopy error: after 30 s the filter finds none, and the gate
    // plans the least-energy winding instead of the stay-near hedge. First 200 drops of seed 1,
    // lateral only (where the winding matters most: no brake to take up along-track error):
    // mean miss 2.58 → 2.36 m, bank travel 327° → 308° per drop. (Lateral + longitudinal the
    // same drops move by 0.003 m.)
    let [on, off] = navigation_drops_with_and_without("stay_near_gate", false);
    assert!(on.0 < 0.95 * off.0, "{on:?} vs {off:?}");
    assert!(on.1 < off.1, "{on:?} vs {off:?}");
}

#[test]
fn performance_estimate_plans_with_the_canopy_that_flies() {
    // Mass (±10 %) and lift/drag (±5 %) dispersions make the canopy sink and fly faster or
    // slower than the nominal plan's; the filter's vertical channel measures the sink rate and
    // the plan books the drift over the time to go it gives. First 200 drops of seed 1:
    // p1-mass lateral + longitudinal 0.95 → 0.68 m (bank travel 44° → 53° per drop), p1-aero
    // lateral only 6.44 → 2.42 m (149° → 125°).
    for (case, longitudinal) in [("p1-mass", true), ("p1-aero", false)] {
        let [on, off] = first_drops_with_and_without(case, "performance_estimate", longitudinal);
        assert!(on.0 < 0.8 * off.0, "{case}: {on:?} vs {off:?}");
    }
    // Without a canopy error q stays mostly within its 2σ gate and the plan near nominal: the
    // same drops of p1-navigation lateral only 2.36 → 2.42 m (the whole cell of 1,000 drops:
    // README, "Issue 19"). Booked in full, the 0.6 % the filter makes of the altitude error cost the
    // whole seed-3 cell 2.32 → 2.56 m, +10 %; this bound is between the two.
    let [on, off] = navigation_drops_with_and_without("performance_estimate", false);
    assert!(on.0 < 1.06 * off.0, "{on:?} vs {off:?}");
}

#[test]
fn cross_track_rate_blend_lowers_the_miss_where_no_wind_error_is_found() {
    // p1-navigation has no wind error: the gate flies eq. 102 most of the time, and with the
    // switch off at eq. 101's damping ζ = 0.8, where the navigation's 2° heading error enters the
    // rate as V δψ and the bank through k_d. The blend moves the rate and ζ with the model error
    // the filter finds (eq. 102's ζ = 0.5 for Parafoil 1 when it finds none). First 200 drops of
    // seed 1: lateral + longitudinal 1.33 → 1.15 m (bank travel 226° → 212° per drop), lateral
    // only 2.42 → 2.30 m (314° → 296°); the whole cells: README, "Issue 19".
    for (longitudinal, bound) in [(true, 0.93), (false, 0.97)] {
        let [on, off] = navigation_drops_with_and_without("cross_track_rate_blend", longitudinal);
        assert!(
            on.0 < bound * off.0 && on.1 < off.1,
            "longitudinal {longitudinal}: {on:?} vs {off:?}"
        );
    }
}

#[test]
fn short_dubins_approach_lands_into_the_wind_when_just_out_of_reach() {
    // P2, all dispersions, lateral + longitudinal: a plan whose margin falls just below zero near
    // the ground homed (or, relaxed, gave up the final heading) and landed across the wind; the
    // short Dubins plan keeps the final heading and lands a little short. First 200 drops of
    // seed 1 (with `late_plan_hold`, on in both), switch off → on: landings more than 30° off
    // 23 → 1, mean miss 9.40 → 8.79 m (the whole cells: README, "Issue 19").
    let stats = |on: bool| {
        let landed = p2_first_200("short_dubins_approach", on);
        let over_30 = landed.iter().filter(|r| r.heading_error_deg > 30.0).count();
        (mean_miss(&landed), over_30)
    };
    let (on, off) = (stats(true), stats(false));
    println!("p2-all short_dubins_approach: on {on:?}, off {off:?}");
    assert!(2 * on.1 < off.1, "{on:?} vs {off:?}");
    // A cost bound, not the effect: on other sets the plan trades some miss for heading.
    assert!(on.0 < 1.1 * off.0, "{on:?} vs {off:?}");
}

#[test]
fn late_plan_hold_keeps_the_plan_instead_of_homing_near_the_ground() {
    // P2, all dispersions, lateral + longitudinal, seed 1: runs whose last replan, below half a
    // full turn's height (τ_360 ≈ 380 m for Parafoil 2), made a homing plan; homing took them
    // straight at the target across the wind. Measured, switch off → on: run 25 homes from
    // 62 m and lands 29.6° off, 13.5 m away → 6.7° off, 5.1 m; run 118 from 51 m, 21.2°,
    // 13.2 m → 5.0°, 4.9 m; run 183 from 7 m, 34.3°, 22.8 m → 7.8°, 1.8 m.
    let winds = common::sounding_profiles();
    let (off, on) = (
        seed_1_cell(&winds, "p2-all", true, "late_plan_hold", false),
        seed_1_cell(&winds, "p2-all", true, "late_plan_hold", true),
    );
    for (run, a, b) in replay_pairs(&off, &on, &[25, 118, 183], ["homing", "held"]) {
        assert!(a.heading_error_deg > 20.0, "run {run}: {a:?}");
        assert!(b.heading_error_deg < 10.0, "run {run}: {b:?}");
        assert!(b.miss_m < a.miss_m, "run {run}: {a:?} → {b:?}");
    }
    // With the hold, no flight among the first 100 switches to homing from another plan below
    // 0.4 τ_360 (the hold's 0.5 τ_360 less what the canopy the filter finds moves τ_360 by);
    // without it 30 do.
    let tau_360 = Preset::Parafoil2.canopy().performance(1.225).tau_360();
    let late_homing = |c: &parafoil_planner::montecarlo::Campaign| {
        let mut record = FlightRecord::new();
        (0..100)
            .filter(|&run| {
                c.replay(run, &mut record).unwrap();
                record
                    .phase
                    .windows(2)
                    .zip(&record.height[1..])
                    .any(|(p, &h)| {
                        p[1] == Phase::Homing && p[0] != Phase::Homing && h < 0.4 * tau_360
                    })
            })
            .count()
    };
    let (n_off, n_on) = (late_homing(&off), late_homing(&on));
    println!("late homing in the first 100 drops: {n_off} without the hold, {n_on} with it");
    assert!(n_off > 0);
    assert_eq!(n_on, 0);
}

#[test]
fn late_plan_hold_lands_p2_into_the_wind() {
    // First 200 drops of the seed-1 P2 lat+lon cell, switch off → on: landings more than 15°
    // off 32 → 7, mean miss 11.23 → 8.79 m (the whole cells: README, "Issue 19").
    let stats = |on: bool| {
        let landed = p2_first_200("late_plan_hold", on);
        let over_15 = landed.iter().filter(|r| r.heading_error_deg > 15.0).count();
        (mean_miss(&landed), over_15)
    };
    let (on, off) = (stats(true), stats(false));
    println!("p2-all late_plan_hold: on {on:?}, off {off:?}");
    assert!(2 * on.1 < off.1, "{on:?} vs {off:?}");
    assert!(on.0 < off.0, "{on:?} vs {off:?}");
}

#[test]
fn landing_flare_lands_softer_at_a_bounded_cost() {
    // First 200 drops of the seed-1 lat+lon cells, switch off → on (measured): p1-all sink at
    // touchdown 4.30 → 2.88 m/s, over the ground 5.04 → 4.92 m/s, mean miss 2.91 → 3.23 m;
    // p2-all 8.19 → 5.71 m/s, 13.52 → 13.19 m/s, 8.79 → 12.38 m (the whole cells: README,
    // "Issue 19", where the cost is reported).
    for case in ["p1-all", "p2-all"] {
        let stats = |on: bool| {
            let landed = seed_1_landed(case, &[("landing_flare", on)], 200).1;
            let mean = |f: &dyn Fn(&RunResult) -> f64| landed.iter().map(f).sum::<f64>() / 200.0;
            (
                mean(&|r| r.miss_m),
                mean(&|r| r.touchdown_vertical_mps),
                mean(&|r| r.touchdown_horizontal_mps),
            )
        };
        let (off, on) = (stats(false), stats(true));
        println!("{case} landing_flare: on {on:?}, off {off:?}");
        assert!(on.1 < 0.75 * off.1, "{case}: {on:?} vs {off:?}");
        assert!(on.2 < off.2, "{case}: {on:?} vs {off:?}");
        // A cost bound, not the effect: the float has no along-track control but its timing.
        assert!(on.0 < 1.5 * off.0, "{case}: {on:?} vs {off:?}");
    }
}

/// The first `runs` drops of the seed-1 lat+lon cell `case` ([`seed_1_cell_with`]'s switches
/// `set`), all landed, and the campaign that flew them (for replays).
fn seed_1_landed(
    case: &str,
    set: &[(&str, bool)],
    runs: usize,
) -> (parafoil_planner::montecarlo::Campaign, Vec<RunResult>) {
    seed_1_landed_in(case, true, set, runs)
}

/// [`seed_1_landed`] with lateral + longitudinal control or (`longitudinal` false) lateral only.
fn seed_1_landed_in(
    case: &str,
    longitudinal: bool,
    set: &[(&str, bool)],
    runs: usize,
) -> (parafoil_planner::montecarlo::Campaign, Vec<RunResult>) {
    let winds = common::sounding_profiles();
    let mut c = seed_1_cell_with(&winds, case, longitudinal, set);
    c.step(runs);
    let landed: Vec<RunResult> = c.results().iter().filter(|r| !r.failed).cloned().collect();
    assert_eq!(landed.len(), runs);
    (c, landed)
}

/// The first 200 drops of the seed-1 P2 lat+lon cell with `switch` set to `on` (all landed).
fn p2_first_200(switch: &str, on: bool) -> Vec<RunResult> {
    seed_1_landed("p2-all", &[(switch, on)], 200).1
}

/// The whole seed-1 P2 lat+lon cell (1,000 drops, all landed) with the switches `set`.
fn p2_whole_cell(set: &[(&str, bool)]) -> (parafoil_planner::montecarlo::Campaign, Vec<RunResult>) {
    seed_1_landed("p2-all", set, 1000)
}

fn mean_miss(landed: &[RunResult]) -> f64 {
    landed.iter().map(|r| r.miss_m).sum::<f64>() / landed.len() as f64
}

#[test]
fn stretched_dubins_fallback_plans_where_the_paper_keeps_a_stale_plan() {
    // P2, all dispersions, lateral + longitudinal, the whole seed-1 cell (1,000 drops): near the
    // ground, a little high on final, modified Dubins finds no radius and minimum control
    // energy does not converge; the paper keeps its last plan and fails again at every replan.
    // With the switch the stretched least-altitude path is flown instead. Measured: mean miss
    // 11.58 → 11.27 m over the cell (the first 200 drops alone 8.79 → 8.85 m: the gain is in
    // the tail), 182 drops changed, those checked all flying a stretched plan (README, "Issue
    // 19", `stretched_dubins_fallback`).
    let cell =
        |on: bool| p2_whole_cell(&[("landing_flare", true), ("stretched_dubins_fallback", on)]);
    let ((c, on), (_, off)) = (cell(true), cell(false));
    let (m_on, m_off) = (mean_miss(&on), mean_miss(&off));
    let changed: Vec<usize> = (0..on.len())
        .filter(|&i| on[i].miss_m != off[i].miss_m)
        .collect();
    println!(
        "p2-all stretched_dubins_fallback: mean miss on {m_on:.2} m, off {m_off:.2} m, {} of 1000 drops changed",
        changed.len()
    );
    assert!(m_on < m_off, "{m_on} vs {m_off}");
    // The drops it changes fly the stretched plan at some point (checked on the first 20).
    let mut record = FlightRecord::new();
    assert!(changed.len() >= 20, "{}", changed.len());
    for &run in &changed[..20] {
        c.replay(run, &mut record).unwrap();
        assert!(record.phase.contains(&Phase::StretchedDubins), "run {run}");
    }
}

#[test]
fn landing_fence_radius_budget_keeps_p2_landings_within_90_degrees_of_the_wind() {
    // P2, all dispersions, lateral + longitudinal, the whole seed-1 cell (1,000 drops), with
    // the flare and the stretched fallback on as in `adaptive`: the fence's 25 m budget left
    // P2 drops homing crosswind near the ground to land more than 90° off; three turn radii
    // (about 360 m at sea level) let the fence turn them back. Measured: landings more than
    // 90° off 1 → 0 (run 203), mean miss 11.27 → 11.45 m (README, "Issue 19",
    // `landing_fence_radius_budget`).
    let cell = |on: bool| {
        let set = [
            ("landing_flare", true),
            ("stretched_dubins_fallback", true),
            ("landing_fence_radius_budget", on),
        ];
        p2_whole_cell(&set).1
    };
    let (on, off) = (cell(true), cell(false));
    let over_90 = |l: &[RunResult]| l.iter().filter(|r| r.heading_error_deg > 90.0).count();
    let (n_on, n_off) = (over_90(&on), over_90(&off));
    let (m_on, m_off) = (mean_miss(&on), mean_miss(&off));
    println!(
        "p2-all landing_fence_radius_budget: > 90° off {n_off} → {n_on}, mean miss {m_off:.2} → {m_on:.2} m"
    );
    assert!(n_on < n_off, "{n_on} vs {n_off}");
    // A cost bound, not the effect: the drops it turns land further off.
    assert!(m_on < 1.1 * m_off, "{m_on} vs {m_off}");
}

/// The switches of `adaptive` that [`seed_1_cell_with`] turns off by default, on, with `extra`.
fn as_adaptive<'a>(extra: &[(&'a str, bool)]) -> Vec<(&'a str, bool)> {
    let mut set = vec![
        ("landing_flare", true),
        ("stretched_dubins_fallback", true),
        ("landing_fence_radius_budget", true),
    ];
    set.extend_from_slice(extra);
    set
}

/// Mean signed along-track landing position of `landed` (> 0: beyond the target along the
/// required final heading, into the surface wind of each drop's sounding), m.
fn mean_along(c: &parafoil_planner::montecarlo::Campaign, landed: &[RunResult]) -> f64 {
    let along = |r: &RunResult| {
        let from = c.winds()[r.wind_index].wind_from_at(0.0).0;
        let u = parafoil_planner::frames::heading_unit(parafoil_planner::frames::heading_from_deg(
            from,
        ));
        r.north_m * u.x + r.east_m * u.y
    };
    landed.iter().map(along).sum::<f64>() / landed.len() as f64
}

#[test]
fn turn_drift_takes_out_the_landing_upwind_after_turns() {
    // P1, navigation errors, lateral control only, the whole seed-1 cell (1,000 drops), the
    // other switches as in `adaptive` but the final glide: eq. 30 books the straight glide's
    // time to go, a banked canopy sinks faster and drifts less, and without brake nothing
    // makes that good: the canopy lands beyond the target, into the wind. Measured: mean
    // along-track landing +0.93 → +0.30 m, mean miss 2.19 → 1.92 m (README, "Issue 19",
    // `turn_drift`).
    let cell = |on: bool| {
        seed_1_landed_in(
            "p1-navigation",
            false,
            &as_adaptive(&[("turn_drift", on)]),
            1000,
        )
    };
    let ((c_on, on), (c_off, off)) = (cell(true), cell(false));
    let (a_on, a_off) = (mean_along(&c_on, &on), mean_along(&c_off, &off));
    let (m_on, m_off) = (mean_miss(&on), mean_miss(&off));
    println!("p1-navigation lateral-only turn_drift: along {a_off:+.2} → {a_on:+.2} m, miss {m_off:.2} → {m_on:.2} m");
    assert!(a_off > 0.5, "{a_off}");
    assert!(a_on.abs() < 0.5 * a_off, "{a_on} vs {a_off}");
    assert!(m_on < m_off, "{m_on} vs {m_off}");
}

#[test]
fn lateral_final_glide_lands_wings_level_and_softer() {
    // P1, navigation errors, lateral control only, the whole seed-1 cell (1,000 drops), the
    // other switches as in `adaptive`: every plan ends in its turn onto the final heading, so
    // the canopy touches down banked, faster and sinking faster; the final glide ends the plans
    // one and a half bank time constants up and flies the rest wings level. Measured: sink at
    // touchdown 4.15 → 4.02 m/s, speed over the ground 4.89 → 4.86 m/s, mean miss 1.92 →
    // 1.95 m, mean |bank| at touchdown of the first 50 drops 11.3° → 1.4° (README, "Issue 19",
    // `lateral_final_glide`).
    let stats = |on: bool| {
        let set = as_adaptive(&[("turn_drift", true), ("lateral_final_glide", on)]);
        let (c, landed) = seed_1_landed_in("p1-navigation", false, &set, 1000);
        let mean = |f: &dyn Fn(&RunResult) -> f64| landed.iter().map(f).sum::<f64>() / 1000.0;
        let means = (
            mean(&|r| r.miss_m),
            mean(&|r| r.touchdown_vertical_mps),
            mean(&|r| r.touchdown_horizontal_mps),
        );
        (c, means)
    };
    let ((c_on, on), (c_off, off)) = (stats(true), stats(false));
    // Wings level at touchdown: the mean |bank| of the first 50 drops as they touch down.
    let bank_at_touchdown = |c: &parafoil_planner::montecarlo::Campaign| {
        let mut record = FlightRecord::new();
        let sum: f64 = (0..50)
            .map(|run| {
                c.replay(run, &mut record).unwrap();
                record.bank.last().unwrap().to_degrees().abs()
            })
            .sum();
        sum / 50.0
    };
    let (bank_on, bank_off) = (bank_at_touchdown(&c_on), bank_at_touchdown(&c_off));
    println!(
        "p1-navigation lateral-only lateral_final_glide: on {on:?}, off {off:?}, |bank| at touchdown {bank_off:.2}° → {bank_on:.2}°"
    );
    assert!(on.1 < off.1 - 0.05, "{on:?} vs {off:?}");
    assert!(on.2 < off.2, "{on:?} vs {off:?}");
    assert!(
        bank_on < 2.0 && bank_on < 0.25 * bank_off,
        "{bank_on}° vs {bank_off}°"
    );
    // A cost bound, not the effect: the glide's last seconds have no along-track control.
    assert!(on.0 < 1.1 * off.0, "{on:?} vs {off:?}");
}

#[test]
fn strong_wind_reserve_lands_the_strong_wind_drops_closer_and_leaves_the_rest() {
    // P1, wind error at the bound, lateral + longitudinal, the whole seed-1 cell (1,000
    // drops), the other switches as in `adaptive`: into a wind near the airspeed a plan that
    // turns out short cannot be made good. Measured: mean miss over the 509 drops whose a
    // priori wind reaches 0.8 V_h below the release height 1.68 → 1.52 m, the cell 1.17 →
    // 1.09 m, the other 491 drops the same bits (README, "Issue 19", `strong_wind_reserve`). The reserve is sized to the model error the
    // filter finds and kept only where the wind below the canopy reaches 0.9 of the planning
    // airspeed, so a drop whose wind never comes near it flies the same bits.
    let set = |on: bool| {
        as_adaptive(&[
            ("turn_drift", true),
            ("lateral_final_glide", true),
            ("strong_wind_reserve", on),
        ])
    };
    let (c_on, on) = seed_1_landed_in("p1-wind", true, &set(true), 1000);
    let (_, off) = seed_1_landed_in("p1-wind", true, &set(false), 1000);
    let canopy = Preset::Parafoil1.canopy();
    let perf = canopy.performance(canopy.reference_density);
    let v = perf.straight_airspeed * libm::cos(perf.glide_angle(0.0));
    let strong = |r: &RunResult| {
        let wind = &c_on.winds()[r.wind_index];
        (0..=400).any(|i| wind.wind(i as f64).length() >= 0.8 * v)
    };
    let (mut same, mut light) = (0, 0);
    let (mut strong_on, mut strong_off, mut n_strong) = (0.0, 0.0, 0);
    for (a, b) in on.iter().zip(&off) {
        assert_eq!(a.run, b.run);
        if strong(a) {
            strong_on += a.miss_m;
            strong_off += b.miss_m;
            n_strong += 1;
        } else {
            light += 1;
            same += usize::from(a.north_m.to_bits() == b.north_m.to_bits());
        }
    }
    let (m_on, m_off) = (mean_miss(&on), mean_miss(&off));
    let n = n_strong as f64;
    println!(
        "p1-wind lat+lon strong_wind_reserve: {n_strong} strong-wind drops {:.2} → {:.2} m, {light} others ({same} the same bits), cell {m_off:.2} → {m_on:.2} m",
        strong_off / n,
        strong_on / n
    );
    assert!(n_strong > 200 && light > 200, "{n_strong} / {light}");
    assert_eq!(same, light);
    assert!(strong_on < 0.95 * strong_off, "{strong_on} vs {strong_off}");
    assert!(m_on < m_off, "{m_on} vs {m_off}");
}
