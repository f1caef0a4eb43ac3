//! `grainbox bench presets`: the accuracy presets' prices ([`Preset`]): on the
//! `experiment` scene (N = 1000), 20 s of warm-up without sampling, then 10 simulated s
//! without a sampler and with each preset's, interleaved, `--rounds` per seed (the errors
//! from the first round, which then runs on to 60 s). Prints the overhead per run and the
//! error after 10 s and 60 s.
//!
//! Run it in a release build (`cargo run --release -- bench presets`).

use std::time::Instant;

use clap::Args;

use super::CliError;
use super::stats::{range, upper_median};
use crate::app::accuracy::{Convergence, Preset};
use crate::app::measure::Measure;
use crate::app::state::Settings;
use crate::cli::args;
use grainbox_core::{NoSampler, Simulation, scenes};

/// Flags of `grainbox bench presets`.
#[derive(Args, Debug)]
pub struct PresetArgs {
    /// Seeds (1, 2, …).
    #[arg(long, default_value_t = 3, value_parser = args::at_least_one)]
    pub seeds: usize,
    /// Interleaved rounds per seed.
    #[arg(long, default_value_t = 5, value_parser = args::at_least_one)]
    pub rounds: usize,
}

/// Runs `grainbox bench presets`.
pub fn bench_presets(args: &PresetArgs) -> Result<(), CliError> {
    let params = scenes::find("experiment")
        .ok_or_else(|| CliError::Io("no experiment scene".into()))?
        .params;
    let new = |seed| Simulation::new(params, seed).map_err(|e| CliError::BadInput(e.to_string()));
    let count = Preset::ALL.len();
    let mut overhead: Vec<Vec<f64>> = vec![Vec::new(); count];
    let mut error: Vec<Vec<f64>> = vec![Vec::new(); count];
    let mut error_60: Vec<Vec<f64>> = vec![Vec::new(); count];
    for seed in 1..=args.seeds as u64 {
        let mut warm = new(seed)?;
        warm.advance(20.0);
        let t_end = warm.time() + 10.0;
        for round in 0..args.rounds {
            let mut bare = warm.clone();
            let t0 = Instant::now();
            bare.run(t_end, u64::MAX, &mut NoSampler);
            let wall_bare = t0.elapsed().as_secs_f64();
            for (i, p) in Preset::ALL.into_iter().enumerate() {
                let mut fields = Settings::default().fields;
                let mut acc = Settings::default().accuracy;
                p.apply(&mut fields, &mut acc);
                let mut sim = warm.clone();
                let mut m = Measure::new(&sim, &fields);
                let t0 = Instant::now();
                sim.run(t_end, u64::MAX, m.sampler_mut());
                let wall = t0.elapsed().as_secs_f64();
                let x = Convergence::of(&m.sampler_mut().fields()).overall();
                overhead[i].push(wall / wall_bare - 1.0);
                if round == 0 {
                    error[i].push(x);
                    sim.run(t_end + 50.0, u64::MAX, m.sampler_mut());
                    let x60 = Convergence::of(&m.sampler_mut().fields()).overall();
                    println!(
                        "seed {seed} {:>11}: converged to {:.2} % after 60 s",
                        p.name(),
                        100.0 * x60
                    );
                    error_60[i].push(x60);
                }
                println!(
                    "seed {seed} round {round} {:>11}: bare {wall_bare:.3} s, with sampling \
                     {wall:.3} s ({:+.1} %), converged to {:.2} %",
                    p.name(),
                    100.0 * (wall / wall_bare - 1.0),
                    100.0 * x
                );
            }
        }
    }
    // (median, least, largest).
    let summary = |v: &[f64]| {
        let (lo, hi) = range(v);
        (upper_median(v), lo, hi)
    };
    for (i, p) in Preset::ALL.into_iter().enumerate() {
        let (om, olo, ohi) = summary(&overhead[i]);
        let (em, elo, ehi) = summary(&error[i]);
        let (e6, e6lo, e6hi) = summary(&error_60[i]);
        println!(
            "{:>11}: overhead median {:+.1} % ({:+.1} … {:+.1} %), error after 10 s median \
             {:.2} % ({:.2} … {:.2} %), after 60 s {:.2} % ({:.2} … {:.2} %)",
            p.name(),
            100.0 * om,
            100.0 * olo,
            100.0 * ohi,
            100.0 * em,
            100.0 * elo,
            100.0 * ehi,
            100.0 * e6,
            100.0 * e6lo,
            100.0 * e6hi
        );
    }
    Ok(())
}
