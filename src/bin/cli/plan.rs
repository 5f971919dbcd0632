//! `parafoil plan` and `parafoil margin-map`.

use std::path::Path;

use parafoil_planner::api::{self, Prepared};
use parafoil_planner::planning::release::MarginMapSpec;
use parafoil_planner::Error;

use super::{print_json_with, read_scenario};

/// `parafoil plan SCENARIO.json [--json]`.
pub fn plan(path: &Path, json: bool) -> Result<(), Error> {
    let prepared = read_scenario(path)?;
    let out = api::plan(&prepared)?;
    if json {
        let series = out.series().map(|(name, s)| (name, serde_json::json!(s)));
        return print_json_with(&out, series);
    }
    print_wind_line(&prepared);
    outln!(
        "plan: {}  altitude margin η = {:.3}  ({})",
        out.kind,
        out.altitude_margin,
        if out.reachable {
            "reachable"
        } else {
            "target UNREACHABLE: homing to minimise the miss"
        }
    );
    outln!(
        "τ_f = {:.1} m   τ_min = {:.1} m ({})   τ_360 = {:.1} m   final heading {:.1}°",
        out.tau_f_m,
        out.tau_min_m,
        out.word.as_deref().unwrap_or("-"),
        out.tau_360_m,
        out.final_heading_deg
    );
    outln!(
        "turn radius: {:.1} m planning limit, {:.1} m at full turn rate",
        out.planning_turn_radius_m,
        out.min_turn_radius_m
    );
    outln!(
        "{:>8} {:>9} {:>9} {:>8} {:>8} {:>7}",
        "τ m",
        "north m",
        "east m",
        "h AGL m",
        "hdg °",
        "bank °"
    );
    let n = out.tau_m.len();
    let stride = (n / 20).max(1);
    for i in (0..n).step_by(stride).chain(std::iter::once(n - 1)) {
        outln!(
            "{:>8.1} {:>9.1} {:>9.1} {:>8.1} {:>8.1} {:>7.1}",
            out.tau_m[i],
            out.north_m[i],
            out.east_m[i],
            out.height_agl_m[i],
            out.heading_deg[i],
            out.bank_deg[i]
        );
    }
    Ok(())
}

fn print_wind_line(prepared: &Prepared) {
    let (from, speed) = prepared.wind.wind_from_at(0.0);
    outln!(
        "canopy: {}   surface wind from {:.0}° at {:.1} m/s   release {:.0} m AGL",
        prepared.canopy.name,
        from,
        speed,
        prepared.scenario.release.altitude_agl_m
    );
    if let Some(a) = &prepared.wind_adjustment {
        outln!("{}", a.notice);
    }
}

/// `parafoil margin-map SCENARIO.json [--half-width M] [--resolution N] [--json]`.
pub fn margin_map(
    path: &Path,
    half_width: f64,
    resolution: usize,
    json: bool,
) -> Result<(), Error> {
    let prepared = read_scenario(path)?;
    let spec = MarginMapSpec {
        half_width_m: half_width,
        resolution,
    };
    let start = std::time::Instant::now();
    let out = api::margin_map(&prepared, &spec)?;
    let elapsed = start.elapsed();
    if json {
        return print_json_with(&out, [("eta", serde_json::json!(out.eta))]);
    }
    print_wind_line(&prepared);
    outln!(
        "margin map {}×{} over ±{:.0} m, release heading {:.0}°: {:.1} % feasible (η ≥ 0), {:.1} ms",
        resolution,
        resolution,
        half_width,
        out.heading_deg,
        100.0 * out.feasible_fraction,
        elapsed.as_secs_f64() * 1e3
    );
    // A coarse character picture: north up, east right.
    let step = (resolution / 40).max(1);
    for i in (0..resolution).rev().step_by(step) {
        let row: String = (0..resolution)
            .step_by(step)
            .map(|j| {
                let e = out.eta[i * resolution + j];
                match e {
                    e if e.is_nan() || e < 0.0 => '.',
                    e if e <= 1.0 => 'd',
                    e if e <= 5.0 => 'm',
                    _ => 'E',
                }
            })
            .collect();
        outln!("{row}");
    }
    outln!("legend: . unreachable  d modified Dubins (η ≤ 1)  m minimum control energy (η ≤ 5)  E energy management");
    Ok(())
}
