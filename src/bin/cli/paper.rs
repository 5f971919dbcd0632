//! `parafoil paper`: the paper's Monte Carlo table (Sec. VI) beside other guidance kinds, as a
//! terminal table, markdown (for the README) or the full JSON report.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use parafoil_planner::experiment::{self, CellReport, ExperimentOptions, ExperimentReport, CASES};
use parafoil_planner::scenario::wind_source::profiles_from_files;
use parafoil_planner::wind::profile::WindProfile;
use parafoil_planner::wind::sounding::MAX_TEXT_BYTES;
use parafoil_planner::Error;

use super::sim::progress_bar;
use super::to_json;

/// Every sounding in every file of `dir`, uncapped (the experiment caps per case); what was
/// skipped, and why, goes to stderr.
pub fn load_soundings(dir: &Path) -> Result<Vec<WindProfile>, Error> {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| {
            parafoil_planner::error::invalid("--soundings", format!("{}: {e}", dir.display()))
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x != "md"))
        .collect();
    entries.sort();
    // A file that cannot be read is skipped like one that does not decode or parse.
    let mut skipped = Vec::new();
    let mut files = Vec::new();
    for p in &entries {
        match super::read_bytes(p, MAX_TEXT_BYTES, "--soundings") {
            Ok(b) => files.push((p.display().to_string(), b)),
            Err(e) => skipped.push(e.to_string()),
        }
    }
    let (profiles, reasons) =
        profiles_from_files(files.iter().map(|(n, b)| (n.as_str(), b.as_slice())));
    skipped.extend(reasons);
    let winds: Vec<WindProfile> = profiles;
    eprintln!("{}", skip_report(entries.len(), winds.len(), &skipped));
    if winds.is_empty() {
        return Err(parafoil_planner::error::invalid(
            "--soundings",
            format!("no usable soundings in {}", dir.display()),
        ));
    }
    Ok(winds)
}

/// What `--soundings` used and what it skipped, and why (one line each).
pub fn skip_report(files: usize, profiles: usize, skipped: &[String]) -> String {
    let mut out = format!(
        "soundings: {profiles} profile(s) from {files} file(s); {} skipped",
        skipped.len()
    );
    for s in skipped {
        out.push_str("\n  skipped ");
        out.push_str(s);
    }
    out
}

/// Output format of `parafoil paper`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Fixed-width text for a terminal.
    Text,
    /// Markdown tables.
    Markdown,
    /// The full JSON report.
    Json,
}

/// `parafoil paper [--soundings DIR] [--runs N] [--seed S] [--guidance LIST] [--wind-error M]
/// [--cap C] [--release R] [--threads T] [--json | --markdown] [--json-out FILE]`.
pub fn paper(
    soundings: Option<&Path>,
    options: &ExperimentOptions,
    threads: usize,
    format: Format,
    json_out: Option<&Path>,
) -> Result<(), Error> {
    let (winds, source) = match soundings {
        Some(dir) => (load_soundings(dir)?, dir.display().to_string()),
        None => (experiment::synthetic_winds(), "built-in synthetic".into()),
    };
    let total = CASES.len() * experiment::MODES.len() * options.guidances.len();
    let bar = progress_bar(total as u64, "cells");
    let start = Instant::now();
    let report = experiment::run(&winds, options, threads, &mut |done, _| {
        bar.set_position(done as u64)
    })?;
    bar.finish_and_clear();
    let elapsed = start.elapsed();
    if let Some(path) = json_out {
        let text = serde_json::to_string_pretty(&to_json(&report)?).unwrap_or_default();
        std::fs::write(path, text).map_err(|e| {
            parafoil_planner::error::invalid("--json-out", format!("{}: {e}", path.display()))
        })?;
    }
    match format {
        Format::Json => outln!(
            "{}",
            serde_json::to_string_pretty(&to_json(&report)?).unwrap_or_default()
        ),
        Format::Text => outln!("{}", text_table(&report, &source)),
        Format::Markdown => outln!("{}", markdown_table(&report, &source)),
    }
    eprintln!(
        "timing: {} drops in {:.1} s on {} thread(s)",
        report.cells.len() * options.runs,
        elapsed.as_secs_f64(),
        threads
    );
    Ok(())
}

fn header_line(r: &ExperimentReport, source: &str) -> String {
    let o = &r.options;
    // The switches set over the guidance kinds' own (`--guidance-option`), as the scenario
    // spells them; nothing when none is.
    let switches = serde_json::to_value(o.guidance_options)
        .ok()
        .and_then(|v| v.as_object().cloned())
        .filter(|m| !m.is_empty())
        .map(|m| {
            let set: Vec<String> = m
                .iter()
                .map(|(k, v)| match v.as_bool() {
                    Some(true) => format!("{k}=on"),
                    _ => format!("{k}=off"),
                })
                .collect();
            format!(" Guidance options: {}.", set.join(", "))
        })
        .unwrap_or_default();
    let line = format!(
        "Paper experiment: {} drops per cell, seed {}, winds drawn from {} profiles ({source}), \
         capped at 30 m/s over the {}; wind error {}; release {}.",
        o.runs,
        o.seed,
        r.wind_profiles,
        match o.cap {
            experiment::WindCap::DropColumn => "drop's column",
            experiment::WindCap::WholeColumn => "whole sounding",
        },
        match o.wind_error {
            parafoil_planner::sim::wind_error::WindErrorModel::Bound => "|W̃| = 0.2 V0 (bound)",
            parafoil_planner::sim::wind_error::WindErrorModel::Soft => "soft (|W̃| ≤ 0.2 V0)",
        },
        match o.release {
            experiment::ReleaseHeights::Eta => "P1 360 m / P2 1000 m AGL (the paper's η ranges)",
            experiment::ReleaseHeights::Stated => "P1 600 m / P2 1200 m AGL (as stated)",
        }
    );
    line + &switches
}

fn max100(c: &CellReport) -> String {
    match &c.statistics.max_of_100 {
        Some(b) => format!("{:.1} [{:.1}, {:.1}]", b.median_m, b.p05_m, b.p95_m),
        None => "-".into(),
    }
}

fn published(c: &CellReport) -> String {
    let p = &c.published;
    let mut s = format!("{}/{}", p.mean_m, p.max_m);
    if let (Some(a), Some(b)) = (p.outside_rmin, p.outside_2rmin) {
        let _ = write!(s, " ({a}/{b} out)");
    }
    s
}

/// Columns: (header, width, value).
type Column = (&'static str, usize, fn(&CellReport) -> String);

const COLUMNS: [Column; 14] = [
    ("mean", 7, |c| format!("{:.2}", c.statistics.miss_m.mean)),
    ("median", 7, |c| {
        format!("{:.2}", c.statistics.miss_m.median)
    }),
    ("p90", 7, |c| format!("{:.1}", c.statistics.miss_m.p90)),
    ("max", 7, |c| format!("{:.1}", c.statistics.miss_m.max)),
    ("max/100 med [5,95%]", 21, max100),
    ("CEP50", 6, |c| format!("{:.2}", c.statistics.cep50_m)),
    ("out R/2R", 9, |c| {
        format!(
            "{}/{}",
            c.statistics.outside_rmin, c.statistics.outside_2rmin
        )
    }),
    ("hdg° med/p90/max >30", 22, |c| {
        let h = &c.statistics.heading_error;
        format!(
            "{:.0}/{:.0}/{:.0} {:.0}%",
            h.median_deg,
            h.p90_deg,
            h.max_deg,
            100.0 * h.share_over_30_deg
        )
    }),
    ("along bias/p90|", 15, |c| {
        let a = &c.statistics.along_track;
        format!("{:+.1}/{:.1}", a.mean_m, a.p90_abs_m)
    }),
    ("cross bias/p90|", 15, |c| {
        let a = &c.statistics.cross_track;
        format!("{:+.1}/{:.1}", a.mean_m, a.p90_abs_m)
    }),
    ("td h/v m/s", 10, |c| {
        format!(
            "{:.1}/{:.1}",
            c.statistics.touchdown_horizontal_mps.mean, c.statistics.touchdown_vertical_mps.mean
        )
    }),
    ("travel bank°/brake", 18, |c| {
        format!(
            "{:.0}/{:.2}",
            c.statistics.bank_travel_deg.mean, c.statistics.brake_travel.mean
        )
    }),
    ("fail", 4, |c| c.statistics.failed.to_string()),
    ("η at release", 12, |c| {
        let e = &c.statistics.release_eta;
        format!("{:.1}–{:.1}", e.min, e.max)
    }),
];

/// The fixed-width table: one block per case, a line per mode × guidance, the paper's values on
/// its mode's first line.
pub fn text_table(r: &ExperimentReport, source: &str) -> String {
    let mut out = header_line(r, source);
    out.push('\n');
    let _ = write!(out, "{:<21} {:<11}", "mode", "guidance");
    for (h, w, _) in COLUMNS {
        let _ = write!(out, " {h:>w$}");
    }
    let _ = writeln!(out, "  {:<18}", "paper mean/max");
    let mut case = "";
    let mut mode = "";
    for c in &r.cells {
        if c.case != case {
            case = c.case;
            mode = "";
            let title = CASES
                .iter()
                .find(|k| k.id == c.case)
                .map_or("", |k| k.title);
            let _ = writeln!(
                out,
                "{} — {title}; R_min {:.1} m; released at {} m (paper η {}–{})",
                c.case,
                c.statistics.rmin_m,
                c.release_height_m,
                c.paper_eta_range.0,
                c.paper_eta_range.1
            );
        }
        let mode_cell = if c.mode != mode { c.mode } else { "" };
        mode = c.mode;
        let _ = write!(out, "{:<21} {:<11}", mode_cell, c.guidance);
        for (_, w, f) in COLUMNS {
            let _ = write!(out, " {:>w$}", f(c));
        }
        let paper = if c.guidance == "paper" {
            published(c)
        } else {
            String::new()
        };
        let _ = writeln!(out, "  {paper}");
    }
    out.push_str(LEGEND);
    out
}

const LEGEND: &str =
    "Miss distances in m about the target, over landed runs (failures in `fail`). \
max/100: median and 5–95 % interval of the largest miss in each block of 100 runs (the paper's \
maxima are of 100 drops). out R/2R: landings outside R_min / 2 R_min. hdg: |final heading − \
into-wind heading|, share above 30°. along/cross: landing in the landing-heading frame (along > 0 \
long, cross > 0 right), mean and 90th percentile of |·|. td: mean touchdown ground / sink speed. \
travel: mean travel of the bank command (degrees) and of the brake command (fractions of full \
brake) per drop, the sum of the commands' changes cycle to cycle (control effort). \
η: altitude margin at release, min–max over all runs. Paper: mean/max miss of its 100 drops \
(landings outside R_min/2 R_min where the text gives them).";

/// Markdown tables (one per case) for the README.
pub fn markdown_table(r: &ExperimentReport, source: &str) -> String {
    let mut out = header_line(r, source);
    out.push_str("\n\n");
    let mut case = "";
    for c in &r.cells {
        if c.case != case {
            if !case.is_empty() {
                out.push('\n');
            }
            case = c.case;
            let title = CASES
                .iter()
                .find(|k| k.id == c.case)
                .map_or("", |k| k.title);
            let _ = writeln!(
                out,
                "**{} — {title}** (R_min {:.1} m, released at {} m, paper η {}–{})\n",
                c.case,
                c.statistics.rmin_m,
                c.release_height_m,
                c.paper_eta_range.0,
                c.paper_eta_range.1
            );
            out.push_str("| mode | guidance |");
            for (h, _, _) in COLUMNS {
                let _ = write!(out, " {} |", h.replace('|', "\\|"));
            }
            out.push_str(" paper mean/max |\n|---|---|");
            for _ in COLUMNS {
                out.push_str("---:|");
            }
            out.push_str("---|\n");
        }
        let _ = write!(out, "| {} | {} |", c.mode, c.guidance);
        for (_, _, f) in COLUMNS {
            let _ = write!(out, " {} |", f(c));
        }
        let paper = if c.guidance == "paper" {
            published(c)
        } else {
            String::new()
        };
        let _ = writeln!(out, " {paper} |");
    }
    out.push('\n');
    out.push_str(LEGEND);
    out.push('\n');
    out
}
