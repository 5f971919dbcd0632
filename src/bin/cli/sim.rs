//! `parafoil simulate` and `parafoil montecarlo`.

use std::path::Path;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use parafoil_planner::api;
use parafoil_planner::montecarlo::{Campaign, CampaignSpec, Statistics};
use parafoil_planner::scenario::GuidanceKind;
use parafoil_planner::Error;

use super::{print_json_with, read_scenario, to_json};

/// Applies `--guidance` and `--guidance-option NAME=on|off` to the scenario.
fn choose_guidance(
    scenario: &mut parafoil_planner::scenario::Scenario,
    guidance: Option<&str>,
    options: &[String],
) -> Result<(), Error> {
    if let Some(g) = guidance {
        scenario.guidance = GuidanceKind::from_id(g)?;
    }
    for o in options {
        let bad = || Error::InvalidParameter {
            field: "--guidance-option".into(),
            message: format!("expected NAME=on|off, got {o:?}"),
        };
        let (name, value) = o.split_once('=').ok_or_else(bad)?;
        let on = match value {
            "on" | "true" => true,
            "off" | "false" => false,
            _ => return Err(bad()),
        };
        scenario.guidance_options.set(name, on)?;
    }
    Ok(())
}

/// `parafoil simulate SCENARIO.json [--guidance G] [--guidance-option NAME=on|off]… [--json]`.
pub fn simulate(
    path: &Path,
    guidance: Option<&str>,
    guidance_options: &[String],
    json: bool,
) -> Result<(), Error> {
    let mut prepared = read_scenario(path)?;
    choose_guidance(&mut prepared.scenario, guidance, guidance_options)?;
    let start = Instant::now();
    let out = api::simulate(&prepared)?;
    let elapsed = start.elapsed();
    if json {
        let series = out.series().map(|(name, s)| (name, serde_json::json!(s)));
        let phase = ("phase", serde_json::json!(out.phase));
        return print_json_with(&out, series.into_iter().chain([phase]));
    }
    outln!(
        "guidance: {}   flight time {:.1} s   ({:.2} ms to simulate)",
        out.guidance,
        out.flight_time_s,
        elapsed.as_secs_f64() * 1e3
    );
    if let Some(o) = &out.opening {
        outln!(
            "deployment: canopy flying {:.1} s after release at {:.1} m N, {:.1} m E, {:.0} m AGL, heading {:.1}° (times below count from here)",
            o.time_s, o.north_m, o.east_m, o.height_agl_m, o.heading_deg
        );
    }
    if let Some(p) = &out.initial_plan {
        outln!(
            "initial plan: {}  η = {:.2}  ({})",
            p.kind,
            p.altitude_margin,
            if p.reachable {
                "reachable"
            } else {
                "UNREACHABLE"
            }
        );
    }
    outln!(
        "landing: {:.1} m north, {:.1} m east   miss {:.2} m",
        out.landing_north_m,
        out.landing_east_m,
        out.miss_m
    );
    outln!(
        "final heading {:.1}° (required {:.1}°, error {:.1}°)   touchdown {:.2} m/s horizontal, {:.2} m/s vertical",
        out.final_heading_deg, out.required_heading_deg, out.heading_error_deg, out.touchdown_horizontal_ms, out.touchdown_vertical_ms
    );
    outln!(
        "plans made in flight: {} ({} listed)",
        out.plan_count,
        out.plans.len()
    );
    for p in out.plans.iter().take(30) {
        outln!(
            "  t = {:6.1} s  {:<24} η = {:.2}",
            p.time_s,
            p.kind,
            p.altitude_margin
        );
    }
    outln!("flight hash {}", out.hash);
    Ok(())
}

pub fn progress_bar(total: u64, label: &str) -> ProgressBar {
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} {elapsed_precise} eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_message(label.to_string());
    bar
}

/// The JSON report of a campaign (documented in the README).
pub fn campaign_report(
    stats: &Statistics,
    campaign: &Campaign,
) -> Result<serde_json::Value, Error> {
    let mut v = to_json(stats)?;
    if let Some(obj) = v.as_object_mut() {
        obj.insert(
            "release_dispersion".into(),
            to_json(&campaign.spec().release_dispersion)?,
        );
        obj.insert("landings".into(), to_json(&campaign.results())?);
        let failed: Vec<serde_json::Value> = campaign
            .failures()
            .iter()
            .map(|f| serde_json::json!({ "run": f.run, "reason": f.reason, "error": f.error }))
            .collect();
        obj.insert("failures".into(), serde_json::Value::Array(failed));
    }
    Ok(v)
}

fn print_stats(s: &Statistics) {
    outln!(
        "runs {}  miss mean {:.2} m  median {:.2}  p90 {:.2}  max {:.2}  CEP50 {:.2}  CEP90 {:.2}",
        s.runs,
        s.miss_mean_m,
        s.miss_median_m,
        s.miss_p90_m,
        s.miss_max_m,
        s.cep50_m,
        s.cep90_m
    );
    outln!(
        "within R_min ({:.1} m) {:.0} %  within 2 R_min {:.0} %  heading error mean {:.1}° max {:.1}°  touchdown {:.2} / {:.2} m/s  failed {}  unreachable at release {}",
        s.rmin_m,
        100.0 * s.within_rmin,
        100.0 * s.within_2rmin,
        s.heading_error_mean_deg,
        s.heading_error_max_deg,
        s.touchdown_horizontal_mean_ms,
        s.touchdown_vertical_mean_ms,
        s.failed_runs,
        s.unreachable_runs
    );
    if !s.failures_by_reason.is_empty() {
        let reasons: Vec<String> = s
            .failures_by_reason
            .iter()
            .map(|(reason, n)| format!("{reason} {n}"))
            .collect();
        outln!(
            "statistics over the {} landed runs; failed by reason: {}",
            s.runs,
            reasons.join(", ")
        );
    }
}

/// `parafoil montecarlo SCENARIO.json --runs N --seed S [--threads T] [--json]`.
pub fn montecarlo(
    path: &Path,
    runs: Option<usize>,
    seed: Option<u64>,
    threads: usize,
    (guidance, guidance_options): (Option<&str>, &[String]),
    json: bool,
) -> Result<(), Error> {
    let mut prepared = read_scenario(path)?;
    choose_guidance(&mut prepared.scenario, guidance, guidance_options)?;
    let mut spec: CampaignSpec = prepared.scenario.campaign.unwrap_or_default();
    if guidance.is_some() {
        spec.guidance = None;
    }
    if let Some(r) = runs {
        spec.runs = r;
    }
    if let Some(s) = seed {
        spec.seed = s;
    }
    let runs = spec.runs;
    let mut campaign = Campaign::new(prepared, spec)?;
    let bar = progress_bar(runs as u64, "drops");
    let start = Instant::now();
    campaign.run_parallel(threads, &|done| bar.set_position(done as u64))?;
    bar.finish_and_clear();
    let elapsed = start.elapsed();
    let stats = campaign.statistics();
    // The nominal deployment (a priori wind, the scenario's release); each run deploys in its
    // own wind from its own release.
    let opening = campaign.prepared().drop.as_ref().map(|d| d.opening);
    if json {
        let mut report = campaign_report(&stats, &campaign)?;
        if let (Some(o), Some(obj)) = (opening, report.as_object_mut()) {
            obj.insert("opening".into(), to_json(&o)?);
        }
        outln!(
            "{}",
            serde_json::to_string_pretty(&report).unwrap_or_default()
        );
    } else {
        if let Some(a) = &campaign.prepared().wind_adjustment {
            outln!("{}", a.notice);
        }
        outln!(
            "release dispersion: {}",
            serde_json::to_string(&campaign.spec().release_dispersion).unwrap_or_default()
        );
        if let Some(o) = opening {
            outln!(
                "deployment (nominal): canopy flying {:.1} s after release at {:.1} m N, {:.1} m E, {:.0} m AGL",
                o.time_s, o.north_m, o.east_m, o.height_agl_m
            );
        }
        print_stats(&stats);
    }
    eprintln!(
        "timing: {} drops in {:.3} s on {} thread(s) ({:.2} ms per drop)",
        runs,
        elapsed.as_secs_f64(),
        threads,
        elapsed.as_secs_f64() * 1e3 / runs as f64
    );
    Ok(())
}
