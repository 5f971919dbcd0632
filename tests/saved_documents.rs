//! Documents already in users' hands keep loading: a scenario file saved by the page's "Save
//! scenario" (tests/data/page-saved-scenario.json, made with www/js/state.js `toScenario` at the
//! commit that added it; tests/data/SOURCES.md) is read with every value it holds. The checks
//! read the Rust values, not JSON names, so they keep holding when a field is renamed and the
//! old name stays an alias (issue 16's `_ms` → `_mps`).

use parafoil_planner::api::Prepared;

fn saved() -> Prepared {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/page-saved-scenario.json"
    ))
    .expect("tests/data/page-saved-scenario.json");
    Prepared::from_json(&text).expect("the page's saved scenario loads")
}

#[test]
fn a_scenario_saved_by_the_page_loads_with_every_value_it_holds() {
    let p = saved();
    // canopy overrides: airspeed_ms, mass_kg.
    assert_eq!(p.canopy.airspeed, 13.5);
    assert_eq!(p.canopy.mass, 130.0);
    // wind table levels: height_agl_m, from_deg, speed_ms (the 1,500 m level clipped by the cap).
    let speeds: Vec<(f64, f64)> = p
        .wind
        .levels()
        .map(|l| (l.height_agl, l.toward.length()))
        .collect();
    let at = |h: f64| speeds.iter().find(|(z, _)| *z == h).map(|(_, s)| *s);
    assert!((at(0.0).unwrap() - 4.0).abs() < 1e-12, "{speeds:?}");
    assert!((at(300.0).unwrap() - 7.0).abs() < 1e-12, "{speeds:?}");
    assert!((at(1500.0).unwrap() - 12.0).abs() < 1e-12, "{speeds:?}");
    // wind_speed_cap_ms, errors.gust_ms, campaign.gust_ms and runs, aircraft.ground_speed_ms.
    let s = &p.scenario;
    assert_eq!(s.wind_speed_cap_ms, Some(12.0));
    assert_eq!(s.errors.gust_ms, 0.5);
    let campaign = s.campaign.expect("the campaign block");
    assert_eq!((campaign.runs, campaign.gust_ms), (20, 0.5));
    assert_eq!(s.aircraft.expect("aircraft").ground_speed_ms, 55.0);
    assert!(s.run_in.is_some() && s.deployment.is_some());
}

#[test]
fn the_saved_scenario_plans() {
    let plan = parafoil_planner::api::plan(&saved()).expect("plans");
    assert!(plan.altitude_margin.is_finite());
}
