//! Robustness (issue 12, items 1, 2, 3 and 9): bounded memory and work, no NaN command from
//! valid input, a blown-up flight is a typed failure, a flight-time limit derived from the
//! scenario; and a property test over random valid scenarios through the public API.
//!
//! The property test's case count comes from `ROBUSTNESS_CASES` (default 32, quick in the dev
//! profile), its threads from `ROBUSTNESS_THREADS` (default 2); the long run is
//! `ROBUSTNESS_CASES=2000 cargo test --profile fast --test robustness -- --nocapture`, which
//! prints the count and the share that fail, by reason.
#![cfg(not(target_arch = "wasm32"))]

use std::collections::BTreeMap;

use glam::DVec2;
use parafoil_planner::api::{self, Prepared, MAX_FLIGHT_PLANS, MAX_PLAN_TRACKS, MAX_TRACK_SAMPLES};
use parafoil_planner::error::FlightFailure;
use parafoil_planner::guidance::{
    select::Guidance, Command, GuidanceLaw, GuidanceStatus, Navigation,
};
use parafoil_planner::montecarlo::{Campaign, CampaignSpec, RunFailure, Shard};
use parafoil_planner::scenario::canopy::Preset;
use parafoil_planner::sim::drop::{fly, DropSetup, FlightRecord, MAX_RECORD_ROWS};
use parafoil_planner::wind::profile::WindProfile;
use parafoil_planner::Error;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use serde_json::Value;

const README_EXAMPLE: &str = r#"{
  "canopy": { "preset": "parafoil-1" },
  "wind": { "kind": "constant", "from_deg": 270, "speed_mps": 5 },
  "release": { "north_m": -300, "east_m": -200, "altitude_agl_m": 600, "heading_deg": 45 }"#;

fn readme_with(extra: &str) -> String {
    format!("{README_EXAMPLE}, {extra} }}")
}

/// Item 1: the scenario that took 18.6 GB is refused, naming the field and the bound; the most
/// replanning accepted at 100 Hz keeps a bounded flight output.
#[test]
fn item1_replanning_work_and_flight_output_are_bounded() {
    let text = readme_with(
        r#""options": {"guidance_rate_hz": 100, "replan_every_cycle": true, "reference_samples": 20000}"#,
    );
    let e = Prepared::from_json(&text).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("options.replan_every_cycle"), "{msg}");
    // Fewer replans, too many samples per second.
    let text = readme_with(r#""options": {"replan_rate_hz": 1, "reference_samples": 20000}"#);
    let msg = Prepared::from_json(&text).unwrap_err().to_string();
    assert!(
        msg.contains("options.reference_samples") && msg.contains("at most 4000"),
        "{msg}"
    );

    // The paper's closed loop (every 10 Hz cycle, 400 samples): ~1,500 plans in ~150 s.
    let text = readme_with(r#""options": {"replan_every_cycle": true}"#);
    let p = Prepared::from_json(&text).unwrap();
    let f = api::simulate(&p).unwrap();
    assert!(f.plan_count > MAX_FLIGHT_PLANS, "{} plans", f.plan_count);
    assert!(
        f.plans.len() <= MAX_FLIGHT_PLANS,
        "{} listed",
        f.plans.len()
    );
    let tracks = f.plans.iter().filter(|p| !p.north_m.is_empty()).count();
    assert!((1..=MAX_PLAN_TRACKS).contains(&tracks), "{tracks} tracks");
    assert!(f.plans.iter().all(|p| p.north_m.len() <= MAX_TRACK_SAMPLES));
    // The listing is in time order and starts with the plan at release.
    assert_eq!(f.plans[0].time_s, 0.0);
    assert!(f.plans.windows(2).all(|w| w[0].time_s < w[1].time_s));
    assert!(f.miss_m.is_finite() && f.miss_m < 50.0, "miss {}", f.miss_m);
}

/// Item 2 scenario: glide ratio 19.9 released 13 km above the ground (thin air, fast glide).
fn high_release(altitude: f64, guidance: &str) -> Prepared {
    Prepared::from_json(&format!(
        r#"{{
  "canopy": {{ "preset": "parafoil-1", "overrides": {{"glide_ratio": 19.9}} }},
  "wind": {{ "kind": "constant", "from_deg": 270, "speed_mps": 5 }},
  "release": {{ "north_m": -300, "east_m": -200, "altitude_agl_m": {altitude}, "heading_deg": 45 }},
  "guidance": "{guidance}"
}}"#
    ))
    .unwrap()
}

/// Item 2: the reference planned at the density halfway down asked for more bank than 90° at
/// the release height; the feed-forward bank is now the canopy's, and a guidance update is
/// finite (or a typed error).
#[test]
fn item2_no_nan_command_at_high_altitude() {
    for altitude in [12_600.0, 13_000.0, 15_000.0] {
        let p = high_release(altitude, "paper");
        let mut g = Guidance::new(api::guidance_config(&p)).unwrap();
        let r = &p.scenario.release;
        let nav = Navigation {
            time: 0.0,
            position: DVec2::new(r.north_m, r.east_m),
            height: altitude,
            heading: r.heading_deg.to_radians(),
            ground_velocity: DVec2::ZERO,
        };
        let c = g.try_update(&nav).unwrap();
        assert!(c.bank.is_finite() && c.longitudinal.is_finite(), "{c:?}");
    }
}

/// Item 2, whole flight: it no longer stops at t = 0 with a NaN bank, it flies the 13 km
/// descent, and its record of ~130,000 cycles is decimated to the cap.
///
/// Known weakness (issue 19 note, session 9): this canopy (L/D 19.9) flies a limit cycle in
/// energy management high above the target — cross-track errors of ±80–140 m, bank ±25° and the
/// brake swinging between its limits every few seconds, with the height oscillating — and
/// whether the truth survives it to the ground depends on the flight's last bits. It landed
/// 52.8 m off before the minimum-control-energy grid change of session 9 and now stalls at
/// 3,129 m after 13,193 s (airspeed through zero, a typed `ImpossibleState` failure). Either
/// outcome is defined; a NaN command, a panic or an unbounded record is not.
#[test]
fn item2_high_release_flies_the_descent_with_a_bounded_record() {
    let p = high_release(13_000.0, "paper");
    let mut law = Guidance::new(api::guidance_config(&p)).unwrap();
    let mut record = FlightRecord::new();
    match fly(&api::drop_setup(&p), &mut law, &mut record) {
        Ok(outcome) => assert!(outcome.miss_distance < 100.0, "{outcome:?}"),
        Err(Error::Flight {
            reason: FlightFailure::ImpossibleState,
            message,
        }) => assert!(message.contains("impossible truth state"), "{message}"),
        Err(e) => panic!("{e}"),
    }
    assert!(
        record.t.last().is_some_and(|t| *t > 10_000.0),
        "{:?}",
        record.t.last()
    );
    assert!(record.len() <= MAX_RECORD_ROWS + 1, "{} rows", record.len());
    assert!(record.bank.iter().all(|b| b.is_finite()));
}

/// Holds one command.
struct Hold(Command);

impl GuidanceLaw for Hold {
    fn update(&mut self, _: &Navigation) -> Command {
        self.0
    }
    fn status(&self) -> GuidanceStatus {
        GuidanceStatus {
            phase: parafoil_planner::guidance::Phase::Homing,
            altitude_margin: f64::NAN,
            along_track_error: f64::NAN,
            cross_track_error: f64::NAN,
        }
    }
}

/// Item 3: V0 = 0.5 m/s with Parafoil 1's loading (C_R = 320) is refused with the model's range;
/// flown anyway (a canopy built around the validation) it is a typed failure, not a landing
/// 4.7e9 m away with NaN touchdown speeds.
#[test]
fn item3_blown_up_flight_is_a_typed_failure() {
    let text = r#"{
  "canopy": { "preset": "parafoil-1", "overrides": {"airspeed_mps": 0.5} },
  "wind": { "kind": "constant", "from_deg": 270, "speed_mps": 5 },
  "release": { "north_m": -300, "east_m": -200, "altitude_agl_m": 600, "heading_deg": 45 }
}"#;
    let msg = Prepared::from_json(text).unwrap_err().to_string();
    assert!(
        msg.contains("canopy.airspeed_mps") && msg.contains("C_R"),
        "{msg}"
    );

    let mut canopy = Preset::Parafoil1.canopy();
    canopy.airspeed = 0.5;
    let setup = DropSetup::nominal(
        canopy,
        WindProfile::constant(270.0, 5.0, 0.0).unwrap(),
        DVec2::new(-300.0, -200.0),
        600.0,
        0.8,
    );
    let mut record = FlightRecord::new();
    match fly(&setup, &mut Hold(Command::default()), &mut record) {
        Err(Error::Flight { reason, .. }) => assert!(
            matches!(
                reason,
                FlightFailure::Diverged | FlightFailure::ImpossibleState
            ),
            "{reason:?}"
        ),
        other => panic!("expected a flight failure, got {other:?}"),
    }
}

/// Item 3: a Monte Carlo counts failed runs by reason, and its statistics are over the landed
/// runs only.
#[test]
fn item3_campaign_counts_failures_by_reason() {
    let p = Prepared::from_json(&readme_with(r#""guidance": "homing""#)).unwrap();
    let spec = CampaignSpec::none(4, 7);
    let mut other = Campaign::new(p.clone(), spec).unwrap();
    other.set_shard(Shard { index: 1, count: 2 }).unwrap();
    other.step(10);
    let mut records = other.records();
    let failed_run = records.results[0].run;
    records.results[0].failed = true;
    records.results[0].miss_m = f64::NAN;
    records.failures.push(RunFailure {
        run: failed_run,
        reason: "diverged".into(),
        error: "flight failed (diverged): made up for the test".into(),
    });
    let mut campaign = Campaign::new(p, spec).unwrap();
    campaign.set_shard(Shard { index: 0, count: 2 }).unwrap();
    campaign.step(10);
    campaign.merge(&records).unwrap();
    let s = campaign.statistics();
    assert_eq!((s.runs, s.failed_runs), (3, 1));
    assert_eq!(s.failures_by_reason.get("diverged"), Some(&1));
    assert!(s.miss_mean_m.is_finite() && s.miss_max_m.is_finite());
}

/// Item 9: a release that needs more than 3,600 s lands (the limit is derived from the
/// scenario); a flight that outlasts its derived limit is a typed `no-touchdown`.
#[test]
fn item9_flight_time_limit_is_derived_from_the_scenario() {
    let f = api::simulate(&high_release(9_000.0, "homing")).unwrap();
    assert!(f.flight_time_s > 3_600.0, "{}", f.flight_time_s);
    assert!(f.miss_m.is_finite());

    // Full brake held down from a derived limit computed at trim would still land: the limit
    // is over the least sink of the brake range.
    let canopy = Preset::Parafoil1.canopy();
    let brake = canopy.max_brake - canopy.trim_brake;
    let setup = DropSetup::nominal(canopy, WindProfile::calm(), DVec2::ZERO, 2_000.0, 0.0);
    let mut record = FlightRecord::new();
    let hold = Command {
        bank: 0.0,
        longitudinal: brake,
    };
    let out = fly(&setup, &mut Hold(hold), &mut record).unwrap();
    assert!(out.flight_time > 0.0);
    // A given limit shorter than the flight: typed no-touchdown naming the option.
    let short = DropSetup {
        max_flight_time: Some(30.0),
        ..setup
    };
    match fly(&short, &mut Hold(hold), &mut record) {
        Err(
            e @ Error::Flight {
                reason: FlightFailure::NoTouchdown,
                ..
            },
        ) => assert!(e.to_string().contains("drop.max_flight_time_s")),
        other => panic!("expected no-touchdown, got {other:?}"),
    }
}

/// Found by the property test: truth factors far from 1 made another canopy (lift 3.5 and drag
/// 0.24 on an L/D 12.5 canopy glided at 184 for 7.7 h, 46,000 plans, 34 s per flight). Each
/// factor is accepted within [0.5, 2] and the glide ratio they imply within [0.5, 2] × nominal.
#[test]
fn truth_factors_beyond_another_canopy_are_refused() {
    let with =
        |errors: &str| Prepared::from_json(&readme_with(&format!(r#""errors": {{ {errors} }}"#)));
    let e = with(r#""mass_factor": 3.46, "lift_factor": 3.51, "drag_factor": 0.238"#).unwrap_err();
    assert!(e.to_string().contains("errors.mass_factor"), "{e}");
    let e = with(r#""lift_factor": 1.9, "drag_factor": 0.6"#).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("errors.lift_factor") && msg.contains("glide ratio"),
        "{msg}"
    );
    assert!(with(r#""mass_factor": 2.0, "lift_factor": 1.4, "drag_factor": 0.75"#).is_ok());
}

/// A full canopy of L/D 20 and airspeed `airspeed` (C_R 1) released at `altitude`.
fn floater(airspeed: f64, altitude: f64, options: &str) -> Result<Prepared, Error> {
    let mass = 1.225 * airspeed * airspeed * 30.0 / (2.0 * 9.80665);
    Prepared::from_json(&format!(
        r#"{{
  "canopy": {{ "glide_ratio": 20, "airspeed_mps": {airspeed}, "reference_altitude_m": 0,
               "max_turn_rate_deg_s": 20, "max_bank_rate_deg_s": 30, "max_brake_rate_per_s": 1,
               "bank_time_constant_s": 1, "brake_time_constant_s": 1, "planning_turn_fraction": 0.5,
               "area_m2": 30, "mass_kg": {mass}, "min_brake": 0, "trim_brake": 0.2, "max_brake": 1 }},
  "wind": {{ "kind": "constant", "from_deg": 270, "speed_mps": 2 }},
  "release": {{ "north_m": -300, "east_m": -200, "altitude_agl_m": {altitude}, "heading_deg": 45 }},
  "guidance": "paper", "options": {{ {options} }}
}}"#
    ))
}

/// A descent whose flight-time bound exceeds `MAX_FLIGHT_TIME` (6 h) is refused at validation,
/// naming the release height, instead of being flown for up to 27.8 h as before.
#[test]
fn descent_beyond_the_flight_time_bound_is_refused_before_flying() {
    use parafoil_planner::sim::drop::{flight_time_bound, MAX_FLIGHT_TIME};
    let e = floater(3.5, 15_000.0, "").unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("release.altitude_agl_m") && msg.contains("at most 6 h"),
        "{msg}"
    );
    // Lower, the same canopy is accepted, and its bound is what `fly` uses.
    let p = floater(3.5, 2_000.0, "").unwrap();
    let bound = flight_time_bound(&api::drop_setup(&p)).unwrap();
    assert!(bound > 3_600.0 && bound <= MAX_FLIGHT_TIME, "{bound}");
}

/// Replanning every 10 Hz cycle through a ~1.9 h descent asks for ~69,000 plans; a flight makes
/// at most `MAX_PLAN_ATTEMPTS_PER_FLIGHT` attempts, spread over the descent, and still lands.
#[test]
fn a_long_descent_makes_a_bounded_number_of_plans() {
    use parafoil_planner::guidance::paper::MAX_PLAN_ATTEMPTS_PER_FLIGHT;
    let p = floater(
        6.0,
        2_000.0,
        r#""replan_every_cycle": true, "reference_samples": 40"#,
    )
    .unwrap();
    let f = api::simulate(&p).unwrap();
    assert!(f.flight_time_s > 3_600.0, "{}", f.flight_time_s);
    assert!(
        f.plan_count <= MAX_PLAN_ATTEMPTS_PER_FLIGHT,
        "{} plans",
        f.plan_count
    );
    // Spread over the descent, not spent in its first ten minutes.
    let last = f.plans.last().map_or(0.0, |p| p.time_s);
    assert!(
        last > 0.9 * f.flight_time_s - 60.0,
        "last plan at {last} s of {}",
        f.flight_time_s
    );
    assert!(f.miss_m.is_finite());
}

// ---------------------------------------------------------------------------------------------
// Property test.

#[path = "common/scenario_strategy.rs"]
mod scenario_strategy;
use scenario_strategy::scenario_strategy;

/// Tally of the property test's outcomes.
#[derive(Default, Debug)]
struct Tally {
    cases: usize,
    refused: BTreeMap<String, usize>,
    plan_failed: usize,
    simulate_failed: BTreeMap<String, usize>,
    runs: usize,
    runs_failed: BTreeMap<String, usize>,
}

fn check(ok: bool, what: impl FnOnce() -> String) -> Result<(), TestCaseError> {
    if ok {
        Ok(())
    } else {
        Err(TestCaseError::fail(what()))
    }
}

fn all_finite(xs: &[f64]) -> bool {
    xs.iter().all(|x| x.is_finite())
}

fn one_case(doc: &Value, tally: &mut Tally) -> Result<(), TestCaseError> {
    let start = std::time::Instant::now();
    let r = one_case_inner(doc, tally);
    if std::env::var("ROBUSTNESS_SLOW").is_ok() && start.elapsed().as_secs_f64() > 1.0 {
        eprintln!("slow case {:.1} s: {doc}", start.elapsed().as_secs_f64());
    }
    r
}

fn one_case_inner(doc: &Value, tally: &mut Tally) -> Result<(), TestCaseError> {
    tally.cases += 1;
    let text = doc.to_string();
    let prepared = match Prepared::from_json(&text) {
        Ok(p) => p,
        Err(e) => {
            // Refused at validation: a typed error naming a field (a draw outside a derived
            // range such as C_R or the 85° turn-rate check).
            check(
                matches!(e, Error::InvalidParameter { .. } | Error::Scenario { .. }),
                || format!("untyped refusal {e:?}"),
            )?;
            let key = match &e {
                Error::InvalidParameter { field, .. } => field.clone(),
                other => other.category().to_string(),
            };
            *tally.refused.entry(key).or_insert(0) += 1;
            return Ok(());
        }
    };
    // Plan.
    match api::plan(&prepared) {
        Ok(plan) => {
            check(plan.altitude_margin.is_finite(), || {
                format!("plan η {}", plan.altitude_margin)
            })?;
            for (name, series) in plan.series() {
                check(all_finite(series), || {
                    format!("plan series {name} not finite")
                })?;
                check(
                    series.len() <= prepared.scenario.options.reference_samples + 16,
                    || format!("plan series {name}: {} samples", series.len()),
                )?;
            }
        }
        Err(e) => {
            check(matches!(e, Error::Planning(_)), || format!("plan: {e:?}"))?;
            tally.plan_failed += 1;
        }
    }
    // One guidance update at release, through the embeddable object.
    let mut g = Guidance::new(api::guidance_config(&prepared))
        .map_err(|e| TestCaseError::fail(format!("guidance: {e}")))?;
    let r = &prepared.scenario.release;
    let nav = Navigation {
        time: 0.0,
        position: DVec2::new(r.north_m, r.east_m),
        height: r.altitude_agl_m,
        heading: r.heading_deg.to_radians(),
        ground_velocity: DVec2::ZERO,
    };
    match g.try_update(&nav) {
        Ok(c) => check(c.bank.is_finite() && c.longitudinal.is_finite(), || {
            format!("{c:?}")
        })?,
        Err(e) => check(matches!(e, Error::Flight { .. }), || {
            format!("update: {e:?}")
        })?,
    }
    // Simulate.
    match api::simulate(&prepared) {
        Ok(f) => {
            for (name, x) in [
                ("landing_north_m", f.landing_north_m),
                ("landing_east_m", f.landing_east_m),
                ("miss_m", f.miss_m),
                ("final_heading_deg", f.final_heading_deg),
                ("heading_error_deg", f.heading_error_deg),
                ("touchdown_horizontal_mps", f.touchdown_horizontal_mps),
                ("touchdown_vertical_mps", f.touchdown_vertical_mps),
                ("flight_time_s", f.flight_time_s),
            ] {
                check(x.is_finite(), || format!("simulate {name} = {x}"))?;
            }
            // η and the tracking errors are NaN by design where a law has none.
            for (name, series) in f.series() {
                let documented_nan =
                    matches!(name, "altitude_margin" | "along_track_m" | "cross_track_m");
                check(documented_nan || all_finite(series), || {
                    format!("flight series {name} not finite")
                })?;
                check(series.len() <= MAX_RECORD_ROWS + 1, || {
                    format!("flight series {name}: {} rows", series.len())
                })?;
            }
            check(f.plans.len() <= MAX_FLIGHT_PLANS, || {
                format!("{} plans listed", f.plans.len())
            })?;
            let tracks = f.plans.iter().filter(|p| !p.north_m.is_empty()).count();
            check(tracks <= MAX_PLAN_TRACKS, || format!("{tracks} tracks"))?;
            for p in &f.plans {
                check(p.altitude_margin.is_finite() || p.kind == "homing", || {
                    format!("plan η {}", p.altitude_margin)
                })?;
                check(p.north_m.len() <= MAX_TRACK_SAMPLES, || {
                    format!("track of {}", p.north_m.len())
                })?;
                check(
                    all_finite(&p.north_m) && all_finite(&p.east_m) && all_finite(&p.height_agl_m),
                    || "track not finite".into(),
                )?;
            }
        }
        Err(e) => {
            check(matches!(e, Error::Flight { .. }), || {
                format!("simulate: {e:?}")
            })?;
            *tally
                .simulate_failed
                .entry(e.category().to_string())
                .or_insert(0) += 1;
        }
    }
    // A 3-run Monte Carlo with the paper's dispersions.
    let spec = CampaignSpec {
        runs: 3,
        seed: prepared.scenario.seed,
        ..CampaignSpec::default()
    };
    let mut campaign =
        Campaign::new(prepared, spec).map_err(|e| TestCaseError::fail(format!("campaign: {e}")))?;
    campaign.step(3);
    let s = campaign.statistics();
    let failed = campaign.results().iter().filter(|r| r.failed).count();
    check(
        s.runs + s.failed_runs == 3 && s.failed_runs == failed,
        || format!("{s:?}"),
    )?;
    check(campaign.failures().len() == failed, || {
        format!("{:?}", campaign.failures())
    })?;
    check(
        s.failures_by_reason.values().sum::<usize>() == failed,
        || format!("{s:?}"),
    )?;
    for f in campaign.failures() {
        check(f.reason != "unknown" && !f.error.is_empty(), || {
            format!("{f:?}")
        })?;
        *tally.runs_failed.entry(f.reason.clone()).or_insert(0) += 1;
    }
    tally.runs += 3;
    if s.runs > 0 {
        for (name, x) in [
            ("miss_mean_m", s.miss_mean_m),
            ("miss_max_m", s.miss_max_m),
            ("cep50_m", s.cep50_m),
            ("heading_error_mean_deg", s.heading_error_mean_deg),
            ("touchdown_vertical_mean_mps", s.touchdown_vertical_mean_mps),
            (
                "touchdown_horizontal_mean_mps",
                s.touchdown_horizontal_mean_mps,
            ),
        ] {
            check(x.is_finite(), || format!("campaign {name} = {x}"))?;
        }
    }
    Ok(())
}

fn share(n: usize, of: usize) -> String {
    format!("{n} ({:.1} %)", 100.0 * n as f64 / of.max(1) as f64)
}

impl Tally {
    fn add(&mut self, o: Tally) {
        self.cases += o.cases;
        self.plan_failed += o.plan_failed;
        self.runs += o.runs;
        for (mine, theirs) in [
            (&mut self.refused, o.refused),
            (&mut self.simulate_failed, o.simulate_failed),
            (&mut self.runs_failed, o.runs_failed),
        ] {
            for (k, v) in theirs {
                *mine.entry(k).or_insert(0) += v;
            }
        }
    }
}

/// Draws `ROBUSTNESS_CASES` scenarios (default 32) from a fixed-seed proptest generator and
/// checks them on `ROBUSTNESS_THREADS` threads (default 2); a failing case prints its scenario
/// document, which reproduces it (`parafoil simulate`, or `one_case`).
#[test]
fn random_valid_scenarios_give_finite_answers_or_typed_failures() {
    let env = |name: &str, default: usize| -> usize {
        std::env::var(name)
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(default)
    };
    let cases = env("ROBUSTNESS_CASES", 32);
    let threads = env("ROBUSTNESS_THREADS", 2).max(1);
    let rng = TestRng::deterministic_rng(RngAlgorithm::ChaCha);
    let mut runner = TestRunner::new_with_rng(Config::default(), rng);
    let strategy = scenario_strategy();
    let docs: Vec<Value> = (0..cases)
        .map(|_| strategy.new_tree(&mut runner).expect("a draw").current())
        .collect();
    let start = std::time::Instant::now();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results: Vec<(Tally, Vec<String>)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                let (docs, next) = (&docs, &next);
                scope.spawn(move || {
                    let mut tally = Tally::default();
                    let mut failures = Vec::new();
                    // A shared queue: the costly cases do not pile up on one thread.
                    while let Some(doc) =
                        docs.get(next.fetch_add(1, std::sync::atomic::Ordering::Relaxed))
                    {
                        let outcome =
                            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                                let mut t = Tally::default();
                                let r = one_case(doc, &mut t);
                                (t, r)
                            }));
                        match outcome {
                            Ok((t, Ok(()))) => tally.add(t),
                            Ok((t, Err(e))) => {
                                tally.add(t);
                                failures.push(format!("{e}: {doc}"));
                            }
                            Err(_) => failures.push(format!("panic: {doc}")),
                        }
                    }
                    (tally, failures)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a worker"))
            .collect()
    });
    let mut t = Tally::default();
    let mut failures = Vec::new();
    for (tally, f) in results {
        t.add(tally);
        failures.extend(f);
    }
    let valid = t.cases - t.refused.values().sum::<usize>();
    println!(
        "robustness: {} cases in {:.1} s on {threads} threads, {} valid ({} refused at validation: {:?})",
        t.cases,
        start.elapsed().as_secs_f64(),
        valid,
        t.refused.values().sum::<usize>(),
        t.refused
    );
    println!(
        "  plan failed (typed planning error): {}",
        share(t.plan_failed, valid)
    );
    let sim_failed: usize = t.simulate_failed.values().sum();
    println!(
        "  simulate failed: {} of the valid",
        share(sim_failed, valid)
    );
    for (reason, n) in &t.simulate_failed {
        println!("    {reason}: {}", share(*n, valid));
    }
    println!(
        "  Monte Carlo runs {}, failed {}: {}",
        t.runs,
        share(t.runs_failed.values().sum(), t.runs),
        t.runs_failed
            .iter()
            .map(|(r, n)| format!("{r} {}", share(*n, t.runs)))
            .collect::<Vec<_>>()
            .join(", ")
    );
    assert!(
        failures.is_empty(),
        "{} failing cases:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
