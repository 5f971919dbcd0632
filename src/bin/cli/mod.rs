//! Command-line interface: argument parsing with clap; every subcommand is a thin call into the
//! library and prints text or JSON.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use parafoil_planner::frames::rad_to_deg;
use parafoil_planner::model::canopy::Preset;

/// `println!` that ignores a closed pipe (`parafoil plan S.json | head` must not panic).
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout().lock(), $($arg)*);
    }};
}

mod carp;
mod plan;
mod sim;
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
    /// Parse a wind sounding (Wyoming TEXT:LIST/CSV, IGRA 2, simple CSV) and show what was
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
        /// Guidance law (overrides the scenario's).
        #[arg(long, value_parser = ["paper", "homing", "t-approach"])]
        guidance: Option<String>,
        /// Print JSON (with the time histories).
        #[arg(long)]
        json: bool,
    },
    /// A Monte Carlo campaign of the scenario with the paper's dispersions.
    Montecarlo {
        /// The scenario JSON.
        scenario: PathBuf,
        /// Number of drops (default: the scenario's `campaign.runs`, else 100).
        #[arg(long)]
        runs: Option<usize>,
        /// Campaign seed (default: the scenario's `campaign.seed`, else 1).
        #[arg(long)]
        seed: Option<u64>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Print the JSON report.
        #[arg(long)]
        json: bool,
    },
    /// The paper's Monte Carlo table (Sec. VI), side by side with the homing and T-approach
    /// baselines.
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
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Print one JSON report per case, mode and guidance.
        #[arg(long)]
        json: bool,
    },
}

fn threads(requested: Option<usize>) -> usize {
    requested
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .max(1)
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
    let meta = std::fs::metadata(path).map_err(|e| {
        parafoil_planner::error::invalid("scenario", format!("{}: {e}", path.display()))
    })?;
    if meta.len() as usize > parafoil_planner::scenario::MAX_SCENARIO_BYTES {
        return Err(parafoil_planner::error::invalid(
            "scenario",
            format!(
                "{} is {} bytes; at most {} are accepted",
                path.display(),
                meta.len(),
                parafoil_planner::scenario::MAX_SCENARIO_BYTES
            ),
        ));
    }
    let text = std::fs::read_to_string(path).map_err(|e| {
        parafoil_planner::error::invalid("scenario", format!("{}: {e}", path.display()))
    })?;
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
            json,
        } => wind::run(&file, pick, ground_elevation, json),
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
            json,
        } => sim::simulate(&scenario, guidance.as_deref(), json),
        Command::Montecarlo {
            scenario,
            runs,
            seed,
            threads: t,
            json,
        } => sim::montecarlo(&scenario, runs, seed, threads(t), json),
        Command::Paper {
            soundings,
            runs,
            seed,
            threads: t,
            json,
        } => sim::paper(soundings.as_deref(), runs, seed, threads(t), json),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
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
