use super::*;
use crate::scenario::canopy::Preset;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn planner(short_middle_ccc: bool, stay_near_target: bool) -> Planner {
    let c = Preset::Parafoil1.canopy();
    let mut p = Planner::new(
        c.performance(c.reference_density),
        Thresholds::default(),
        200,
    );
    p.short_middle_ccc = short_middle_ccc;
    p.stay_near_target = stay_near_target;
    p
}

/// Random starts within `radius` of the target with η in `band`: (start, τ_f).
fn starts(seed: u64, radius: f64, band: (f64, f64), n: usize) -> Vec<(Config, f64)> {
    let p = planner(true, true);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let start = Config::new(
                rng.random_range(-radius..radius),
                rng.random_range(-radius..radius),
                rng.random_range(0.0..crate::frames::TWO_PI),
            );
            let m = p.margin(start, 0.0).unwrap();
            (
                start,
                m.tau_min + rng.random_range(band.0..band.1) * m.tau_360,
            )
        })
        .collect()
}

#[test]
fn short_middle_switch_adds_the_ccc_branch() {
    // Near the target with η ≤ 1 some starts are reached only by the short-middle branch:
    // with the switch off those plans fall back to minimum control energy (or fail).
    let mut found = 0;
    for (start, tau_f) in starts(5, 60.0, (0.0, 1.0), 400) {
        let c = Preset::Parafoil1.canopy();
        let perf = c.performance(c.reference_density);
        let with = modified_dubins::modified_dubins(&perf, start, Config::ORIGIN, tau_f);
        let Ok(md) = with else { continue };
        if !md.short_middle {
            continue;
        }
        found += 1;
        let mut on = Plan::with_capacity(200);
        let mut off = Plan::with_capacity(200);
        assert!(planner(true, true).try_plan(start, tau_f, tau_f, &mut on));
        assert_eq!(on.kind, PlanKind::ModifiedDubins);
        let planned = planner(false, true).try_plan(start, tau_f, tau_f, &mut off);
        assert!(
            !planned || off.kind != PlanKind::ModifiedDubins,
            "{start:?}"
        );
    }
    assert!(found > 0, "no start needed the short-middle branch");
}

#[test]
fn stay_near_switch_changes_the_winding() {
    // 1 < η ≤ 5 near the target: several windings converge, and the preference picks one.
    let (mut differ, mut total, mut nearer) = (0, 0, 0);
    for (start, tau_f) in starts(9, 150.0, (1.5, 4.5), 30) {
        let mut near = Plan::with_capacity(200);
        let mut least = Plan::with_capacity(200);
        let a = planner(true, true).try_plan(start, tau_f, tau_f, &mut near);
        let b = planner(true, false).try_plan(start, tau_f, tau_f, &mut least);
        if !(a && b)
            || near.kind != PlanKind::MinimumControlEnergy
            || least.kind != PlanKind::MinimumControlEnergy
        {
            continue;
        }
        total += 1;
        let far = |p: &Plan| {
            p.reference
                .points
                .iter()
                .map(|q| libm::hypot(q.x, q.y))
                .fold(0.0, f64::max)
        };
        if near.reference.points != least.reference.points {
            differ += 1;
            // The stay-near winding is ranked by its farthest point: mostly the nearer one.
            if far(&near) <= far(&least) + 1.0 {
                nearer += 1;
            }
        }
    }
    println!("{differ} of {total} minimum-control-energy plans differ, {nearer} nearer");
    assert!(total > 10 && differ > 0 && 2 * nearer > differ);
}

#[test]
fn short_dubins_flies_the_least_altitude_path_compressed_onto_the_altitude_left() {
    let mut checked = 0;
    for (start, tau_f) in starts(13, 400.0, (-SHORT_DUBINS_MARGIN, 0.0), 40) {
        let mut on = planner(true, true);
        on.short_dubins = Some(SHORT_DUBINS_MARGIN);
        let margin = on.margin(start, tau_f).unwrap();
        assert!(margin.eta < 0.0 && margin.eta >= -SHORT_DUBINS_MARGIN);
        // (400 m out the path is far longer than the altitude missing: the floor holds.)
        assert!(tau_f >= (1.0 - SHORT_DUBINS_MARGIN) * margin.tau_min);
        let mut plan = Plan::with_capacity(200);
        assert!(on.try_plan(start, tau_f, tau_f, &mut plan));
        assert_eq!(plan.kind, PlanKind::ShortDubins);
        assert!(!plan.reachable && plan.altitude_margin == margin.eta);
        // From the start to the target on the final heading, over the altitude there is.
        let scale = check_scaled_path(&plan, &margin, start, tau_f);
        assert!(scale < 1.0);
        // Off (the paper), the same start homes.
        let mut homing = Plan::with_capacity(200);
        assert!(planner(true, true).try_plan(start, tau_f, tau_f, &mut homing));
        assert_eq!(homing.kind, PlanKind::Homing);
        checked += 1;
    }
    assert_eq!(checked, 40);
}

#[test]
fn short_dubins_leaves_other_margins_alone() {
    // Further out of reach than the window: homing, with the switch on too.
    for (start, tau_f) in starts(17, 400.0, (-1.0, -SHORT_DUBINS_MARGIN - 1e-6), 20) {
        let mut on = planner(true, true);
        on.short_dubins = Some(SHORT_DUBINS_MARGIN);
        let mut plan = Plan::with_capacity(200);
        assert!(on.try_plan(start, tau_f, tau_f, &mut plan));
        assert_eq!(plan.kind, PlanKind::Homing);
    }
    // In reach: the same plan bit for bit.
    for (start, tau_f) in starts(19, 300.0, (0.0, 1.0), 20) {
        let mut on = planner(true, true);
        on.short_dubins = Some(SHORT_DUBINS_MARGIN);
        let (mut a, mut b) = (Plan::with_capacity(200), Plan::with_capacity(200));
        let planned_on = on.try_plan(start, tau_f, tau_f, &mut a);
        let planned_off = planner(true, true).try_plan(start, tau_f, tau_f, &mut b);
        assert_eq!(planned_on, planned_off);
        if planned_on {
            assert_eq!(a, b);
        }
    }
    // Inside the window but with more than a fifth of the path's own altitude missing (near
    // the ground, where τ_min is under a turn's height): homing, not a squeezed path.
    let c = Preset::Parafoil1.canopy();
    let perf = c.performance(c.reference_density);
    let near = Config::new(-40.0, 5.0, 0.3);
    let tau_min = dubins::altitude_margin_for(&perf, near, 0.0)
        .unwrap()
        .tau_min;
    let tau_360 = perf.tau_360();
    assert!(tau_min < 0.5 * tau_360, "{tau_min} {tau_360}");
    // Missing: more than m τ_min, less than m τ_360.
    let tau_f = tau_min - 0.5 * SHORT_DUBINS_MARGIN * (tau_min + tau_360);
    let mut on = planner(true, true);
    on.short_dubins = Some(SHORT_DUBINS_MARGIN);
    assert!(on.margin(near, tau_f).unwrap().eta >= -SHORT_DUBINS_MARGIN);
    let mut plan = Plan::with_capacity(200);
    assert!(on.try_plan(near, tau_f, tau_f, &mut plan));
    assert_eq!(plan.kind, PlanKind::Homing);
    // A τ_min that is no altitude gives no compressed path: the planner homes.
    let mut margin =
        dubins::altitude_margin_for(&perf, Config::new(-300.0, 50.0, 0.5), 10.0).unwrap();
    margin.tau_min = 0.0;
    let mut out = Reference::with_capacity(10);
    assert!(scaled_dubins_reference(&perf, &margin, 10.0, 20, &mut out).is_err());
    assert!(out.points.is_empty());
}

/// Starts a little high on final approach (behind the target, near its line, heading roughly
/// at it) where modified Dubins finds no radius and minimum control energy does not converge:
/// the stretched Dubins path is flown; without the switch (the paper) there is no plan.
#[test]
fn stretched_dubins_flies_the_least_altitude_path_stretched_where_nothing_else_plans() {
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let mut checked = 0;
    for _ in 0..400 {
        let start = Config::new(
            rng.random_range(-150.0..-40.0),
            rng.random_range(-20.0..20.0),
            rng.random_range(-0.6..0.6),
        );
        let p = planner(true, true);
        let m = p.margin(start, 0.0).unwrap();
        let tau_f = m.tau_min * (1.0 + rng.random_range(0.0..STRETCHED_DUBINS_MARGIN));
        let mut paper = Plan::with_capacity(200);
        if p.clone().try_plan(start, tau_f, tau_f, &mut paper) {
            continue;
        }
        let mut on = planner(true, true);
        on.stretched_dubins = Some(STRETCHED_DUBINS_MARGIN);
        let margin = on.margin(start, tau_f).unwrap();
        assert!(margin.eta >= 0.0 && margin.eta <= 1.0, "{}", margin.eta);
        let mut plan = Plan::with_capacity(200);
        assert!(on.try_plan(start, tau_f, tau_f, &mut plan));
        assert_eq!(plan.kind, PlanKind::StretchedDubins);
        assert!(plan.reachable && plan.altitude_margin == margin.eta);
        let scale = check_scaled_path(&plan, &margin, start, tau_f);
        assert!((1.0..=1.0 + STRETCHED_DUBINS_MARGIN).contains(&scale));
        // More altitude than the margin allows: still no plan.
        let high = margin.tau_min * (1.0 + STRETCHED_DUBINS_MARGIN) + 1e-6;
        let mut none = Plan::with_capacity(200);
        let planned = on.try_plan(start, high, high, &mut none);
        assert!(!planned || none.kind != PlanKind::StretchedDubins);
        checked += 1;
    }
    // Such starts are common on final: the paper planner had no plan for these.
    println!("{checked} starts with no paper plan");
    assert!(checked >= 20, "{checked}");
}

/// Where the paper's methods plan, the switch changes nothing, bit for bit.
#[test]
fn stretched_dubins_leaves_plannable_starts_alone() {
    let mut compared = 0;
    for (start, tau_f) in starts(29, 300.0, (0.0, 2.0), 60) {
        let mut on = planner(true, true);
        on.stretched_dubins = Some(STRETCHED_DUBINS_MARGIN);
        let (mut a, mut b) = (Plan::with_capacity(200), Plan::with_capacity(200));
        let planned_off = planner(true, true).try_plan(start, tau_f, tau_f, &mut b);
        let planned_on = on.try_plan(start, tau_f, tau_f, &mut a);
        if planned_off {
            assert!(planned_on);
            assert_eq!(a, b);
            compared += 1;
        }
    }
    assert!(compared >= 50, "{compared}");
}

/// The short and stretched plans: from `start` to the target on the final heading over `tau_f`,
/// every sample the least-altitude Dubins path's point at the unscaled τ. Returns the scale.
fn check_scaled_path(plan: &Plan, margin: &dubins::Margin, start: Config, tau_f: f64) -> f64 {
    let points = &plan.reference.points;
    let (first, last) = (points[0], *points.last().unwrap());
    assert_eq!(first.tau, 0.0);
    assert!((first.x - start.x).abs() < 1e-9 && (first.y - start.y).abs() < 1e-9);
    assert!(
        (last.tau - tau_f).abs() < 1e-9 * tau_f,
        "{} {tau_f}",
        last.tau
    );
    assert!(libm::hypot(last.x, last.y) < 1e-6, "{last:?}");
    assert!(crate::frames::wrap_pi(last.psi).abs() < 1e-9, "{last:?}");
    let scale = tau_f / margin.tau_min;
    for q in points {
        let on_path = margin.path.point_at(q.tau / scale);
        assert!(
            libm::hypot(q.x - on_path.x, q.y - on_path.y) < 1e-6,
            "{q:?}"
        );
    }
    scale
}

/// With a final glide every plan but homing and energy management is the plan from the start moved the glide's
/// distance along the final heading to the target, with the glide's height less, moved back,
/// and then the glide: wings level on the final heading to the target over its height.
#[test]
fn final_glide_ends_the_plans_to_the_target_in_a_straight_glide() {
    let mut kinds = std::collections::BTreeSet::new();
    for (start, tau_f) in starts(31, 600.0, (-0.3, 6.0), 80) {
        let mut on = planner(true, true);
        on.final_glide_s = Some(3.0);
        on.short_dubins = Some(SHORT_DUBINS_MARGIN);
        let glide = FinalGlide::of(&on.performance, 3.0).unwrap();
        let Some((moved, path_tau)) = glide.path_start(start, tau_f) else {
            continue;
        };
        // η is the path's to the glide's start.
        let mut off = on.clone();
        off.final_glide_s = None;
        assert_eq!(
            on.margin(start, tau_f).unwrap(),
            off.margin(moved, path_tau).unwrap()
        );
        let (mut with, mut path) = (Plan::with_capacity(200), Plan::with_capacity(200));
        let planned = on.try_plan(start, tau_f, tau_f, &mut with);
        assert_eq!(planned, off.try_plan(moved, tau_f, path_tau, &mut path));
        if !planned {
            continue;
        }
        kinds.insert(with.kind.id());
        assert_eq!(with.kind, path.kind);
        assert_eq!(with.tau_f, tau_f);
        let points = &with.reference.points;
        if matches!(with.kind, PlanKind::Homing | PlanKind::EnergyManagement) {
            // Planned from the start itself, with all of τ_f, and no glide.
            let mut plain = Reference::with_capacity(300);
            if with.kind == PlanKind::Homing {
                homing_reference(&on.performance, start, tau_f, 200, &mut plain);
            } else {
                energy_management::plan(&on.performance, start, tau_f, 200, &mut plain).unwrap();
            }
            assert!(with.reference.points == plain.points, "{:?}", with.kind);
            continue;
        }
        let n = path.reference.points.len();
        assert_eq!(points.len(), n + 2);
        for (a, b) in points.iter().zip(&path.reference.points) {
            assert_eq!((a.tau, a.y, a.psi, a.bank), (b.tau, b.y, b.psi, b.bank));
            assert!((a.x - (b.x - glide.distance)).abs() < 1e-9);
        }
        let (level, end) = (points[n], points[n + 1]);
        let path_end = path.reference.points[n - 1].tau;
        assert!((path_end - path_tau).abs() < 1e-9 * tau_f);
        assert_eq!(
            (level.tau, level.curvature, level.bank),
            (path_end, 0.0, 0.0)
        );
        assert_eq!((end.tau, end.curvature, end.bank), (tau_f, 0.0, 0.0));
        assert!(libm::hypot(end.x, end.y) < 1e-6, "{end:?}");
        assert!(crate::frames::wrap_pi(end.psi).abs() < 1e-6, "{end:?}");
    }
    // Energy management, minimum control energy, modified Dubins, the short plan and homing.
    println!("{kinds:?}");
    assert!(kinds.len() >= 4, "{kinds:?}");
}
