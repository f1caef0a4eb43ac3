//! The native command line: `grainbox run`, `scenes`, `bench`, `sweep`, `merge`,
//! `figure`, `snapshot`.
//!
//! Errors in flags and values print a message that names the flag or key and exit with
//! code 2.

mod args;
mod bench;
mod canvas;
mod fields_out;
mod figure;
mod maps_png;
mod plot;
pub mod progress;
mod run;
mod samplers;
mod scenes;
mod snapshot;
pub mod sweep;
mod windows;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Exit code for bad input.
const BAD_INPUT: u8 = 2;

/// grainbox: event-driven simulation of convection in vibrated granular gases.
#[derive(Parser, Debug)]
#[command(name = "grainbox", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Runs one simulation headless: summary.json, series.csv, fields.json and maps.
    Run(run::RunArgs),
    /// Lists the built-in scenes and their parameters.
    Scenes,
    /// Measures speed (`core`), the cost of each effect (`effects`), of accuracy
    /// (`accuracy`), of the app's frames (`frame`) and accuracy presets (`presets`).
    Bench(bench::BenchArgs),
    /// Runs the members of a sweep (built-in or a TOML spec) in parallel, each into its
    /// own directory; writes sweep.csv. --plan lists them, --member/--chunk run a part.
    Sweep(sweep::SweepArgs),
    /// Joins member directories of one sweep (from any machines) into sweep.csv and its
    /// plot; says which members are missing.
    Merge(sweep::merge::MergeArgs),
    /// Makes a figure of the paper (fig2, fig3, fig4): its runs, the picture, its numbers
    /// and claims.csv (does each claim hold, at grainbox's error?). --plan lists its runs,
    /// --member/--chunk run a part.
    Figure(figure::FigureArgs),
    /// Renders the app or one of its views headless to a PNG (wgpu; software GPU works).
    Snapshot(snapshot::SnapshotArgs),
}

/// Runs the command line with `std::env::args()`.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { BAD_INPUT } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        Command::Run(args) => run::run(&args),
        Command::Scenes => {
            scenes::print();
            Ok(())
        }
        Command::Bench(args) => bench::bench(&args),
        Command::Sweep(args) => sweep::sweep(&args),
        Command::Merge(args) => sweep::merge::merge(&args),
        Command::Snapshot(args) => snapshot::snapshot(&args),
        Command::Figure(args) => figure::figure(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::BadInput(msg)) => {
            eprintln!("grainbox: error: {msg}");
            ExitCode::from(BAD_INPUT)
        }
        Err(CliError::Io(msg)) => {
            eprintln!("grainbox: {msg}");
            ExitCode::FAILURE
        }
        Err(CliError::Stalled(msg)) => {
            eprintln!("grainbox: error: {msg}");
            ExitCode::FAILURE
        }
    }
}

/// What went wrong in a command.
#[derive(Debug)]
pub enum CliError {
    /// Bad flags or values (exit code 2).
    BadInput(String),
    /// Could not write output (exit code 1).
    Io(String),
    /// The simulation stalled: its clock stopped (exit code 1; the stall detector's
    /// message).
    Stalled(String),
}

/// `Err` when `end` says the run stopped because `sim` stalled.
pub fn check_run(
    sim: &grainbox_core::Simulation,
    end: grainbox_core::RunEnd,
) -> Result<(), CliError> {
    match (end, sim.stall()) {
        (grainbox_core::RunEnd::Stalled, Some(stall)) => Err(CliError::Stalled(stall.to_string())),
        (grainbox_core::RunEnd::Stalled, None) => {
            Err(CliError::Stalled("the simulation stalled".into()))
        }
        _ => Ok(()),
    }
}

impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        Self::Io(e.to_string())
    }
}
