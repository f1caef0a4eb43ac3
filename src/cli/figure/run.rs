//! Runs a figure's members in parallel (rayon), each into its own directory; a member
//! whose `summary.json` is already there is not run again.

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use rayon::prelude::*;

use super::members::Plan;
use crate::cli::CliError;
use crate::cli::sweep::{Row, measure, write_member};
use grainbox_measure::fields::FieldConfig;

/// Runs every member of `plan` that has no result yet into `dir/LABEL`, on `jobs` threads
/// (default: one per core), printing a line per member done.
pub fn run(
    figure: &str,
    plan: &Plan,
    dir: &Path,
    config: FieldConfig,
    jobs: Option<usize>,
) -> Result<(), CliError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::Io(format!("cannot create {}: {e}", dir.display())))?;
    let todo: Vec<usize> = (0..plan.members.len())
        .filter(|&k| {
            !dir.join(&plan.members[k].label)
                .join("summary.json")
                .is_file()
        })
        .collect();
    let total = plan.members.len();
    let done = AtomicUsize::new(total - todo.len());
    if todo.len() < total {
        eprintln!(
            "grainbox figure: {} of {total} members already done in {}",
            total - todo.len(),
            dir.display()
        );
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .map_err(|e| CliError::Io(format!("cannot start worker threads: {e}")))?;
    let clock = Instant::now();
    pool.install(|| {
        todo.into_par_iter().try_for_each(|k| {
            let m = &plan.members[k];
            let (fields, conv, wall, events) =
                measure(m.params, m.seed, plan.warmup, plan.time, config)?;
            let row = Row {
                index: k,
                label: m.label.clone(),
                seed: m.seed,
                params: m.params,
                wall,
                events,
                fields,
                conv,
            };
            write_member(dir, figure, &row)?;
            let n = done.fetch_add(1, Ordering::Relaxed) + 1;
            eprintln!(
                "grainbox figure: {n}/{total} {} done ({wall:.0} s wall, {:.0} s so far)",
                m.label,
                clock.elapsed().as_secs_f64()
            );
            Ok(())
        })
    })
}
