//! CARP and release window: on 500 random run-ins every window end is a reach / no-reach
//! boundary within 1 s of track time, checked by flying the planning model (a fresh scenario
//! released at the point: deployment, wind-fixed start, minimum-altitude Dubins η) from just
//! inside and just outside (η from the flare height of the default guidance, which flares); the
//! CARP lies inside a window.

use glam::DVec2;
use parafoil_planner::api::Prepared;
use parafoil_planner::drop_plan;
use parafoil_planner::model::flare::plan_from;
use parafoil_planner::planning::dubins::{altitude_margin_for, Config};
use parafoil_planner::scenario::Scenario;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn scenario(rng: &mut ChaCha8Rng) -> Scenario {
    let text = format!(
        r#"{{
        "canopy": {{ "preset": "parafoil-1" }},
        "wind": {{ "kind": "table", "levels": [
            {{ "height_agl_m": 0, "from_deg": {}, "speed_mps": {} }},
            {{ "height_agl_m": 2000, "from_deg": {}, "speed_mps": {} }} ] }},
        "aircraft": {{ "ground_speed_mps": {}, "heading_deg": {}, "altitude_agl_m": {} }},
        "deployment": {{ "preset": "{}" }},
        "run_in": {{ "through_north_m": {}, "through_east_m": {}, "half_length_m": {}, "reserve": {} }}
    }}"#,
        rng.random_range(0.0..360.0),
        rng.random_range(0.0..8.0),
        rng.random_range(0.0..360.0),
        rng.random_range(0.0..15.0),
        rng.random_range(30.0..90.0),
        rng.random_range(0.0..360.0),
        rng.random_range(300.0..1800.0),
        if rng.random_bool(0.8) {
            "static-line"
        } else {
            "drogue-delayed"
        },
        rng.random_range(-1500.0..1500.0),
        rng.random_range(-1500.0..1500.0),
        rng.random_range(1000.0..5000.0),
        [0.0, 0.5, 2.0][rng.random_range(0..3)],
    );
    Scenario::from_json(&text).unwrap()
}

/// η of a release at `point`, by a scenario built afresh (the deployment integrated again).
fn eta_released_at(s: &Scenario, point: DVec2) -> f64 {
    let mut s = s.clone();
    s.release.north_m = point.x;
    s.release.east_m = point.y;
    let p = match Prepared::new(s) {
        Ok(p) => p,
        Err(_) => return f64::NAN, // the payload reached the ground: unreachable
    };
    let (ground, h, _) = p.canopy_start();
    // From where the guidance's plans start and down to its flare height (`adaptive` flares).
    let (start, tau_f) = plan_from(
        p.planned_flare().as_ref(),
        p.drift.to_wind_fixed(ground, h),
        h,
    );
    let q = p.frame.to_planning(start);
    let config = Config {
        x: q.x,
        y: q.y,
        psi: p.release_config().psi,
    };
    altitude_margin_for(&p.performance(h), config, tau_f).map_or(f64::NAN, |m| m.eta)
}

#[test]
fn window_ends_are_reach_boundaries_and_the_carp_is_inside() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let (mut with_window, mut boundaries) = (0, 0);
    for case in 0..500 {
        let s = scenario(&mut rng);
        let prepared = Prepared::new(s.clone()).unwrap();
        let (result, run_in, _) = drop_plan::carp_core(&prepared).unwrap();
        let reserve = s.run_in.unwrap().reserve;
        let v = run_in.ground_speed;
        // 0.5 s either side of each boundary: inside reaches, outside does not.
        let half = 0.5 * v;
        for w in &result.windows {
            assert!(w.green.distance_m <= w.red.distance_m);
            let ends = [
                (w.green.distance_m, -1.0, w.open_at_entry),
                (w.red.distance_m, 1.0, w.open_at_end),
            ];
            for (s_end, outward, open) in ends {
                if open {
                    continue;
                }
                boundaries += 1;
                // Inside by a quarter of the window when it is shorter than 1 s.
                let inward = half.min(0.5 * (w.red.distance_m - w.green.distance_m));
                let inside = eta_released_at(&s, run_in.point(s_end - outward * inward));
                let outside = eta_released_at(&s, run_in.point(s_end + outward * half));
                assert!(
                    inside >= reserve,
                    "case {case}: inside {inside} < {reserve} at {s_end}"
                );
                assert!(
                    outside.is_nan() || outside < reserve,
                    "case {case}: outside {outside} ≥ {reserve} at {s_end}"
                );
                // And the end itself is within the bisection tolerance of the crossing.
                let just_out = eta_released_at(&s, run_in.point(s_end + outward * 0.01 * v));
                assert!(
                    just_out.is_nan() || just_out < reserve,
                    "case {case}: 0.01 s outside still reaches"
                );
            }
        }
        match (&result.carp, result.carp_window()) {
            (Some(c), Some(_)) => {
                with_window += 1;
                assert!(c.altitude_margin >= reserve, "case {case}");
                let again = eta_released_at(&s, DVec2::new(c.north_m, c.east_m));
                assert!(
                    (again - c.altitude_margin).abs() < 1e-9,
                    "case {case}: {again} vs {c:?}"
                );
            }
            (None, None) => assert!(result.windows.is_empty(), "case {case}"),
            _ => panic!("case {case}: CARP outside every window: {result:?}"),
        }
    }
    // The cases exercise both outcomes and real boundaries.
    assert!(with_window > 100 && with_window < 500, "{with_window}");
    assert!(boundaries > 200, "{boundaries}");
}

#[test]
fn carp_needs_aircraft_and_run_in() {
    let e = Scenario::from_json(
        r#"{"wind": {"kind": "constant", "from_deg": 0, "speed_mps": 0},
            "run_in": {"entry_north_m": 0, "entry_east_m": 0, "length_m": 100}}"#,
    )
    .unwrap_err();
    assert!(e.to_string().contains("run_in"), "{e}");
    let p = Prepared::from_json(
        r#"{"wind": {"kind": "constant", "from_deg": 0, "speed_mps": 0},
            "aircraft": {"ground_speed_mps": 60, "heading_deg": 0, "altitude_agl_m": 1000},
            "run_in": {"entry_north_m": 0, "entry_east_m": 0, "length_m": 100, "half_length_m": 5}}"#,
    )
    .unwrap();
    let e = drop_plan::carp(&p).unwrap_err();
    assert!(e.to_string().contains("run_in"), "{e}");
}

#[test]
fn old_documents_load_and_fly_from_the_release() {
    let p = Prepared::from_json(
        r#"{"wind": {"kind": "constant", "from_deg": 270, "speed_mps": 5},
            "release": {"north_m": -300, "east_m": -200, "altitude_agl_m": 600, "heading_deg": 45}}"#,
    )
    .unwrap();
    assert!(p.drop.is_none());
    let (start, h, _) = p.canopy_start();
    assert_eq!((start, h), (DVec2::new(-300.0, -200.0), 600.0));
    // Serialised as before: no drop-planning fields appear.
    let text = serde_json::to_string(&p.scenario).unwrap();
    assert!(
        !text.contains("aircraft") && !text.contains("run_in"),
        "{text}"
    );
}
