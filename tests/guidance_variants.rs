//! The paper guidance's variants (issue 17): `paper` is the published algorithm, `adaptive` is
//! the paper plus every addition, and each addition is a switch (`guidance_options`) that
//! changes what it says it changes. Whole flights through `api::simulate` for the equality and
//! the flight-level effects; single guidance cycles of `PaperGuidance` for the cycle-level ones.

use glam::DVec2;
use parafoil_planner::api::{self, FlightOutput, Prepared};
use parafoil_planner::guidance::paper::{PaperGuidance, PaperGuidanceConfig};
use parafoil_planner::guidance::variant::{Additions, PaperSettings};
use parafoil_planner::guidance::{GuidanceLaw, Navigation};
use parafoil_planner::scenario::canopy::Preset;
use parafoil_planner::wind::profile::WindProfile;

/// A scenario with every error on, so that every addition has something to do.
fn scenario(guidance: &str, options: &str, lateral_only: bool) -> String {
    format!(
        r#"{{ "canopy": {{ "preset": "parafoil-1" }}, "guidance": "{guidance}",
             "guidance_options": {{ {options} }},
             "wind": {{ "kind": "constant", "from_deg": 270, "speed_mps": 5 }},
             "release": {{ "north_m": -300, "east_m": -200, "altitude_agl_m": 600, "heading_deg": 45 }},
             "longitudinal_control": {},
             "errors": {{ "navigation": true, "wind_error_fraction": 0.2, "mass_factor": 1.05 }},
             "seed": 7 }}"#,
        !lateral_only
    )
}

fn fly(json: &str) -> FlightOutput {
    api::simulate(&Prepared::from_json(json).unwrap()).unwrap()
}

fn all_switches(on: bool) -> String {
    Additions::NAMES
        .iter()
        .map(|n| format!("\"{n}\": {on}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn same_flight(a: &FlightOutput, b: &FlightOutput) -> bool {
    a.hash == b.hash
        && a.t_s.len() == b.t_s.len()
        && a.north_m
            .iter()
            .zip(&b.north_m)
            .chain(a.east_m.iter().zip(&b.east_m))
            .all(|(x, y)| x.to_bits() == y.to_bits())
}

#[test]
fn all_switches_on_is_adaptive_and_all_off_is_paper() {
    for lateral_only in [false, true] {
        let adaptive = fly(&scenario("adaptive", "", lateral_only));
        let paper = fly(&scenario("paper", "", lateral_only));
        let paper_all_on = fly(&scenario("paper", &all_switches(true), lateral_only));
        let adaptive_all_off = fly(&scenario("adaptive", &all_switches(false), lateral_only));
        assert!(
            same_flight(&adaptive, &paper_all_on),
            "lateral only {lateral_only}"
        );
        assert!(
            same_flight(&paper, &adaptive_all_off),
            "lateral only {lateral_only}"
        );
        assert!(!same_flight(&adaptive, &paper));
        // The default guidance is adaptive.
        let default =
            fly(&scenario("adaptive", "", lateral_only).replace(r#""guidance": "adaptive","#, ""));
        assert!(same_flight(&default, &adaptive));
        println!(
            "lateral only {lateral_only}: adaptive miss {:.2} m, paper miss {:.2} m",
            adaptive.miss_m, paper.miss_m
        );
    }
}

#[test]
fn every_switch_changes_the_flight_it_applies_to() {
    // Each switch, toggled alone from adaptive, changes the flight (in the lateral-only mode for
    // the switches that only act there).
    for name in Additions::NAMES {
        let lateral_only = matches!(name, "periodic_replanning" | "lateral_final_glide");
        let base = fly(&scenario("adaptive", "", lateral_only));
        let off = fly(&scenario(
            "adaptive",
            &format!("\"{name}\": false"),
            lateral_only,
        ));
        // Modified Dubins' short-middle words, the heading relaxation (and its ordering), the
        // stay-near winding and the landing heading fence act only in the geometries that need
        // them (this drop, which lands into the wind, has none), and the stay-near gate only
        // where the filter finds no model error (this drop has a wind error of 0.2 V0); their
        // own tests show them acting (below, in `planning::hybrid`, `guidance::landing_fence`,
        // `guidance::wind_estimate` and in tests/experiment_options.rs). So do the short Dubins
        // plan and the late plan hold, which act only where a plan would home (none of this drop's
        // plans does), and the stretched Dubins fallback, which acts only where modified Dubins
        // and minimum control energy both fail (none of this drop's plans does: below), and the
        // fence's budget in turn radii (the fence never acts here), and the strong-wind reserve,
        // which acts only in winds of 90 % of the airspeed (this drop's 5 m/s is 60 %; its own
        // tests are in `guidance::paper` and tests/experiment_options.rs).
        if matches!(
            name,
            "short_middle_ccc"
                | "final_heading_relaxation"
                | "relaxation_nearest_heading"
                | "stay_near_min_energy"
                | "landing_heading_fence"
                | "stay_near_gate"
                | "short_dubins_approach"
                | "late_plan_hold"
                | "stretched_dubins_fallback"
                | "landing_fence_radius_budget"
                | "strong_wind_reserve"
        ) {
            continue;
        }
        assert!(!same_flight(&base, &off), "{name} off flies the same drop");
    }
    let base = fly(&scenario("adaptive", "", false));
    assert!(base
        .plans
        .iter()
        .all(|p| p.kind != "homing" && p.kind != "short-dubins" && p.kind != "stretched-dubins"));
}

#[test]
fn unknown_guidance_options_are_rejected_by_name() {
    let err = Prepared::from_json(&scenario("adaptive", "\"no_such\": true", false))
        .err()
        .unwrap()
        .to_string();
    assert!(
        err.contains("guidance_options") && err.contains("no_such"),
        "{err}"
    );
    let err = Prepared::from_json(&scenario("adaptive", "\"energy_height\": 1", false))
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("energy_height"), "{err}");
}

#[test]
fn periodic_replanning_adds_replans_above_one_turn() {
    let on = fly(&scenario("paper", "\"periodic_replanning\": true", true));
    let off = fly(&scenario("paper", "", true));
    let perf = Preset::Parafoil1.canopy().performance(1.2);
    let tau_360 = perf.tau_360();
    let above = |f: &FlightOutput| {
        f.plans
            .iter()
            .filter(|p| p.height_agl_m.first().is_some_and(|&h| h > tau_360))
            .count()
    };
    println!(
        "plans above τ_360 = {tau_360:.0} m: {} with, {} without",
        above(&on),
        above(&off)
    );
    // At 0.2 Hz from 600 m down to τ_360 (~60 s of flight): several times the threshold replans.
    assert!(above(&on) >= above(&off) + 5);
    // Consecutive periodic replans are the rate limit apart.
    let times: Vec<f64> = on.plans.iter().map(|p| p.time_s).collect();
    assert!(times.windows(2).all(|w| w[1] - w[0] >= 5.0 - 1e-6));
    // With longitudinal control it does nothing.
    assert!(same_flight(
        &fly(&scenario("paper", "\"periodic_replanning\": true", false)),
        &fly(&scenario("paper", "", false))
    ));
}

/// Out of reach with the final heading (P2, 300 m short of the target at 300 m, told to land
/// heading south, behind it): the paper homes, the relaxation plans a path that is not homing.
#[test]
fn heading_relaxation_replaces_homing() {
    let json = |options: &str| {
        format!(
            r#"{{ "canopy": {{ "preset": "parafoil-2" }}, "guidance": "paper",
                 "guidance_options": {{ {options} }},
                 "wind": {{ "kind": "constant", "from_deg": 0, "speed_mps": 0 }},
                 "final_heading_deg": 180,
                 "release": {{ "north_m": -300, "east_m": 0, "altitude_agl_m": 300, "heading_deg": 0 }} }}"#
        )
    };
    let off = fly(&json(""));
    let on = fly(&json("\"final_heading_relaxation\": true"));
    assert_eq!(off.plans[0].kind, "homing");
    assert!(on.plans.iter().any(|p| p.kind != "homing"));
    println!(
        "miss: homing {:.1} m, relaxed {:.1} m",
        off.miss_m, on.miss_m
    );
    assert!(on.miss_m < off.miss_m);
}

#[test]
fn eta_turn_rate_switch_sets_tau_360() {
    let off = fly(&scenario("paper", "", false));
    let on = fly(&scenario("paper", "\"eta_at_planning_rate\": true", false));
    let (a, b) = (
        off.initial_plan.as_ref().unwrap(),
        on.initial_plan.as_ref().unwrap(),
    );
    let canopy = Preset::Parafoil1.canopy();
    // Both at the density halfway down (the planning density), full rate vs 80 %.
    let prepared = Prepared::from_json(&scenario("paper", "", false)).unwrap();
    let rho = prepared.wind.density(300.0);
    let full = canopy.performance_with_fraction(rho, 1.0).tau_360();
    let planning = canopy.performance(rho).tau_360();
    // (The plan's density is at half the *measured* height: the ≤ 1.7 m altitude error moves
    // τ_360 by ≲ 1e-4 relative.)
    assert!(
        (a.tau_360_m - full).abs() < 5e-4 * full,
        "{} {full}",
        a.tau_360_m
    );
    assert!((b.tau_360_m - planning).abs() < 5e-4 * planning);
    assert!(a.tau_360_m < 0.9 * b.tau_360_m);
    // η = (τ_f − τ_min)/τ_360: same τ_min and τ_f, so η scales with 1/τ_360.
    assert!((a.tau_min_m - b.tau_min_m).abs() < 1e-9 && (a.tau_f_m - b.tau_f_m).abs() < 1e-9);
    let ratio = a.altitude_margin / b.altitude_margin;
    assert!((ratio - b.tau_360_m / a.tau_360_m).abs() < 1e-9, "{ratio}");
}

/// A guidance for single cycles: P1 in a 6 m/s west wind, final heading north.
fn guidance(additions: Additions, longitudinal: bool) -> PaperGuidance {
    PaperGuidance::new(PaperGuidanceConfig {
        canopy: Preset::Parafoil1.canopy(),
        wind: WindProfile::constant(270.0, 6.0, 0.0).unwrap(),
        final_heading: 0.0,
        settings: PaperSettings::with_additions(additions),
        longitudinal_control: longitudinal,
    })
    .unwrap()
}

fn nav(t: f64, ground_velocity: DVec2) -> Navigation {
    Navigation {
        time: t,
        position: DVec2::new(-150.0, -100.0),
        height: 300.0 - 3.0 * t,
        heading: 0.3,
        ground_velocity,
    }
}

fn with(name: &str) -> Additions {
    let mut a = Additions::PAPER;
    *a.switch_mut(name).unwrap() = true;
    a
}

#[test]
fn wind_error_estimate_learns_from_ground_velocity_and_moves_the_wind_fixed_position() {
    // The canopy flies heading 0.3 rad at ~8.5 m/s in the a priori 6 m/s eastward wind, but the
    // GPS says 3 m/s more to the north: an unknown wind error.
    let (s, c) = libm::sincos(0.3);
    let truth = DVec2::new(c, s) * 8.5 + DVec2::new(0.0, 6.0) + DVec2::new(3.0, 0.0);
    for (additions, learns) in [
        (Additions::PAPER, false),
        (with("wind_error_estimate"), true),
    ] {
        let mut g = guidance(additions, true);
        let mut starts = Vec::new();
        for k in 0..600 {
            let n = nav(0.1 * k as f64, truth);
            g.update(&n);
            starts.push(g.plan().reference.points.first().map(|p| (p.x, p.y)));
        }
        let w = g.wind_error_estimate();
        if learns {
            // After a minute (one filter time constant) most of the 3 m/s, toward the north.
            assert!(w.x > 1.0 && w.x < 3.5 && w.y.abs() < 1.5, "{w}");
        } else {
            assert_eq!(w, DVec2::ZERO);
        }
    }
    // The estimate is booked ahead into the wind-fixed position the planner starts from.
    let mut a = guidance(Additions::PAPER, true);
    let mut b = guidance(with("wind_error_estimate"), true);
    let (mut pa, mut pb) = (None, None);
    for k in 0..600 {
        let n = nav(0.1 * k as f64, truth);
        a.update(&n);
        b.update(&n);
        if k == 599 {
            pa = Some(a.wind_fixed_config(&n));
            pb = Some(b.wind_fixed_config(&n));
        }
    }
    // `wind_fixed_config` is the a priori mapping (eq. 30) for both; the estimate enters the
    // planning start, which differs: the plans made in the last minute differ.
    assert_eq!(pa, pb);
    assert_ne!(a.plan().reference.points, b.plan().reference.points);
}

#[test]
fn kalman_wind_error_converges_in_seconds_where_the_low_pass_takes_a_minute() {
    // The same 3 m/s unknown northward wind error as above, the canopy turning slowly (so that
    // the filter's airspeed factor is observable): after 10 s the three-state filter has most of
    // it, the 60 s low-pass a sixth; after a minute both have it.
    let truth_at = |k: usize| {
        let heading = 0.3 + 0.01 * k as f64;
        let (s, c) = libm::sincos(heading);
        (
            heading,
            DVec2::new(c, s) * 8.5 + DVec2::new(0.0, 6.0) + DVec2::new(3.0, 0.0),
        )
    };
    let mut kalman = with("wind_error_estimate");
    kalman.wind_error_kalman = true;
    let mut lk = guidance(kalman, true);
    let mut lp = guidance(with("wind_error_estimate"), true);
    for k in 0..600 {
        let (heading, v) = truth_at(k);
        let n = Navigation {
            heading,
            ..nav(0.1 * k as f64, v)
        };
        lk.update(&n);
        lp.update(&n);
        if k == 100 {
            let (wk, wp) = (lk.wind_error_estimate(), lp.wind_error_estimate());
            assert!(wk.x > 1.8 && wk.x < 3.6, "kalman at 10 s {wk}");
            assert!(wp.x < 0.8, "low-pass at 10 s {wp}");
        }
    }
    let (wk, wp) = (lk.wind_error_estimate(), lp.wind_error_estimate());
    assert!(wk.x > 2.0 && wk.x < 3.6 && wk.y.abs() < 1.5, "{wk}");
    assert!(wp.x > 1.0 && wp.x < 3.5, "{wp}");
    // The low-pass has no airspeed factor.
    assert_eq!(lp.airspeed_factor_estimate(), 0.0);
    assert!(lk.airspeed_factor_estimate().abs() <= 0.3);
}

#[test]
fn full_horizon_books_the_wind_error_over_the_whole_descent() {
    // With the estimate learnt, the booking at height h: capped at τ_360's descent, it is one
    // turn's worth at 300 m and at 200 m (both above one turn's height); over the whole descent
    // it grows with the energy height left.
    let truth = DVec2::new(8.5, 6.0) + DVec2::new(3.0, 0.0);
    let mut full = with("wind_error_estimate");
    full.wind_error_full_horizon = true;
    for (additions, whole) in [(with("wind_error_estimate"), false), (full, true)] {
        let mut g = guidance(additions, true);
        for k in 0..600 {
            g.update(&nav(0.1 * k as f64, truth));
        }
        let (hi, lo) = (g.wind_error_booking(300.0), g.wind_error_booking(200.0));
        let w = g.wind_error_estimate();
        assert!(w.length() > 0.5, "{w}");
        // Along the estimate in both cases.
        assert!(hi.normalize().dot(w.normalize()) > 0.999_999);
        // Time to descend at the straight sink rate, which is faster in the thinner air aloft
        // (V_G ∝ 1/√ρ, eq. 20): the energy height left, or one turn's height.
        let (canopy, air) = (
            Preset::Parafoil1.canopy(),
            WindProfile::constant(270.0, 6.0, 0.0).unwrap(),
        );
        let speed = |h: f64| canopy.performance(air.density(h)).straight_airspeed;
        let ratio = hi.length() / lo.length();
        let expected = if whole {
            (g.energy_height(300.0) / speed(300.0)) / (g.energy_height(200.0) / speed(200.0))
        } else {
            speed(200.0) / speed(300.0)
        };
        assert!((ratio - expected).abs() < 1e-9, "{ratio} vs {expected}");
        assert_eq!(g.wind_error_booking(0.0), DVec2::ZERO);
    }
    assert_eq!(
        guidance(Additions::PAPER, true).wind_error_booking(300.0),
        DVec2::ZERO
    );
}

#[test]
fn wind_error_gate_books_an_estimate_within_two_sigma_in_part_and_a_larger_one_in_full() {
    // Navigation noise read as wind (a 0.15 m/s residual) and a wind error at the paper's
    // bound (0.2 V0 ≈ 1.7 m/s): the gate books the first in proportion |W̃| / 2σ, the second
    // as the ungated filter does.
    let (s, c) = libm::sincos(0.3);
    let base = DVec2::new(c, s) * 8.5 + DVec2::new(0.0, 6.0);
    for (error, gated_in_full) in [(0.15, false), (1.7, true)] {
        let mut open = with("wind_error_estimate");
        open.wind_error_kalman = true;
        open.wind_error_full_horizon = true;
        let mut gated = open;
        gated.wind_error_gate = true;
        let (mut g, mut o) = (guidance(gated, true), guidance(open, true));
        // A cycle books what the previous cycle estimated: keep the estimates before the last.
        let (mut w, mut sigma, mut w_open) = (DVec2::ZERO, 0.0, DVec2::ZERO);
        for k in 0..600 {
            (w, sigma, w_open) = (
                g.wind_error_estimate(),
                g.wind_error_sigma(),
                o.wind_error_estimate(),
            );
            let n = nav(0.1 * k as f64, base + DVec2::new(error, 0.0));
            g.update(&n);
            o.update(&n);
        }
        // The gate acts on what is booked, not on the estimate; the booking horizon is the
        // same function of height in both (the ungated booking is its estimate × horizon).
        let (booked, open_booked) = (g.wind_error_booking(200.0), o.wind_error_booking(200.0));
        let horizon = open_booked.length() / w_open.length();
        assert!(horizon > 10.0 && sigma > 0.0, "{horizon} s, σ {sigma}");
        assert!(booked.normalize().dot(w.normalize()) > 0.999_999);
        let share = booked.length() / horizon / w.length();
        let expected = if gated_in_full {
            assert!(w.length() > 2.0 * sigma, "{w} vs σ {sigma}");
            1.0
        } else {
            assert!(w.length() < 2.0 * sigma, "{w} vs σ {sigma}");
            w.length() / (2.0 * sigma)
        };
        assert!((share - expected).abs() < 1e-9, "{share} vs {expected}");
    }
}

/// eq. 101 with the Kalman filter, and the same with `cross_track_rate_gate`.
fn filtered_rate(gate: bool) -> Additions {
    let mut a = with("measured_cross_track_rate");
    a.wind_error_estimate = true;
    a.wind_error_kalman = true;
    a.cross_track_rate_gate = gate;
    a
}

#[test]
fn eq_101_reads_the_ground_velocity_and_eq_102_does_not() {
    // The next cycle's command reads a change of the ground velocity under eq. 101 at once, and
    // with `cross_track_rate_gate` not while the estimate is within 2σ (at release).
    let v1 = DVec2::new(8.0, 8.0);
    let v2 = DVec2::new(8.0, 4.0);
    for (additions, reads) in [
        (Additions::PAPER, false),
        (with("measured_cross_track_rate"), true),
        (filtered_rate(false), true),
        (filtered_rate(true), false),
    ] {
        let mut a = guidance(additions, true);
        let mut b = guidance(additions, true);
        a.update(&nav(0.0, v1));
        b.update(&nav(0.0, v1));
        let (ca, cb) = (a.update(&nav(0.1, v1)), b.update(&nav(0.1, v2)));
        assert_eq!(ca != cb, reads, "{additions:?}: {ca:?} {cb:?}");
    }
    assert!(!Additions::PAPER.uses_ground_velocity());
}

#[test]
fn cross_track_rate_gate_reads_the_velocity_once_the_wind_error_is_significant() {
    // A 3 m/s wind error learnt over a minute is beyond 2σ: eq. 101 reads the velocity again.
    let gated = filtered_rate(true);
    let (s, c) = libm::sincos(0.3);
    let truth = DVec2::new(c, s) * 8.5 + DVec2::new(0.0, 6.0) + DVec2::new(3.0, 0.0);
    let mut a = guidance(gated, true);
    for k in 0..600 {
        a.update(&nav(0.1 * k as f64, truth));
    }
    assert!(a.wind_error_estimate().length() > 2.0 * a.wind_error_sigma());
    let mut b = a.clone();
    let next = nav(60.0, truth);
    let moved = nav(60.0, truth + DVec2::new(0.0, 0.5));
    assert_ne!(a.update(&next), b.update(&moved));
}

#[test]
fn cross_track_rate_blend_reads_the_velocity_as_far_as_a_model_error_is_found() {
    let mut blended = filtered_rate(true);
    blended.cross_track_rate_blend = true;
    // At release the estimate is within 2σ: the gate reads no velocity, eq. 101 all of it, the
    // blend a part (the command moves, less than eq. 101's).
    let v1 = DVec2::new(8.0, 8.0);
    let v2 = DVec2::new(8.0, 4.0);
    let response = |additions: Additions| {
        let mut a = guidance(additions, true);
        let mut b = guidance(additions, true);
        a.update(&nav(0.0, v1));
        b.update(&nav(0.0, v1));
        let (ca, cb) = (a.update(&nav(0.1, v1)), b.update(&nav(0.1, v2)));
        libm::fabs(ca.bank - cb.bank)
    };
    let (gate, blend, eq101) = (
        response(filtered_rate(true)),
        response(blended),
        response(filtered_rate(false)),
    );
    assert!(
        gate == 0.0 && blend > 0.0 && blend < eq101,
        "{gate} {blend} {eq101}"
    );
    // A 3 m/s wind error learnt over a minute is beyond 2σ: the blend reads the velocity in full
    // with eq. 101's damping, as the gate does (the same bank for the same change of velocity;
    // the two flights' states differ a little from the first minute).
    let (s, c) = libm::sincos(0.3);
    let truth = DVec2::new(c, s) * 8.5 + DVec2::new(0.0, 6.0) + DVec2::new(3.0, 0.0);
    let learnt = |additions: Additions| {
        let mut a = guidance(additions, true);
        for k in 0..600 {
            a.update(&nav(0.1 * k as f64, truth));
        }
        assert!(a.wind_error_estimate().length() > 2.0 * a.wind_error_sigma());
        let mut b = a.clone();
        let (next, moved) = (nav(60.0, truth), nav(60.0, truth + DVec2::new(0.0, 0.3)));
        libm::fabs(a.update(&next).bank - b.update(&moved).bank)
    };
    let (gate, blend) = (learnt(filtered_rate(true)), learnt(blended));
    // The response is k_d × the change of eq. 101's rate, which turns with the reference
    // heading: the two flights' references differ by what the first minute's different tracking
    // left (measured: a relative 3e-8 here). Half the blend would give 0.5 k_d(w) of it.
    assert!(
        gate > 0.0 && libm::fabs(blend / gate - 1.0) < 1e-6,
        "{gate} {blend}"
    );
}

#[test]
fn cross_track_rate_blend_needs_the_gate_and_the_filter() {
    // Without `cross_track_rate_gate`, or without the wind-error estimate its filter needs, the
    // blend changes nothing: the flight is the same bits with it on or off.
    for (lateral_only, base) in [
        (false, "\"cross_track_rate_gate\": false"),
        (true, "\"cross_track_rate_gate\": false"),
        (false, "\"wind_error_estimate\": false"),
        (false, "\"wind_error_kalman\": false"),
        (false, "\"measured_cross_track_rate\": false"),
    ] {
        let on = fly(&scenario("adaptive", base, lateral_only));
        let off = fly(&scenario(
            "adaptive",
            &format!("{base}, \"cross_track_rate_blend\": false"),
            lateral_only,
        ));
        assert!(same_flight(&on, &off), "{base}: the blend acted");
    }
    // With them all on it acts (this drop has a wind error of 0.2 V0, found within seconds:
    // before that the rate and damping are part eq. 102's).
    let on = fly(&scenario("adaptive", "", false));
    let off = fly(&scenario(
        "adaptive",
        "\"cross_track_rate_blend\": false",
        false,
    ));
    assert!(!same_flight(&on, &off));
}

#[test]
fn energy_height_switch_sets_tau() {
    let paper = guidance(Additions::PAPER, true);
    let energy = guidance(with("energy_height"), true);
    assert_eq!(paper.energy_height(300.0), 300.0);
    // Aloft the canopy flies faster (thinner air): the kinetic energy it gives back on the way
    // down adds glide height.
    let e = energy.energy_height(300.0);
    assert!(e > 300.0 && e < 303.0, "{e}");
    assert_eq!(energy.energy_height(0.0), 0.0);
}

#[test]
fn bank_feed_forward_changes_the_bank_in_turns_only() {
    // Calm air, final heading north: the ground frame is the planning frame. Fly exactly on the
    // reference (τ indexed by height, energy height off) in a turn and on a straight.
    let run = |additions: Additions| {
        let mut g = PaperGuidance::new(PaperGuidanceConfig {
            canopy: Preset::Parafoil1.canopy(),
            wind: WindProfile::calm(),
            final_heading: 0.0,
            settings: PaperSettings::with_additions(additions),
            longitudinal_control: true,
        })
        .unwrap();
        let start = Navigation {
            time: 0.0,
            position: DVec2::new(-200.0, 150.0),
            height: 200.0,
            heading: 2.0,
            ground_velocity: DVec2::ZERO,
        };
        g.update(&start);
        let plan = g.plan().clone();
        let mut out = Vec::new();
        for (k, p) in plan.reference.points.iter().enumerate().skip(1).step_by(7) {
            let n = Navigation {
                time: 0.01 * k as f64,
                position: DVec2::new(p.x, p.y),
                height: plan.tau_f - p.tau,
                heading: p.psi.rem_euclid(core::f64::consts::TAU),
                ground_velocity: DVec2::ZERO,
            };
            if n.height < 10.0 {
                break;
            }
            let c = g.update(&n);
            out.push((p.bank, c.bank));
        }
        out
    };
    let paper = run(Additions::PAPER);
    let ff = run(with("bank_feed_forward"));
    // On the reference the paper commands σ* itself (eq. 103 with zero errors).
    for &(reference, command) in &paper {
        assert!((command - reference).abs() < 0.02, "{reference} {command}");
    }
    assert!(paper.iter().zip(&ff).any(|(a, b)| (a.1 - b.1).abs() > 1e-3));
}

#[test]
fn planner_switches_reach_the_planner() {
    let g = guidance(Additions::PAPER, true);
    assert_eq!(*g.additions(), Additions::PAPER);
    let g = guidance(Additions::ADAPTIVE, true);
    assert_eq!(*g.additions(), Additions::ADAPTIVE);
}

/// `parafoil simulate` with `--guidance` and `--guidance-option`: the flight hash it prints.
fn cli_hash(scenario_path: &std::path::Path, args: &[&str]) -> String {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_parafoil"))
        .arg("simulate")
        .arg(scenario_path)
        .args(args)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    text.lines()
        .find_map(|l| l.strip_prefix("flight hash "))
        .unwrap_or_else(|| panic!("no flight hash in {text}"))
        .to_string()
}

/// The CLI's switches are the scenario's: every option off on `adaptive` flies `paper`, every
/// option on on `paper` flies `adaptive`, one switch changes the flight, and an unknown name or
/// value is refused (exit 2) naming it.
#[test]
fn cli_guidance_options_switch_the_additions() {
    let dir = std::env::temp_dir().join(format!("parafoil-cli-options-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("scenario.json");
    std::fs::write(&path, scenario("paper", "", true)).unwrap();
    let set = |on: &str| -> Vec<String> {
        Additions::NAMES
            .iter()
            .flat_map(|n| ["--guidance-option".to_string(), format!("{n}={on}")])
            .collect()
    };
    let off = set("off");
    let on = set("on");
    let paper = cli_hash(&path, &["--guidance", "paper"]);
    let adaptive = cli_hash(&path, &["--guidance", "adaptive"]);
    assert_ne!(paper, adaptive);
    let mut args = vec!["--guidance", "adaptive"];
    args.extend(off.iter().map(String::as_str));
    assert_eq!(cli_hash(&path, &args), paper);
    let mut args = vec!["--guidance", "paper"];
    args.extend(on.iter().map(String::as_str));
    assert_eq!(cli_hash(&path, &args), adaptive);
    // The library flies the same bits as the CLI.
    assert_eq!(fly(&scenario("paper", "", true)).hash, paper);
    let one = cli_hash(
        &path,
        &[
            "--guidance",
            "paper",
            "--guidance-option",
            "wind_error_estimate=on",
        ],
    );
    assert_ne!(one, paper);
    for bad in [
        "no_such_switch=on",
        "wind_error_estimate=maybe",
        "wind_error_estimate",
    ] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_parafoil"))
            .arg("simulate")
            .arg(&path)
            .args(["--guidance", "paper", "--guidance-option", bad])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{bad}: {err}");
        let named = bad.split('=').next().unwrap();
        assert!(err.contains(named) || err.contains(bad), "{bad}: {err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_cycle_without_ground_velocity_does_not_corrupt_the_measured_sink_rate() {
    // The API's "no velocity this cycle" (ground velocity zero) skips the wind-error update; the
    // next cycle's descent rate must still be over its own 0.1 s, not over two cycles' height
    // (which read as a sink rate twice the truth would move q by ~0.1 in one step). Lateral
    // control only (no brake), a canopy sinking 3.6 m/s against the nominal ~4 m/s; every tenth
    // cycle without velocity against none: the same sink-rate factor to within 0.005.
    let (s, c) = libm::sincos(0.3);
    let truth = DVec2::new(c, s) * 8.5 + DVec2::new(0.0, 6.0);
    let fly = |gaps: bool| {
        let mut g = guidance(Additions::ADAPTIVE, false);
        for k in 0..200 {
            let t = 0.1 * k as f64;
            let v = if gaps && k % 10 == 5 {
                DVec2::ZERO
            } else {
                truth
            };
            g.update(&Navigation {
                height: 300.0 - 3.6 * t,
                ..nav(t, v)
            });
        }
        g.sink_factor_estimate()
    };
    let (every, gaps) = (fly(false), fly(true));
    assert!(every < -0.05, "{every}");
    assert!((every - gaps).abs() < 0.005, "{every} against {gaps}");
}

/// Just out of reach with the final heading (P2 in a 5 m/s wind from the north, 400 m south and
/// 150 m east of the target heading north, told to land into the wind, at 250 m: η −0.063).
/// `adaptive` without `short_dubins_approach` homes (the relaxation finds no heading that is
/// both in reach and plannable) and lands 47 m off, 17° off the wind; with it the first plan is
/// the least-altitude Dubins path onto the final heading, compressed onto the altitude there is,
/// and the drop lands 6.5 m off, 5° off the wind (measured). The paper's planner with the switch
/// alone makes the same first plan.
#[test]
fn short_dubins_approach_keeps_the_final_heading_just_out_of_reach() {
    let json = |guidance: &str, options: &str| {
        format!(
            r#"{{ "canopy": {{ "preset": "parafoil-2" }}, "guidance": "{guidance}",
                 "guidance_options": {{ {options} }},
                 "wind": {{ "kind": "constant", "from_deg": 0, "speed_mps": 5 }},
                 "final_heading_deg": 0,
                 "release": {{ "north_m": -400, "east_m": 150, "altitude_agl_m": 250, "heading_deg": 0 }} }}"#
        )
    };
    let first = |doc: &str| api::plan(&Prepared::from_json(doc).unwrap()).unwrap();
    let paper_with = first(&json("paper", "\"short_dubins_approach\": true"));
    assert_eq!(paper_with.kind, "short-dubins");
    assert!(paper_with.altitude_margin < 0.0 && paper_with.altitude_margin > -0.2);
    assert_eq!(first(&json("paper", "")).kind, "homing");
    let off = fly(&json("adaptive", "\"short_dubins_approach\": false"));
    let on = fly(&json("adaptive", ""));
    assert_eq!(off.plans[0].kind, "homing");
    assert_eq!(on.plans[0].kind, "short-dubins");
    println!(
        "off: {:.1} m, {:.1}° off; on: {:.1} m, {:.1}° off",
        off.miss_m, off.heading_error_deg, on.miss_m, on.heading_error_deg
    );
    assert!(on.miss_m < off.miss_m / 3.0);
    assert!(on.heading_error_deg < off.heading_error_deg / 2.0);
    assert!(on.touchdown_horizontal_mps < off.touchdown_horizontal_mps);
}
