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
    set_guidance_options(&mut scenario.guidance_options, options)
}

/// Sets each `--guidance-option NAME=on|off` in `target`.
pub fn set_guidance_options(
    target: &mut parafoil_planner::scenario::GuidanceOptions,
    options: &[String],
) -> Result<(), Error> {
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
        target.set(name, on)?;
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
        out.final_heading_deg, out.required_heading_deg, out.heading_error_deg, out.touchdown_horizontal_mps, out.touchdown_vertical_mps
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
        s.touchdown_horizontal_mean_mps,
        s.touchdown_vertical_mean_mps,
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

/// What shapes a campaign on the command line besides the scenario (recorded in every shard's
/// records file, so that `parafoil merge` rebuilds the same campaign).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignArgs {
    /// `--runs`.
    pub runs: Option<usize>,
    /// `--seed`.
    pub seed: Option<u64>,
    /// `--guidance`.
    pub guidance: Option<String>,
    /// `--guidance-option`s.
    pub guidance_options: Vec<String>,
}

/// The campaign of a scenario document with the command line's choices; a collector (flies
/// nothing, merges shards) when `collect`.
pub fn build_campaign(
    scenario_text: &str,
    args: &CampaignArgs,
    collect: bool,
) -> Result<Campaign, Error> {
    let mut prepared = api::Prepared::from_json(scenario_text)?;
    choose_guidance(
        &mut prepared.scenario,
        args.guidance.as_deref(),
        &args.guidance_options,
    )?;
    let mut spec: CampaignSpec = prepared.scenario.campaign.unwrap_or_default();
    if args.guidance.is_some() {
        spec.guidance = None;
    }
    if let Some(r) = args.runs {
        spec.runs = r;
    }
    if let Some(s) = args.seed {
        spec.seed = s;
    }
    if collect {
        Campaign::collector(prepared, spec)
    } else {
        Campaign::new(prepared, spec)
    }
}

/// `parafoil montecarlo SCENARIO.json --runs N --seed S [--threads T] [--json]
/// [--shard K/N --records FILE]`: with `--shard`, flies that shard's runs only and writes its
/// records (nothing on stdout; `parafoil merge` prints the report).
pub fn montecarlo(
    path: &Path,
    args: &CampaignArgs,
    threads: usize,
    sharding: (Option<&str>, Option<&Path>),
    json: bool,
) -> Result<(), Error> {
    let text = super::read_text(
        path,
        parafoil_planner::scenario::MAX_SCENARIO_BYTES,
        "scenario",
    )?;
    let mut campaign = build_campaign(&text, args, false)?;
    let shard = match sharding {
        (Some(s), Some(_)) => Some(super::shards::parse_shard(s)?),
        (Some(_), None) => {
            return Err(parafoil_planner::error::invalid(
                "--records",
                "--shard needs --records FILE, where the shard's records go",
            ))
        }
        (None, _) => None,
    };
    if let Some(shard) = shard {
        campaign.set_shard(shard)?;
        if let Some(file) = sharding.1 {
            if super::shards::already_done(file, &campaign) {
                eprintln!(
                    "shard {}/{}: {} already holds its records (same campaign); skipped",
                    shard.index,
                    shard.count,
                    file.display()
                );
                return Ok(());
            }
        }
    }
    let runs = campaign.shard_runs();
    let bar = progress_bar(runs as u64, "drops");
    let start = Instant::now();
    campaign.run_parallel(threads, &|done| bar.set_position(done as u64))?;
    bar.finish_and_clear();
    let elapsed = start.elapsed();
    if let Some(file) = sharding.1 {
        super::shards::write_records(file, &text, args, &campaign)?;
    }
    if shard.is_none() {
        print_report(&campaign, json)?;
    }
    let shard = campaign.shard();
    eprintln!(
        "timing: {} drops (shard {}/{}) in {:.3} s on {} thread(s) ({:.2} ms per drop)",
        runs,
        shard.index,
        shard.count,
        elapsed.as_secs_f64(),
        threads,
        elapsed.as_secs_f64() * 1e3 / runs.max(1) as f64
    );
    Ok(())
}

/// The campaign's report on stdout, text or JSON (what `parafoil merge` prints too).
pub fn print_report(campaign: &Campaign, json: bool) -> Result<(), Error> {
    let stats = campaign.statistics();
    // The nominal deployment (a priori wind, the scenario's release); each run deploys in its
    // own wind from its own release.
    let opening = campaign.prepared().drop.as_ref().map(|d| d.opening);
    if json {
        let mut report = campaign_report(&stats, campaign)?;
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
    Ok(())
}
