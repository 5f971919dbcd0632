//! Per-step guidance does not allocate (standing rule): whole drops are flown with every call of
//! the guidance law's `update` measured by a counting global allocator (crate
//! `allocation-counter`); after the first cycle (the plan made at release fills the buffers the
//! law then reuses) no cycle may allocate, including the cycles that replan, fall back to homing,
//! fly a short Dubins plan or give the final heading up, and those of the two baseline laws; for both variants of the
//! paper guidance (`adaptive`, the default, and `paper`, the published algorithm).

#![cfg(not(target_arch = "wasm32"))]

use parafoil_planner::api::{self, Prepared};
use parafoil_planner::guidance::{Command, GuidanceLaw, GuidanceStatus, Navigation};
use parafoil_planner::sim::drop::{fly, FlightRecord};

/// A guidance law whose every cycle is measured.
struct Measured {
    inner: parafoil_planner::guidance::select::Guidance,
    cycles: usize,
    /// (cycle, allocations) of every cycle after the first that allocated.
    allocating: Vec<(usize, u64)>,
}

impl GuidanceLaw for Measured {
    fn update(&mut self, nav: &Navigation) -> Command {
        let mut command = Command::default();
        let info = allocation_counter::measure(|| command = self.inner.update(nav));
        if self.cycles > 0 && info.count_total > 0 {
            self.allocating.push((self.cycles, info.count_total));
        }
        self.cycles += 1;
        command
    }

    fn status(&self) -> GuidanceStatus {
        self.inner.status()
    }
}

/// Flies `json` and returns (cycles, allocating cycles, miss).
fn fly_measured(json: &str) -> (usize, Vec<(usize, u64)>, f64) {
    let prepared = Prepared::from_json(json).unwrap();
    let mut law = Measured {
        inner: parafoil_planner::guidance::select::Guidance::new(api::guidance_config(&prepared))
            .unwrap(),
        cycles: 0,
        allocating: Vec::new(),
    };
    let mut record = FlightRecord::new();
    let outcome = fly(&api::drop_setup(&prepared), &mut law, &mut record).unwrap();
    (law.cycles, law.allocating, outcome.miss_distance)
}

/// Parafoil 1 in a steady 9 m/s (about its horizontal airspeed), heavy, with the wind error
/// at its bound.
const STRONG_WIND: &str = r#"{ "canopy": { "preset": "parafoil-1" },
     "wind": { "kind": "constant", "from_deg": 270, "speed_mps": 9 },
     "release": { "north_m": 100, "east_m": -150, "altitude_agl_m": 500, "heading_deg": 90 },
     "errors": { "navigation": true, "wind_error_fraction": 0.2, "wind_error_model": "bound", "mass_factor": 1.1 }, "seed": 9 }"#;

#[test]
fn the_strong_wind_case_flies_the_reserve() {
    let with = fly_measured(STRONG_WIND).2;
    let without = fly_measured(&STRONG_WIND.replace(
        r#""seed": 9 }"#,
        r#""seed": 9, "guidance_options": { "strong_wind_reserve": false } }"#,
    ))
    .2;
    println!("strong wind: miss {with:.2} m with the reserve, {without:.2} m without");
    assert_ne!(with.to_bits(), without.to_bits());
}

#[test]
fn guidance_cycles_do_not_allocate() {
    let cases = [
        // Navigation and wind errors: replans on tracking error, the wind-error estimate.
        r#"{ "canopy": { "preset": "parafoil-1" },
             "wind": { "kind": "constant", "from_deg": 270, "speed_mps": 5 },
             "release": { "north_m": -300, "east_m": -200, "altitude_agl_m": 600, "heading_deg": 45 },
             "errors": { "navigation": true, "wind_error_fraction": 0.2 }, "seed": 7 }"#,
        // Lateral control only: replanning at the rate limit.
        r#"{ "canopy": { "preset": "parafoil-1" },
             "wind": { "kind": "constant", "from_deg": 200, "speed_mps": 4 },
             "release": { "north_m": 500, "east_m": -400, "altitude_agl_m": 900, "heading_deg": 120 },
             "longitudinal_control": false,
             "errors": { "navigation": true, "wind_error_fraction": 0.2, "mass_factor": 1.1 }, "seed": 3 }"#,
        // Energy management from high up.
        r#"{ "canopy": { "preset": "parafoil-2" },
             "wind": { "kind": "constant", "from_deg": 90, "speed_mps": 6 },
             "release": { "north_m": 200, "east_m": 300, "altitude_agl_m": 3000, "heading_deg": 300 },
             "errors": { "navigation": true }, "seed": 11 }"#,
        // Out of reach with the final heading: homing, then the final heading given up (every
        // candidate heading planned, at the planning limit and at the full turn rate).
        r#"{ "canopy": { "preset": "parafoil-2" },
             "wind": { "kind": "constant", "from_deg": 0, "speed_mps": 0 },
             "final_heading_deg": 180,
             "release": { "north_m": -300, "east_m": 0, "altitude_agl_m": 300, "heading_deg": 0 } }"#,
        // The published algorithm (every addition off): eq. 102, threshold replanning only,
        // homing when out of reach; with and without longitudinal control.
        r#"{ "canopy": { "preset": "parafoil-1" }, "guidance": "paper",
             "wind": { "kind": "constant", "from_deg": 270, "speed_mps": 5 },
             "release": { "north_m": -300, "east_m": -200, "altitude_agl_m": 600, "heading_deg": 45 },
             "errors": { "navigation": true, "wind_error_fraction": 0.2 }, "seed": 7 }"#,
        r#"{ "canopy": { "preset": "parafoil-1" }, "guidance": "paper",
             "wind": { "kind": "constant", "from_deg": 200, "speed_mps": 4 },
             "release": { "north_m": 500, "east_m": -400, "altitude_agl_m": 900, "heading_deg": 120 },
             "longitudinal_control": false,
             "errors": { "navigation": true, "wind_error_fraction": 0.2, "mass_factor": 1.1 }, "seed": 3 }"#,
        r#"{ "canopy": { "preset": "parafoil-2" }, "guidance": "paper",
             "wind": { "kind": "constant", "from_deg": 0, "speed_mps": 0 },
             "final_heading_deg": 180,
             "release": { "north_m": -300, "east_m": 0, "altitude_agl_m": 300, "heading_deg": 0 } }"#,
        // Adaptive named explicitly (the default above).
        r#"{ "canopy": { "preset": "parafoil-2" }, "guidance": "adaptive",
             "wind": { "kind": "constant", "from_deg": 90, "speed_mps": 6 },
             "release": { "north_m": 200, "east_m": 300, "altitude_agl_m": 1500, "heading_deg": 300 },
             "errors": { "navigation": true, "wind_error_fraction": 0.2 }, "seed": 5 }"#,
        // The two baselines.
        r#"{ "canopy": { "preset": "parafoil-1" }, "guidance": "homing",
             "wind": { "kind": "constant", "from_deg": 270, "speed_mps": 5 },
             "release": { "north_m": -300, "east_m": -200, "altitude_agl_m": 600, "heading_deg": 45 },
             "errors": { "navigation": true, "wind_error_fraction": 0.2 }, "seed": 7 }"#,
        r#"{ "canopy": { "preset": "parafoil-1" }, "guidance": "t-approach",
             "wind": { "kind": "constant", "from_deg": 270, "speed_mps": 5 },
             "release": { "north_m": -300, "east_m": -200, "altitude_agl_m": 600, "heading_deg": 45 },
             "errors": { "navigation": true, "wind_error_fraction": 0.2 }, "seed": 7 }"#,
        // Just out of reach with the final heading (η −0.06): short Dubins plans, replanned as
        // the canopy falls behind them (`short_dubins_approach`).
        r#"{ "canopy": { "preset": "parafoil-2" },
             "wind": { "kind": "constant", "from_deg": 0, "speed_mps": 5 },
             "final_heading_deg": 0,
             "release": { "north_m": -400, "east_m": 150, "altitude_agl_m": 250, "heading_deg": 0 } }"#,
        // Unreachable: homing to the ground.
        r#"{ "canopy": { "preset": "parafoil-1" },
             "wind": { "kind": "constant", "from_deg": 0, "speed_mps": 3 },
             "release": { "north_m": -3000, "east_m": 0, "altitude_agl_m": 300, "heading_deg": 90 } }"#,
        // A wind near the airspeed with a model error to find: plans with the strong-wind
        // reserve, and replans that spend it (`strong_wind_reserve`; it changes this flight,
        // below).
        STRONG_WIND,
    ];
    for (i, json) in cases.iter().enumerate() {
        let (cycles, allocating, miss) = fly_measured(json);
        println!(
            "case {i}: {cycles} guidance cycles, {} allocating after the first, miss {miss:.1} m",
            allocating.len()
        );
        assert!(cycles > 100, "case {i}: {cycles} cycles");
        assert!(
            allocating.is_empty(),
            "case {i}: cycles that allocated (cycle, allocations): {allocating:?}"
        );
    }
}
