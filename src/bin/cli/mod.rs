//! Command-line interface: argument parsing with clap; every subcommand is a thin call into the
//! library and prints text or JSON.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use parafoil_planner::frames::rad_to_deg;
use parafoil_planner::scenario::canopy::Preset;

/// `println!` that ignores a closed pipe (`parafoil plan S.json | head` must not panic).
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout().lock(), $($arg)*);
    }};
}

mod carp;
mod paper;
mod plan;
mod shards;
mod sim;
mod study;
mod wind;

#[derive(Parser)]
#[command(
    name = "parafoil",
    version,
    about = "Parafoil drop planning and guidance (Rademacher et al. 2009)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the canopy presets and their planning performance.
    Canopies {
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Parse a wind sounding or forecast (Wyoming, IGRA 2, simple CSV, FB winds aloft,
    /// Open-Meteo, BUFKIT, SPC %RAW%, IEM RAOB JSON; README "Wind input formats") and show what was
    /// understood: station, time, units, ground elevation and the level table.
    Wind {
        /// The sounding file.
        file: PathBuf,
        /// Which sounding of a multi-sounding page (0-based; default the first).
        #[arg(long)]
        pick: Option<usize>,
        /// Ground elevation, m MSL (default: the station elevation, else the lowest level).
        #[arg(long)]
        ground_elevation: Option<f64>,
        /// Station of a multi-station input (FB product, IEM RAOB), e.g. `CAR`.
        #[arg(long)]
        station: Option<String>,
        /// Hour of a forecast or time of a profile, ISO 8601 UTC (e.g. `2026-06-21T12:00`).
        #[arg(long)]
        time: Option<String>,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Plan a drop: the hybrid planner's reference from the release (Sec. IV).
    Plan {
        /// The scenario JSON (see the README, "Scenario format").
        scenario: PathBuf,
        /// Print JSON (with the sampled reference) instead of a summary.
        #[arg(long)]
        json: bool,
    },
    /// Map the altitude margin η over release points around the target (η ≥ 0 is feasible).
    MarginMap {
        /// The scenario JSON.
        scenario: PathBuf,
        /// Half the side of the square map, m.
        #[arg(long, default_value_t = 2000.0)]
        half_width: f64,
        /// Cells per side.
        #[arg(long, default_value_t = 200)]
        resolution: usize,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// The CARP and release window of the scenario's run-in (needs `aircraft` and `run_in`).
    Carp {
        /// The scenario JSON.
        scenario: PathBuf,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Probability of reaching the target over a grid of release points (the scenario's
    /// `reach_map`; needs `aircraft`).
    ReachMap {
        /// The scenario JSON.
        scenario: PathBuf,
        /// Print JSON (with the probability grid).
        #[arg(long)]
        json: bool,
    },
    /// Simulate one drop: truth model, navigation errors and the chosen guidance.
    Simulate {
        /// The scenario JSON.
        scenario: PathBuf,
        /// Guidance law (overrides the scenario's; the scenario's default is adaptive).
        #[arg(long, value_parser = ["paper", "adaptive", "homing", "t-approach"])]
        guidance: Option<String>,
        /// Switch one addition of the paper guidance, NAME=on|off (repeatable; README,
        /// "Departures from the paper").
        #[arg(long = "guidance-option", value_name = "NAME=on|off")]
        guidance_options: Vec<String>,
        /// Print JSON (with the time histories).
        #[arg(long)]
        json: bool,
    },
    /// A Monte Carlo campaign: drops dispersed around the scenario's release (or the paper's square,
    /// `campaign.release_dispersion`) with the paper's model dispersions.
    Montecarlo {
        /// The scenario JSON.
        scenario: PathBuf,
        /// Number of drops (default: the scenario's `campaign.runs`, else 100).
        #[arg(long)]
        runs: Option<usize>,
        /// Campaign seed (default: the scenario's `campaign.seed`, else 1).
        #[arg(long)]
        seed: Option<u64>,
        /// Worker threads, 1 to 256 (default: all cores, at most 256).
        #[arg(long)]
        threads: Option<usize>,
        /// Guidance law (overrides the scenario's and its campaign's).
        #[arg(long, value_parser = ["paper", "adaptive", "homing", "t-approach"])]
        guidance: Option<String>,
        /// Switch one addition of the paper guidance, NAME=on|off (repeatable).
        #[arg(long = "guidance-option", value_name = "NAME=on|off")]
        guidance_options: Vec<String>,
        /// Fly only shard K of N (runs K, K + N, …) and write its records to `--records`
        /// instead of printing the report (`parafoil merge` prints it). `auto/N` takes K from
        /// PARAFOIL_SHARD_INDEX, SLURM_ARRAY_TASK_ID (less SLURM_ARRAY_TASK_MIN) or
        /// JOB_COMPLETION_INDEX. A records file that already holds this shard is kept (resume).
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Where the shard's records go (JSON; with `--shard`, or alone for shard 0/1).
        #[arg(long, value_name = "FILE")]
        records: Option<PathBuf>,
        /// Print the JSON report.
        #[arg(long)]
        json: bool,
    },
    /// Merge the records files of a sharded campaign (`montecarlo --shard K/N --records FILE`)
    /// or study (`study --shard K/N --records FILE`) and print its report or rows, byte for
    /// byte the unsplit run's. Refuses a missing shard, a repeated one and one of another
    /// campaign or study, naming the file and the runs (soundings).
    Merge {
        /// The records files, one per shard, in any order.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Print the JSON report (a study: JSON Lines).
        #[arg(long)]
        json: bool,
        /// A study's CSV goes to this file instead of stdout.
        #[arg(long, conflicts_with = "json")]
        csv: Option<PathBuf>,
        /// A study's aggregates by month and hour (CSV) go to this file.
        #[arg(long, value_name = "FILE")]
        aggregates: Option<PathBuf>,
    },
    /// A study over many soundings: for every sounding of every file given (Wyoming pages,
    /// IGRA 2 station files, single soundings, FB stations, BUFKIT/Open-Meteo hours, IEM
    /// profiles), the scenario with that wind: the plan's η at
    /// the release, feasibility and a small Monte Carlo's miss statistics; one row per
    /// sounding, CSV with units in the header (default) or JSON Lines.
    Study {
        /// The scenario JSON (its wind is replaced by each sounding).
        scenario: PathBuf,
        /// A sounding file or a directory of them (repeatable; `.md` files are left out).
        #[arg(long, required = true)]
        winds: Vec<PathBuf>,
        /// Monte Carlo drops per sounding.
        #[arg(long, default_value_t = 20)]
        runs: usize,
        /// Campaign seed (default: the scenario's `campaign.seed`, else 1).
        #[arg(long)]
        seed: Option<u64>,
        /// Worker threads (soundings in parallel), 1 to 256 (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Print JSON Lines (one object per sounding) instead of CSV.
        #[arg(long)]
        json: bool,
        /// Write the CSV to this file instead of stdout.
        #[arg(long, conflicts_with = "json")]
        csv: Option<PathBuf>,
        /// Write the aggregates (all soundings, each month of the year, each hour of the day:
        /// feasible share, CEP50/CEP90 of the pooled landings, mean probability of reach) as
        /// CSV to this file.
        #[arg(long, value_name = "FILE")]
        aggregates: Option<PathBuf>,
        /// Only soundings on or after this day, YYYY-MM-DD (UTC, the soundings' own times).
        #[arg(long, value_name = "DATE")]
        from: Option<String>,
        /// Only soundings on or before this day, YYYY-MM-DD.
        #[arg(long, value_name = "DATE")]
        to: Option<String>,
        /// Only soundings at these hours of the day, UTC (`00,12`; the hour written in the
        /// sounding's time: a launch at 11:04 is hour 11).
        #[arg(long, value_name = "HH,HH")]
        hours: Option<String>,
        /// Only soundings K, K + N, … (`auto/N`: K from the environment, as for montecarlo);
        /// their rows go to `--records`.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Where the shard's rows go (JSON).
        #[arg(long, value_name = "FILE")]
        records: Option<PathBuf>,
    },
    /// The paper's Monte Carlo table (Sec. VI), side by side with other guidance kinds: per case
    /// × mode × guidance the miss statistics, heading error, along/cross split, touchdown speeds,
    /// failures and the η range at release, with the paper's published values.
    Paper {
        /// A directory of soundings (every sounding of every file is used); default: built-in
        /// synthetic wind profiles.
        #[arg(long)]
        soundings: Option<PathBuf>,
        /// Drops per cell.
        #[arg(long, default_value_t = 100)]
        runs: usize,
        /// Campaign seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Guidance kinds, comma-separated (as the scenario spells them).
        #[arg(long, default_value = "paper,homing,t-approach")]
        guidance: String,
        /// Cases to fly, comma-separated (`p1-navigation`, `p1-mass`, `p1-aero`, `p1-wind`,
        /// `p1-all`, `p2-all`); default: all six.
        #[arg(long)]
        cases: Option<String>,
        /// A switch of the paper guidance's additions for every cell, over the guidance kind's
        /// own (README "Departures from the paper"); repeatable. For ablations.
        #[arg(long = "guidance-option", value_name = "NAME=on|off")]
        guidance_options: Vec<String>,
        /// Wind-error reading: `bound` (|W̃| = 0.2 V0, Fig. 13) or `soft` (uniform in [0, 0.2 V0]
        /// at release, then a slow walk).
        #[arg(long, default_value = "bound")]
        wind_error: String,
        /// What the 30 m/s cap scales by: `drop-column` (winds at and below the release height)
        /// or `whole-column` (the whole sounding's maximum).
        #[arg(long, default_value = "drop-column")]
        cap: String,
        /// Release heights: `eta` (360 / 1000 m AGL, the paper's η ranges) or `stated` (600 /
        /// 1200 m AGL).
        #[arg(long, default_value = "eta")]
        release: String,
        /// Worker threads, 1 to 256 (default: all cores, at most 256).
        #[arg(long)]
        threads: Option<usize>,
        /// Print the full JSON report (every cell's statistics, landings and failures).
        #[arg(long, conflicts_with = "markdown")]
        json: bool,
        /// Print markdown tables (for the README).
        #[arg(long)]
        markdown: bool,
        /// Also write the full JSON report to this file.
        #[arg(long)]
        json_out: Option<PathBuf>,
    },
}

/// Most worker threads `--threads` accepts: the campaigns split per drop, so more threads than
/// cores only add memory (a stack each) and scheduling; 256 covers the largest machines.
pub const MAX_THREADS: usize = 256;

fn threads(requested: Option<usize>) -> Result<usize, parafoil_planner::Error> {
    match requested {
        Some(n) if !(1..=MAX_THREADS).contains(&n) => Err(parafoil_planner::error::invalid(
            "--threads",
            format!("must be 1 to {MAX_THREADS}, got {n}"),
        )),
        Some(n) => Ok(n),
        None => Ok(std::thread::available_parallelism()
            .map_or(1, |n| n.get())
            .min(MAX_THREADS)),
    }
}

/// Reads at most `limit` bytes of `path` (a file, a pipe or a device: the bound is on what is
/// read, not on the size the file claims) and decodes the text (UTF-8 with or without a BOM,
/// UTF-16 with a BOM). `what` names the input in errors.
pub fn read_text(
    path: &std::path::Path,
    limit: usize,
    what: &str,
) -> Result<String, parafoil_planner::Error> {
    let bytes = read_bytes(path, limit, what)?;
    parafoil_planner::wind::sounding::text::decode(&bytes, what).map_err(|e| match e {
        parafoil_planner::Error::InvalidParameter { message, .. } => {
            parafoil_planner::error::invalid(what, format!("{}: {message}", path.display()))
        }
        other => other,
    })
}

/// At most `limit` bytes of `path`, read through a bounded reader (`take(limit + 1)`): more is
/// an error, whatever the file claims its size is (`/dev/zero`, a pipe).
pub fn read_bytes(
    path: &std::path::Path,
    limit: usize,
    what: &str,
) -> Result<Vec<u8>, parafoil_planner::Error> {
    use std::io::Read as _;
    let fail = |e: std::io::Error| {
        parafoil_planner::error::invalid(what, format!("{}: {e}", path.display()))
    };
    let file = std::fs::File::open(path).map_err(fail)?;
    let mut bytes = Vec::new();
    file.take(limit as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(fail)?;
    if bytes.len() > limit {
        return Err(parafoil_planner::error::invalid(
            what,
            format!(
                "{} is larger than {limit} bytes, the most accepted",
                path.display()
            ),
        ));
    }
    Ok(bytes)
}

/// Any report as a JSON value.
pub fn to_json<T: serde::Serialize>(v: &T) -> Result<serde_json::Value, parafoil_planner::Error> {
    serde_json::to_value(v).map_err(|e| parafoil_planner::Error::Planning(e.to_string()))
}

/// Prints `v` as pretty JSON with `extra` fields added (the bulk series that serde skips so the
/// wasm bindings can hand them over as typed arrays).
pub fn print_json_with<'a, T: serde::Serialize>(
    v: &T,
    extra: impl IntoIterator<Item = (&'a str, serde_json::Value)>,
) -> Result<(), parafoil_planner::Error> {
    let mut value = to_json(v)?;
    if let Some(obj) = value.as_object_mut() {
        for (name, series) in extra {
            obj.insert(name.to_string(), series);
        }
    }
    outln!(
        "{}",
        serde_json::to_string_pretty(&value).unwrap_or_default()
    );
    Ok(())
}

/// Reads and prepares a scenario file (size-bounded; errors name the file).
pub fn read_scenario(
    path: &std::path::Path,
) -> Result<parafoil_planner::api::Prepared, parafoil_planner::Error> {
    let text = read_text(
        path,
        parafoil_planner::scenario::MAX_SCENARIO_BYTES,
        "scenario",
    )?;
    parafoil_planner::api::Prepared::from_json(&text)
}

/// Parses the arguments and runs the subcommand.
pub fn run() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Canopies { json } => canopies(json),
        Command::Wind {
            file,
            pick,
            ground_elevation,
            station,
            time,
            json,
        } => wind::run(
            &file,
            wind::Choice {
                pick,
                ground_elevation,
                station,
                time,
            },
            json,
        ),
        Command::Plan { scenario, json } => plan::plan(&scenario, json),
        Command::MarginMap {
            scenario,
            half_width,
            resolution,
            json,
        } => plan::margin_map(&scenario, half_width, resolution, json),
        Command::Carp { scenario, json } => carp::carp(&scenario, json),
        Command::ReachMap { scenario, json } => carp::reach_map(&scenario, json),
        Command::Simulate {
            scenario,
            guidance,
            guidance_options,
            json,
        } => sim::simulate(&scenario, guidance.as_deref(), &guidance_options, json),
        Command::Montecarlo {
            scenario,
            runs,
            seed,
            threads: t,
            guidance,
            guidance_options,
            shard,
            records,
            json,
        } => threads(t).and_then(|t| {
            let args = sim::CampaignArgs {
                runs,
                seed,
                guidance,
                guidance_options,
            };
            sim::montecarlo(
                &scenario,
                &args,
                t,
                (shard.as_deref(), records.as_deref()),
                json,
            )
        }),
        Command::Merge {
            files,
            json,
            csv,
            aggregates,
        } => shards::merge(&files, json, csv, aggregates),
        Command::Study {
            scenario,
            winds,
            runs,
            seed,
            threads: t,
            json,
            csv,
            aggregates,
            from,
            to,
            hours,
            shard,
            records,
        } => threads(t).and_then(|t| {
            let filter = parafoil_planner::study::TimeFilter::parse(
                from.as_deref(),
                to.as_deref(),
                hours.as_deref(),
            )?;
            let rows = if json {
                study::Output::Json
            } else {
                study::Output::Csv(csv)
            };
            study::run(
                &scenario,
                &winds,
                &study::StudyArgs { runs, seed, filter },
                t,
                (shard.as_deref(), records.as_deref()),
                study::Outputs { rows, aggregates },
            )
        }),
        Command::Paper {
            soundings,
            runs,
            seed,
            guidance,
            cases,
            guidance_options,
            wind_error,
            cap,
            release,
            threads: t,
            json,
            markdown,
            json_out,
        } => threads(t).and_then(|t| {
            paper_options(runs, seed, &guidance, &wind_error, &cap, &release).and_then(|mut o| {
                if let Some(list) = cases.as_deref() {
                    o.cases = parafoil_planner::experiment::parse_cases(list)?;
                }
                sim::set_guidance_options(&mut o.guidance_options, &guidance_options)?;
                let format = if json {
                    paper::Format::Json
                } else if markdown {
                    paper::Format::Markdown
                } else {
                    paper::Format::Text
                };
                paper::paper(soundings.as_deref(), &o, t, format, json_out.as_deref())
            })
        }),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn paper_options(
    runs: usize,
    seed: u64,
    guidance: &str,
    wind_error: &str,
    cap: &str,
    release: &str,
) -> Result<parafoil_planner::experiment::ExperimentOptions, parafoil_planner::Error> {
    use parafoil_planner::experiment::{self, ReleaseHeights, WindCap};
    Ok(experiment::ExperimentOptions {
        runs,
        seed,
        guidances: experiment::parse_guidances(guidance)?,
        wind_error: parafoil_planner::sim::wind_error::WindErrorModel::from_id(wind_error)
            .map_err(|e| parafoil_planner::error::invalid("--wind-error", e.to_string()))?,
        cap: WindCap::from_id(cap)?,
        release: ReleaseHeights::from_id(release)?,
        ..Default::default()
    })
}

fn canopies(json: bool) -> Result<(), parafoil_planner::Error> {
    if json {
        let specs: Vec<_> = Preset::ALL.iter().map(|p| p.spec()).collect();
        outln!(
            "{}",
            serde_json::to_string_pretty(&specs).unwrap_or_default()
        );
        return Ok(());
    }
    outln!(
        "{:<12} {:>6} {:>8} {:>9} {:>10} {:>10}",
        "preset",
        "L/D",
        "V0 m/s",
        "γ_G deg",
        "r_min m",
        "τ_360 m"
    );
    for p in Preset::ALL {
        let c = p.canopy();
        let perf = c.performance(c.reference_density);
        outln!(
            "{:<12} {:>6.3} {:>8.2} {:>9.2} {:>10.1} {:>10.1}",
            p.id(),
            c.glide_ratio,
            c.airspeed,
            rad_to_deg(c.glide_angle()),
            c.min_turn_radius(),
            perf.tau_360()
        );
    }
    Ok(())
}
