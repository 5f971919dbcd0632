//! The paper experiment's options for ablations (issue 19): `cases` picks cells, and
//! `guidance_options` reach every cell's guidance; `Campaign::replay` flies one run of a cell
//! again, as the cell flew it. Built-in synthetic winds, a few drops per cell.

mod common;

use parafoil_planner::experiment::{self, parse_cases, ExperimentOptions, CASES};
use parafoil_planner::guidance::variant::Additions;
use parafoil_planner::montecarlo::RunResult;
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

#[test]
fn nearest_heading_relaxation_turns_downwind_landings_crosswind() {
    // Three drops of the experiment (p1-all, lateral + longitudinal, seed 1) in which the heading
    // relaxation, taking the candidate with the most η, lands them 116–178° off the required
    // heading at 12.8–17.7 m/s over the ground; taking the reachable heading nearest the required
    // one lands them 27–80° off at 3.9–10.2 m/s, all within 5 m of the target (0.3–3.6 m before).
    let winds = common::sounding_profiles();
    let case = CASES.iter().find(|c| c.id == "p1-all").unwrap();
    let campaign = |switch: bool| {
        let mut switches = GuidanceOptions::default();
        switches.set("relaxation_nearest_heading", switch).unwrap();
        let o = ExperimentOptions {
            runs: 1000,
            seed: 1,
            guidance_options: switches,
            ..Default::default()
        };
        experiment::case_campaign(case, &winds, &o, true, GuidanceKind::Adaptive).unwrap()
    };
    let (off, on) = (campaign(false), campaign(true));
    let mut record = FlightRecord::new();
    for run in [237, 491, 726] {
        let a = off.replay(run, &mut record).unwrap();
        let b = on.replay(run, &mut record).unwrap();
        println!(
            "run {run}: most η {:.0}° {:.1} m/s {:.1} m; nearest {:.0}° {:.1} m/s {:.1} m",
            a.heading_error_deg,
            a.touchdown_horizontal_mps,
            a.miss_m,
            b.heading_error_deg,
            b.touchdown_horizontal_mps,
            b.miss_m
        );
        assert!(a.heading_error_deg > 90.0, "run {run}: {a:?}");
        assert!(b.heading_error_deg < 90.0, "run {run}: {b:?}");
        assert!(b.touchdown_horizontal_mps < a.touchdown_horizontal_mps);
        assert!(b.miss_m < 5.0, "run {run}: {b:?}");
    }
}
