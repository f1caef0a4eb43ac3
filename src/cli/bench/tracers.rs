//! `grainbox bench tracers`: what following tracers costs the core. The same settled
//! state of a scene is run for the same simulated time with the app's field sampler
//! alone and with the tracers beside it (the trajectory is the same either way: only the
//! recording differs), in rounds that alternate which goes first; the cost is the median
//! of the rounds' wall-time ratios (with / without − 1), with the medians of each. On a
//! noisy machine count instructions instead: under `valgrind --tool=callgrind` the
//! inclusive counts of `run_with_tracers` and `run_without_tracers` are the two runs
//! (docs/benchmarks.md, "Tracers").

use std::time::Instant;

use clap::Args;

use super::CliError;
use super::stats::{median, range};
use crate::cli::args;
use grainbox_core::{Sampler, Simulation, scenes};
use grainbox_measure::Pair;
use grainbox_measure::fields::{FieldConfig, FieldSampler};
use grainbox_measure::tracers::{MAX_TRACERS, Tracers};

/// Flags of `grainbox bench tracers`.
#[derive(Args, Debug)]
pub struct TracersArgs {
    /// Built-in scene to run.
    #[arg(long, default_value = "experiment")]
    pub scene: String,
    /// Tracers followed (at most 50).
    #[arg(long, default_value_t = 8)]
    pub count: usize,
    /// Simulated seconds per run.
    #[arg(long, default_value_t = 20.0, value_parser = args::positive)]
    pub time: f64,
    /// Rounds (each runs both, in alternating order).
    #[arg(long, default_value_t = 7, value_parser = args::at_least_one)]
    pub rounds: usize,
}

/// Wall seconds `sim` takes to run `time` simulated seconds feeding `sampler`.
fn timed(mut sim: Simulation, time: f64, sampler: &mut dyn Sampler) -> f64 {
    let t = sim.time() + time;
    let clock = Instant::now();
    sim.run(t, u64::MAX, sampler);
    clock.elapsed().as_secs_f64()
}

/// Wall time of a run feeding the field sampler alone, s. Not inlined, so that a
/// profiler (callgrind's inclusive counts) sees the two runs apart.
#[inline(never)]
fn run_without_tracers(sim: &Simulation, time: f64) -> f64 {
    let mut fields = FieldSampler::new(sim, FieldConfig::default());
    timed(sim.clone(), time, &mut fields)
}

/// Wall time of the same run feeding the field sampler and `count` tracers, s (not
/// inlined, as [`run_without_tracers`]).
#[inline(never)]
fn run_with_tracers(sim: &Simulation, count: usize, time: f64) -> f64 {
    let mut fields = FieldSampler::new(sim, FieldConfig::default());
    let mut tracers = Tracers::with_count(sim, count);
    let mut both = Pair {
        a: &mut fields,
        b: &mut tracers,
    };
    timed(sim.clone(), time, &mut both)
}

/// Wall time of one run without tracers and one with, s.
fn round(sim: &Simulation, count: usize, time: f64, tracers_first: bool) -> (f64, f64) {
    if tracers_first {
        let w = run_with_tracers(sim, count, time);
        (run_without_tracers(sim, time), w)
    } else {
        let wo = run_without_tracers(sim, time);
        (wo, run_with_tracers(sim, count, time))
    }
}

/// Runs `grainbox bench tracers`.
pub fn bench_tracers(args: &TracersArgs) -> Result<(), CliError> {
    let scene = scenes::find(&args.scene)
        .ok_or_else(|| CliError::BadInput(format!("no scene called '{}'", args.scene)))?;
    if args.count > MAX_TRACERS {
        return Err(CliError::BadInput(format!(
            "--count {}: at most {MAX_TRACERS}",
            args.count
        )));
    }
    let mut sim =
        Simulation::new(scene.params, 1).map_err(|e| CliError::BadInput(e.to_string()))?;
    sim.advance(15.0);
    let events = {
        let mut s = sim.clone();
        let before = s.counters().total();
        s.advance(args.time);
        s.counters().total() - before
    };
    println!(
        "bench tracers: {}, N = {}, {} tracers, {} simulated s per run ({:.2} M events), {} rounds",
        args.scene,
        sim.len(),
        args.count,
        args.time,
        events as f64 / 1e6,
        args.rounds
    );
    let (mut off, mut on, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..args.rounds {
        let (wo, w) = round(&sim, args.count, args.time, k % 2 == 1);
        println!(
            "round {k}: without {wo:.3} s, with {w:.3} s ({:+.2} %)",
            100.0 * (w / wo - 1.0)
        );
        off.push(wo);
        on.push(w);
        ratios.push(w / wo - 1.0);
    }
    let (lo, hi) = range(&ratios);
    println!(
        "without tracers: median {:.3} s ({:.2} M events/s); with: median {:.3} s ({:.2} M events/s)",
        median(&off),
        events as f64 / median(&off) / 1e6,
        median(&on),
        events as f64 / median(&on) / 1e6
    );
    println!(
        "cost of the tracers: {:+.2} % (median of the rounds' ratios; range {:+.2} to {:+.2} %)",
        100.0 * median(&ratios),
        100.0 * lo,
        100.0 * hi
    );
    Ok(())
}
