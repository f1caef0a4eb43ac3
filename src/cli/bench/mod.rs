//! `grainbox bench SUITE`: one module per sub-command (`core`, `effects`, `accuracy`,
//! `picture`, `frame`, `presets`, `tracers`), the two parts of `core` that are benchmarks of their
//! own (`friction_split`, `queue`), and the statistics they all report ([`stats`]).
//!
//! # Adding a benchmark
//! A file here named after its sub-command, with its flags (a clap `Args` struct) and
//! the function that runs it; a variant of [`Suite`] (its doc is the `--help` line) and
//! an arm in [`bench`]; medians, ranges and spreads from [`stats`], so that its numbers
//! mean what the other suites' do; a run on small settings in `tests/cli.rs`; its
//! figures, with the command that reproduces them, in docs/benchmarks.md.

mod accuracy;
mod core;
mod effects;
mod frame;
mod friction_split;
mod picture;
mod presets;
mod queue;
mod stats;
mod tracers;

use clap::{Args, Subcommand};

use super::CliError;

/// Which benchmark.
// Parsed once per process: the size of its largest variant (a scene's parameters) costs
// nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Subcommand, Debug)]
pub enum Suite {
    /// Event-loop speed: dense elastic disks, the paper scene, scaling with N.
    Core(core::CoreArgs),
    /// What each effect costs on the paper scene, on and off: DIR/effects.csv.
    Effects(effects::EffectsArgs),
    /// Error of the maps against wall time for every accuracy knob: DIR/accuracy.{csv,png,md}.
    Accuracy(accuracy::AccuracyArgs),
    /// Wall time from opening, or from a change, until the app's flow picture matches the
    /// converged one: DIR/picture.csv and the reference flows.
    Picture(picture::PictureArgs),
    /// The app's frame CPU time at N = 4000 (headless, no GPU), and where a frame goes.
    Frame(frame::FrameArgs),
    /// What each accuracy preset of the app costs in wall time, and the error it reaches.
    Presets(presets::PresetArgs),
    /// What following tracers costs the core: the same run with and without them.
    Tracers(tracers::TracersArgs),
}

/// Flags of `grainbox bench`.
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// The benchmark to run.
    #[command(subcommand)]
    pub suite: Suite,
}

/// Runs `grainbox bench`.
pub fn bench(args: &BenchArgs) -> Result<(), CliError> {
    match &args.suite {
        Suite::Core(a) => core::bench_core(a),
        Suite::Effects(a) => effects::bench_effects(a),
        Suite::Accuracy(a) => accuracy::bench_accuracy(a),
        Suite::Picture(a) => picture::bench_picture(a),
        Suite::Frame(a) => frame::bench_frame(a),
        Suite::Presets(a) => presets::bench_presets(a),
        Suite::Tracers(a) => tracers::bench_tracers(a),
    }
}
