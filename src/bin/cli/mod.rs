//! Command-line interface: argument parsing with clap; every subcommand is a thin call into the
//! library and prints text or JSON.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use parafoil_planner::frames::rad_to_deg;
use parafoil_planner::model::canopy::Preset;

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
}

/// Parses the arguments and runs the subcommand.
pub fn run() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Canopies { json } => canopies(json),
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
