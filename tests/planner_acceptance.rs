//! Acceptance of the hybrid planner (paper Sec. IV, issue 4): random drops in the wind-fixed
//! frame with η spread over [0, 8] for Parafoil 1. Every reachable case must give a reference
//! that, replayed through the reduced model (eqs. 32–34), ends on the target; curvature stays
//! within the planning limit; and the τ spacing of the samples matches the glide slope k(κ) of
//! the commanded curvature (eq. 18). Rates are printed (`-- --nocapture`).
//!
//! Debug builds run the crate at opt-level 0, so the default tests use 16 cases; the full
//! 1,000-case gates are ignored in debug builds and run by `scripts/test.sh` in its
//! "acceptance gates" stage (`cargo test --profile fast --test planner_acceptance`).

use parafoil_planner::api::{self, Prepared};
use parafoil_planner::frames::wrap_pi;
use parafoil_planner::model::canopy::Performance;
use parafoil_planner::planning::dubins::{altitude_margin_for, Config};
use parafoil_planner::planning::energy_management::loiter_circle;
use parafoil_planner::planning::hybrid::{Plan, PlanKind, Planner, Thresholds};
use parafoil_planner::planning::min_energy::{self, MinEnergyProblem, MinEnergySolver};
use parafoil_planner::planning::reference::Reference;
use parafoil_planner::planning::sampling::replay;
use parafoil_planner::scenario::canopy::Preset;
use parafoil_planner::scenario::Scenario;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const SAMPLES: usize = 400;
const POSITION_TOLERANCE_M: f64 = 0.5;
const HEADING_TOLERANCE_RAD: f64 = 0.5 * core::f64::consts::PI / 180.0;

fn parafoil1() -> Performance {
    Preset::Parafoil1.canopy().performance(1.2)
}

/// One random drop: a start within ±2 km of the target, any heading, and τ_f giving an η drawn
/// uniformly from `eta_range`.
#[derive(Debug, Clone, Copy)]
struct Case {
    start: Config,
    tau_f: f64,
    eta: f64,
}

fn cases(perf: &Performance, n: usize, seed: u64, eta_range: (f64, f64)) -> Vec<Case> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let start = Config {
                x: rng.random_range(-2000.0..2000.0),
                y: rng.random_range(-2000.0..2000.0),
                psi: rng.random_range(0.0..core::f64::consts::TAU),
            };
            let eta_wanted = rng.random_range(eta_range.0..eta_range.1);
            let m = altitude_margin_for(perf, start, 0.0).expect("finite start");
            let tau_f = (m.tau_min + eta_wanted * m.tau_360).max(1.0);
            let eta = altitude_margin_for(perf, start, tau_f).expect("margin").eta;
            Case { start, tau_f, eta }
        })
        .collect()
}

/// The worst relative mismatch between Δτ and the horizontal path length of each interval times
/// k(κ). Between samples κ is linear in τ; the horizontal length is recovered from the chord and
/// the heading change as an arc (chord · (Δψ/2)/sin(Δψ/2)), and k is taken at the mean κ. Both
/// approximations are second order in the interval (Δψ ≲ 0.13 rad, κ changes by a few per cent
/// at most per interval), so 1 % relative (+1 mm) is a tolerance that still catches a wrong slope
/// (k_G vs k_T differ by 1/cos σ_max − 1 ≈ 8 % for Parafoil 1).
fn tau_spacing_error(perf: &Performance, reference: &Reference) -> f64 {
    let mut worst: f64 = 0.0;
    for w in reference.points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let dtau = b.tau - a.tau;
        if dtau <= 0.0 {
            continue;
        }
        let chord = libm::hypot(b.x - a.x, b.y - a.y);
        let half = 0.5 * libm::fabs(b.psi - a.psi);
        let length = if half > 1e-9 {
            chord * half / libm::sin(half)
        } else {
            chord
        };
        let predicted = length * perf.slope_for_curvature(0.5 * (a.curvature + b.curvature));
        let err = (libm::fabs(predicted - dtau) - 1e-3).max(0.0) / dtau;
        worst = worst.max(err);
    }
    worst
}

#[derive(Default, Debug)]
struct Tally {
    cases: usize,
    valid: usize,
    by_kind: [usize; 6],
    preferred_failed: usize,
    failures: Vec<String>,
    worst_position: f64,
    worst_heading_deg: f64,
    worst_curvature_ratio: f64,
    worst_spacing: f64,
}

fn kind_index(k: PlanKind) -> usize {
    match k {
        PlanKind::EnergyManagement => 0,
        PlanKind::MinimumControlEnergy => 1,
        PlanKind::ModifiedDubins => 2,
        PlanKind::Homing => 3,
        PlanKind::ShortDubins => 4,
        PlanKind::StretchedDubins => 5,
    }
}

fn preferred(eta: f64) -> PlanKind {
    if eta > 5.0 {
        PlanKind::EnergyManagement
    } else if eta > 1.0 {
        PlanKind::MinimumControlEnergy
    } else {
        PlanKind::ModifiedDubins
    }
}

/// Plans every case with one planner (warm starts carried over, as in flight) and checks it.
fn hybrid_acceptance(n: usize) -> Tally {
    let perf = parafoil1();
    let mut planner = Planner::new(perf, Thresholds::default(), SAMPLES);
    let mut plan = Plan::with_capacity(SAMPLES);
    let mut t = Tally::default();
    for (i, c) in cases(&perf, n, 4, (0.0, 8.0)).into_iter().enumerate() {
        if c.eta < 0.0 {
            continue;
        }
        t.cases += 1;
        // Cases are independent drops: no warm start from the previous, unrelated one.
        planner.reset();
        if let Err(f) = planner.plan(c.start, c.tau_f, c.tau_f, &mut plan) {
            t.failures
                .push(format!("case {i} η={:.3} {:?}: {:?}", c.eta, c.start, f));
            continue;
        }
        if plan.kind != preferred(c.eta) {
            t.preferred_failed += 1;
        }
        t.by_kind[kind_index(plan.kind)] += 1;
        let mut problems = Vec::new();
        if plan.kind == PlanKind::Homing || !plan.reachable {
            problems.push(format!(
                "kind {:?}, reachable {}",
                plan.kind, plan.reachable
            ));
        }
        let r = &plan.reference;
        let first = r.points[0];
        if libm::hypot(first.x - c.start.x, first.y - c.start.y) > 1e-6
            || libm::fabs(wrap_pi(first.psi - c.start.psi)) > 1e-9
            || first.tau != 0.0
        {
            problems.push(format!("starts at {first:?}"));
        }
        if libm::fabs(r.tau_end() - c.tau_f) > 1e-6 * c.tau_f.max(1.0) {
            problems.push(format!("ends at τ {} not {}", r.tau_end(), c.tau_f));
        }
        let rep = replay(&perf, r).expect("non-empty reference");
        let ratio = rep.max_curvature / perf.max_curvature();
        t.worst_curvature_ratio = t.worst_curvature_ratio.max(ratio);
        if ratio > 1.0 + 1e-9 {
            problems.push(format!("curvature {ratio:.6} × the limit"));
        }
        let spacing = tau_spacing_error(&perf, r);
        t.worst_spacing = t.worst_spacing.max(spacing);
        if spacing > 0.01 {
            problems.push(format!("τ spacing off by {:.3} %", 100.0 * spacing));
        }
        if plan.kind != PlanKind::EnergyManagement {
            let pos = libm::hypot(rep.end.x, rep.end.y);
            let head = libm::fabs(wrap_pi(rep.end.psi));
            t.worst_position = t.worst_position.max(pos);
            t.worst_heading_deg = t.worst_heading_deg.max(head.to_degrees());
            if pos > POSITION_TOLERANCE_M || head > HEADING_TOLERANCE_RAD {
                problems.push(format!(
                    "replay ends {pos:.3} m, {:.3}° off",
                    head.to_degrees()
                ));
            }
        }
        if problems.is_empty() {
            t.valid += 1;
        } else {
            t.failures.push(format!(
                "case {i} η={:.3} {:?} τ_f={:.1} {:?}: {}",
                c.eta,
                c.start,
                c.tau_f,
                plan.kind,
                problems.join("; ")
            ));
        }
    }
    println!(
        "hybrid planner: {}/{} valid ({:.2} %); kinds EM {} MCE {} MD {} homing {}; \
         fallbacks (kind ≠ the η-preferred one) {}",
        t.valid,
        t.cases,
        100.0 * t.valid as f64 / t.cases.max(1) as f64,
        t.by_kind[0],
        t.by_kind[1],
        t.by_kind[2],
        t.by_kind[3],
        t.preferred_failed
    );
    println!(
        "  worst replay end {:.4} m / {:.4}°, worst |κ|/κ_max {:.9}, worst τ-spacing error {:.4} %",
        t.worst_position,
        t.worst_heading_deg,
        t.worst_curvature_ratio,
        100.0 * t.worst_spacing
    );
    for f in &t.failures {
        println!("  FAIL {f}");
    }
    t
}

#[test]
fn hybrid_plans_are_valid_for_every_reachable_case() {
    let t = hybrid_acceptance(16);
    assert!(t.cases > 12);
    assert!(t.failures.is_empty(), "{} failures", t.failures.len());
    assert_eq!(t.valid, t.cases);
    // All three methods were exercised.
    assert!(t.by_kind[0] > 0 && t.by_kind[1] > 0 && t.by_kind[2] > 0);
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "optimised build only: scripts/test.sh runs it with --profile fast"
)]
fn hybrid_plans_are_valid_for_every_reachable_case_1000() {
    let t = hybrid_acceptance(1000);
    assert!(t.cases > 950);
    // Measured (opt-level 2): 1000/1000 (EM 373, MCE 507, MD 120, 1 fallback).
    assert!(t.failures.len() <= 1, "{} failures", t.failures.len());
}

/// The minimum-control-energy solver alone, cold (no warm start), on the cases with 1 < η ≤ 5.
fn min_energy_rate(n: usize) -> (usize, usize, Vec<String>) {
    let perf = parafoil1();
    let mut solver = MinEnergySolver::new(perf);
    let mut out = Vec::new();
    let (mut tried, mut converged) = (0, 0);
    let mut failures = Vec::new();
    for (i, c) in cases(&perf, n, 4, (0.0, 8.0)).into_iter().enumerate() {
        if !(c.eta > 1.0 && c.eta <= 5.0) {
            continue;
        }
        tried += 1;
        let problem = MinEnergyProblem {
            start: (c.start.x, c.start.y, c.start.psi),
            tau_f: c.tau_f,
            perf,
        };
        match solver.solve(&problem, None, SAMPLES, &mut out) {
            Ok(_) => {
                let check = min_energy::replay(&perf, problem.start, &out).expect("samples");
                if check.reaches_target() {
                    converged += 1;
                } else {
                    failures.push(format!(
                        "case {i} η={:.3}: converged but replay ends {:.3} m / {:.3}° off",
                        c.eta,
                        check.position_error,
                        check.heading_error.to_degrees()
                    ));
                }
            }
            Err(e) => failures.push(format!("case {i} η={:.3} {:?}: {e}", c.eta, c.start)),
        }
    }
    println!(
        "minimum-control-energy solver alone (cold): {converged}/{tried} converged ({:.2} %)",
        100.0 * converged as f64 / tried.max(1) as f64
    );
    for f in &failures {
        println!("  FAIL {f}");
    }
    (tried, converged, failures)
}

#[test]
fn min_energy_solver_convergence_rate() {
    let (tried, converged, _) = min_energy_rate(16);
    assert!(tried > 4);
    // Measured 6/6 on these 16 cases (99.8 % on the 1,000).
    assert!(converged as f64 >= 0.8 * tried as f64);
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "optimised build only: scripts/test.sh runs it with --profile fast"
)]
fn min_energy_solver_convergence_rate_1000() {
    let (tried, converged, _) = min_energy_rate(1000);
    assert!(tried > 400);
    // Target ≥ 99 %: measured 507/508 = 99.8 % (cold starts, 1 < η ≤ 5). The hybrid planner
    // covers the rest with the modified Dubins fallback.
    assert!(converged as f64 >= 0.99 * tried as f64);
}

#[test]
fn negative_margin_gives_homing() {
    let perf = parafoil1();
    let mut planner = Planner::new(perf, Thresholds::default(), SAMPLES);
    let mut plan = Plan::with_capacity(SAMPLES);
    let mut n = 0;
    for c in cases(&perf, 100, 9, (-3.0, -0.01)) {
        if c.eta >= 0.0 {
            continue;
        }
        n += 1;
        planner
            .plan(c.start, c.tau_f, c.tau_f, &mut plan)
            .expect("homing always plans");
        assert_eq!(plan.kind, PlanKind::Homing, "{c:?}");
        assert!(!plan.reachable && plan.altitude_margin < 0.0);
        // Homing heads straight for the target at the glide slope.
        let last = *plan.reference.points.last().unwrap();
        let d0 = libm::hypot(c.start.x, c.start.y);
        let d1 = libm::hypot(last.x, last.y);
        assert!(d1 < d0, "{c:?}");
        assert!(plan.reference.points.iter().all(|p| p.curvature == 0.0));
    }
    assert!(n > 80);
}

#[test]
fn api_reports_an_unreachable_release() {
    let json = r#"{
        "wind": { "kind": "constant", "from_deg": 0, "speed_mps": 0 },
        "final_heading_deg": 0,
        "release": { "north_m": 3000, "east_m": 0, "altitude_agl_m": 200, "heading_deg": 0 }
    }"#;
    let prepared = Prepared::new(Scenario::from_json(json).unwrap()).unwrap();
    let out = api::plan(&prepared).unwrap();
    assert_eq!(out.kind, "homing");
    assert!(!out.reachable && out.altitude_margin < 0.0);
    // The same release from 2 km up is reachable.
    let json = json.replace("200, \"heading", "2000, \"heading");
    let out = api::plan(&Prepared::new(Scenario::from_json(&json).unwrap()).unwrap()).unwrap();
    assert!(out.reachable && out.altitude_margin > 0.0, "{}", out.kind);
}

#[test]
fn energy_management_loiters_on_its_circle() {
    let perf = parafoil1();
    let mut planner = Planner::new(perf, Thresholds::default(), SAMPLES);
    let mut plan = Plan::with_capacity(SAMPLES);
    let mut n = 0;
    let mut least_share: f64 = 1.0;
    for c in cases(&perf, 60, 11, (5.05, 12.0)) {
        if c.eta <= 5.0 {
            continue;
        }
        n += 1;
        planner.plan(c.start, c.tau_f, c.tau_f, &mut plan).unwrap();
        assert_eq!(plan.kind, PlanKind::EnergyManagement, "{c:?}");
        let pts = &plan.reference.points;
        let first = pts[0];
        assert!(libm::hypot(first.x - c.start.x, first.y - c.start.y) < 1e-6);
        assert!(libm::fabs(wrap_pi(first.psi - c.start.psi)) < 1e-9);
        assert!((plan.reference.tau_end() - c.tau_f).abs() < 1e-6 * c.tau_f);
        // The tail on the loiter circle, at the loiter curvature.
        let (centre, r) = loiter_circle(&perf, c.start);
        let last = *pts.last().unwrap();
        let on_circle = |p: &parafoil_planner::planning::reference::ReferencePoint| {
            (libm::hypot(p.x - centre.x, p.y - centre.y) - r).abs() < 1e-6 * r
                && (p.curvature - last.curvature).abs() < 1e-12
        };
        assert!(on_circle(&last) && (last.curvature.abs() - 1.0 / r).abs() < 1e-12);
        let entry = pts.iter().rposition(|p| !on_circle(p)).map_or(0, |i| i + 1);
        let loiter_tau = c.tau_f - pts[entry].tau;
        // After entry it never leaves the circle (by construction of `entry`), and the loiter
        // takes a real share of the excess altitude.
        let share = loiter_tau / (c.tau_f - plan.tau_min);
        least_share = least_share.min(share);
        assert!(
            loiter_tau > plan.tau_360,
            "{c:?}: loiter only {loiter_tau:.1} m"
        );
        // The reference is dynamically consistent.
        let rep = replay(&perf, &plan.reference).unwrap();
        assert!(rep.max_deviation < 0.5, "{c:?}: {}", rep.max_deviation);
        assert!(
            libm::hypot(rep.end.x - last.x, rep.end.y - last.y) < POSITION_TOLERANCE_M,
            "{c:?}"
        );
    }
    println!("energy management: {n} cases, least loiter share of τ_f − τ_min {least_share:.3}");
    assert!(n > 50);
}
