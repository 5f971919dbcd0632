//! `landing_flare` (issue 19, session 14): full brake a few seconds above the ground, with the
//! plans ending at the flare height short of the target by the float. Whole drops through
//! `api::simulate` and `api::plan`; measured figures are printed (`-- --nocapture`).

mod common;

use parafoil_planner::api::{self, FlightOutput, Prepared};

/// A drop of `preset` into the OTX sounding (a real one), released south-west of the target
/// (350 m for Parafoil 1, 1.1 km for Parafoil 2), with or without the flare.
fn drop_json(preset: &str, altitude: f64, longitudinal: bool, flare: bool) -> String {
    let offset = if preset == "parafoil-1" {
        -250.0
    } else {
        -800.0
    };
    let text =
        std::fs::read_to_string(common::soundings_dir().join("uwyo-otx-2021021112.html")).unwrap();
    serde_json::json!({
        "canopy": { "preset": preset },
        "wind": { "kind": "sounding", "text": text },
        "release": { "north_m": offset, "east_m": offset, "altitude_agl_m": altitude, "heading_deg": 45.0 },
        "longitudinal_control": longitudinal,
        "guidance_options": { "landing_flare": flare },
    })
    .to_string()
}

fn fly(json: &str) -> FlightOutput {
    api::simulate(&Prepared::from_json(json).unwrap()).unwrap()
}

const FLARE_PHASE: u8 = 5;

#[test]
fn the_flare_lands_softer_on_the_target() {
    // Measured (OTX sounding, no errors): Parafoil 1 from 400 m lands at 2.6 m/s of sink
    // instead of 3.9 m/s and 4.0 instead of 4.3 m/s over the ground, 0.04 m off (0.02 m without
    // the flare); Parafoil 2 from 1,200 m at 5.4 instead of 7.9 m/s and 12.1 instead of
    // 12.6 m/s, 0.69 m off (0.16 m). Each flares within 0.3 m of its nominal height.
    for (preset, altitude) in [("parafoil-1", 400.0), ("parafoil-2", 1200.0)] {
        let with = fly(&drop_json(preset, altitude, true, true));
        let without = fly(&drop_json(preset, altitude, true, false));
        println!(
            "{preset}: flare miss {:.2} m, touchdown {:.2}/{:.2} m/s; none {:.2} m, {:.2}/{:.2} m/s",
            with.miss_m,
            with.touchdown_horizontal_mps,
            with.touchdown_vertical_mps,
            without.miss_m,
            without.touchdown_horizontal_mps,
            without.touchdown_vertical_mps
        );
        assert!(with.miss_m < 1.0, "{preset}: {:.2} m", with.miss_m);
        assert!(without.miss_m < 1.0, "{preset}: {:.2} m", without.miss_m);
        assert!(
            with.touchdown_vertical_mps < 0.75 * without.touchdown_vertical_mps,
            "{preset}"
        );
        assert!(with.touchdown_horizontal_mps <= without.touchdown_horizontal_mps + 0.1);
        // The flare is the last phase, at full brake.
        assert_eq!(*with.phase.last().unwrap(), FLARE_PHASE, "{preset}");
        assert!(!without.phase.contains(&FLARE_PHASE));
        let last_brake = *with.brake.last().unwrap();
        let max_brake = with.brake.iter().copied().fold(f64::MIN, f64::max);
        assert_eq!(last_brake, max_brake, "{preset}");
        // It starts within the window of the canopy's flare height.
        let start = with.phase.iter().position(|&p| p == FLARE_PHASE).unwrap();
        let h = with.height_agl_m[start];
        let p = Prepared::from_json(&drop_json(preset, altitude, true, true)).unwrap();
        let nominal = parafoil_planner::model::flare::flare_height(&p.canopy, p.wind.density(0.0));
        let (lo, hi) = parafoil_planner::model::flare::FLARE_WINDOW;
        println!("{preset}: flare from {h:.1} m (nominal {nominal:.1} m)");
        assert!(
            h <= hi * nominal + 0.5 && h >= lo * nominal - 0.5,
            "{preset}: {h} m"
        );
    }
}

#[test]
fn no_flare_with_lateral_control_only() {
    // The brake is not the guidance's then: the flights with the switch on and off are the same.
    let with = fly(&drop_json("parafoil-1", 400.0, false, true));
    let without = fly(&drop_json("parafoil-1", 400.0, false, false));
    assert_eq!(with.hash, without.hash);
    assert!(with.brake.iter().all(|&b| b == with.brake[0]));
    assert!(!with.phase.contains(&FLARE_PHASE));
}

#[test]
fn plan_ends_at_the_flare_height_and_its_float_ends_on_the_target() {
    // `plan()` makes the guidance's first plan: it ends at the flare height, short of the
    // target, and the series go on with the float to touchdown.
    let p = Prepared::from_json(&drop_json("parafoil-1", 400.0, true, true)).unwrap();
    let plan = api::plan(&p).unwrap();
    let flown = fly(&drop_json("parafoil-1", 400.0, true, true));
    let nominal = parafoil_planner::model::flare::flare_height(&p.canopy, p.wind.density(0.0));
    assert!((plan.flare_height_m - nominal).abs() < 1e-9);
    let n = plan.north_m.len();
    assert_eq!(plan.tau_m.len(), n);
    assert_eq!(plan.heading_deg.len(), n);
    assert_eq!(plan.wind_fixed_x_m.len(), n);
    assert_eq!(plan.height_agl_m[n - 1], 0.0);
    let end = (plan.north_m[n - 1], plan.east_m[n - 1]);
    let landing = (libm::hypot(end.0, end.1), plan.height_agl_m[n - 9]);
    println!(
        "plan: float ends {:.2} m from the target, flare from {:.1} m",
        landing.0, landing.1
    );
    assert!(landing.0 < 2.0, "{end:?}");
    assert!((landing.1 - nominal).abs() < 0.5);
    // The guidance's first plan has the same margin (both plan from the flare height).
    let first = flown.initial_plan.unwrap();
    assert!(
        (first.altitude_margin - plan.altitude_margin).abs() < 0.05,
        "{} vs {}",
        first.altitude_margin,
        plan.altitude_margin
    );
    assert!((first.flare_height_m - nominal).abs() < 1e-9);
    // Without the flare (or with `paper`), no flare height and the plan ends on the ground.
    let none =
        api::plan(&Prepared::from_json(&drop_json("parafoil-1", 400.0, true, false)).unwrap())
            .unwrap();
    assert_eq!(none.flare_height_m, 0.0);
    assert!(none.tau_f_m > plan.tau_f_m + 0.9 * nominal);
}

/// A Parafoil 2 static-line drop from a C-130-like run-in over the OTX sounding, with or without
/// the flare, released at `at` (north, east) when given.
fn run_in_json(flare: bool, at: Option<(f64, f64)>) -> String {
    let mut doc: serde_json::Value =
        serde_json::from_str(&drop_json("parafoil-2", 1200.0, true, flare)).unwrap();
    doc["aircraft"] = serde_json::json!({ "ground_speed_mps": 60.0, "heading_deg": 45.0, "altitude_agl_m": 1200.0 });
    doc["deployment"] = serde_json::json!({ "preset": "static-line" });
    doc["run_in"] = serde_json::json!({ "through_north_m": 0.0, "through_east_m": 0.0, "half_length_m": 4000.0, "reserve": 0.5 });
    if let Some((n, e)) = at {
        doc["release"]["north_m"] = n.into();
        doc["release"]["east_m"] = e.into();
    }
    doc.to_string()
}

#[test]
fn drop_planning_counts_the_flare() {
    // The CARP, the release windows, the reach map and the margin map take η from the flare
    // height and the flare's offset, as the guidance's plans do: the CARP's η is the η of the
    // plan made from a release there, with the switch on or off.
    use parafoil_planner::drop_plan;
    let mut windows = Vec::new();
    for flare in [true, false] {
        let p = Prepared::from_json(&run_in_json(flare, None)).unwrap();
        let carp = drop_plan::carp(&p).unwrap();
        let expected = p.planned_flare().map_or(0.0, |f| f.height);
        assert_eq!(carp.flare_height_m, expected);
        assert_eq!(carp.flare_height_m > 30.0, flare, "{}", carp.flare_height_m);
        let c = carp.carp.unwrap();
        let at = Prepared::from_json(&run_in_json(flare, Some((c.point.north_m, c.point.east_m))))
            .unwrap();
        let plan = api::plan(&at).unwrap();
        println!(
            "flare {flare}: CARP η {:.4}, plan η {:.4}, window {:.1} s",
            c.point.altitude_margin, plan.altitude_margin, carp.windows[0].duration_s
        );
        assert!(
            (plan.altitude_margin - c.point.altitude_margin).abs() < 1e-6,
            "flare {flare}: plan {} vs CARP {}",
            plan.altitude_margin,
            c.point.altitude_margin
        );
        let map = drop_plan::reach_map(&p, None).unwrap();
        assert_eq!(map.flare_height_m, expected);
        windows.push((c.point.altitude_margin, carp.windows[0].duration_s));
    }
    // The 41 m the flare takes off the plans' height leave a smaller margin and a shorter window.
    let ((eta_on, window_on), (eta_off, window_off)) = (windows[0], windows[1]);
    assert!(eta_on < eta_off, "{eta_on} vs {eta_off}");
    assert!(window_on < window_off, "{window_on} vs {window_off}");
}

#[test]
fn margin_map_counts_the_flare() {
    // The margin map's η at a cell is the η of the plan made from a release at its centre
    // (the scenario's release height and heading), with the flare on or off.
    use parafoil_planner::planning::release::MarginMapSpec;
    let spec = MarginMapSpec {
        half_width_m: 1500.0,
        resolution: 3,
    };
    for flare in [true, false] {
        let json = drop_json("parafoil-2", 1200.0, true, flare);
        let p = Prepared::from_json(&json).unwrap();
        let map = api::margin_map(&p, &spec).unwrap();
        assert_eq!(map.flare_height_m > 30.0, flare);
        // Cell (0, 2): 1,000 m south and 1,000 m east of the target.
        let mut doc: serde_json::Value = serde_json::from_str(&json).unwrap();
        doc["release"]["north_m"] = (-1000.0).into();
        doc["release"]["east_m"] = 1000.0.into();
        let plan = api::plan(&Prepared::from_json(&doc.to_string()).unwrap()).unwrap();
        let eta = map.eta[2];
        println!(
            "flare {flare}: margin map η {eta:.4}, plan η {:.4}",
            plan.altitude_margin
        );
        assert!(
            (eta - plan.altitude_margin).abs() < 1e-6,
            "{eta} vs {}",
            plan.altitude_margin
        );
    }
}

#[test]
fn reach_realisations_flare_from_the_guidance_height_in_their_own_wind() {
    // The guidance's flare window is the nominal canopy's whatever the canopy, so every
    // realisation's plans end at the nominal flare height; its float, and so the offset of its
    // start, is its own canopy's in its biased wind: the offset moves with the wind bias by about
    // the flare's extra time over the glide it replaces.
    use parafoil_planner::drop_plan::ReachMapJob;
    use parafoil_planner::model::flare::FlareTable;
    use parafoil_planner::planning::reach;
    let p = Prepared::from_json(&run_in_json(true, None)).unwrap();
    let nominal = p.planned_flare().unwrap();
    let on = ReachMapJob::new(&p, None).unwrap();
    let off = ReachMapJob::new(
        &Prepared::from_json(&run_in_json(false, None)).unwrap(),
        None,
    )
    .unwrap();
    let spec = p.scenario.reach_map.unwrap_or_default();
    assert_eq!(on.realisations().len(), spec.realisations);
    assert_eq!(off.realisations().len(), spec.realisations);
    let (mut along_bias, mut bias_sq) = (0.0, 0.0);
    for (k, (r, r_off)) in on.realisations().iter().zip(off.realisations()).enumerate() {
        // Without the flare the plans lose the whole opening height.
        assert_eq!(r_off.plan_height, r_off.height);
        assert_eq!(r.height, r_off.height);
        assert!(
            (r.height - r.plan_height - nominal.height).abs() < 1e-9,
            "realisation {k}"
        );
        // The flare's own offset (the rest of the start is the same with or without it).
        let flare_offset = r.offset - r_off.offset;
        let bias = reach::draw(&spec, k).wind_bias;
        along_bias += (flare_offset - nominal.offset).dot(bias);
        bias_sq += bias.length_squared();
    }
    let slope = along_bias / bias_sq;
    let extra = FlareTable::new(&p.canopy, (1.0, 1.0), p.wind.density(0.0))
        .unwrap()
        .nominal_flare()
        .extra_duration();
    println!(
        "offset per m/s of wind bias {slope:.2} s; the nominal flare's extra time {extra:.2} s"
    );
    assert!(
        slope > 0.5 * extra && slope < 1.5 * extra,
        "{slope} vs {extra}"
    );
}
