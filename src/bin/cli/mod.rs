//! Command-line interface: argument parsing with clap; every subcommand is a thin call into the
//! library and prints text or JSON.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use parafoil_planner::frames::rad_to_deg;
use parafoil_planner::model::canopy::Preset;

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
        println!(
            "{}",
            serde_json::to_string_pretty(&specs).unwrap_or_default()
        );
        return Ok(());
    }
    println!(
        "{:<12} {:>6} {:>8} {:>9} {:>10} {:>10}",
        "preset", "L/D", "V0 m/s", "γ_G deg", "r_min m", "τ_360 m"
    );
    for p in Preset::ALL {
        let c = p.canopy();
        let perf = c.performance(c.reference_density);
        println!(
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
