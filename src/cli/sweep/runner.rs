//! [`run_spec`]: the selected members of a spec, in parallel (rayon), each into its own
//! directory; finished ones are skipped, broken ones redone.

use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;

use super::measure::{measure, write};
use super::member_dir::{self, MemberInfo, State};
use super::plan::Selection;
use super::spec::{Member, Spec};
use crate::app::maps::format_value;
use crate::cli::CliError;
use crate::cli::progress::Progress;

/// Runs the members of `spec` that `select` picks, `jobs` at a time (default: one per
/// core), each into `out/LABEL/` ([`member_dir`]), with a progress report on stderr whose
/// lines start with `what` (e.g. `grainbox sweep`).
/// Members already done there (of this spec) are skipped; broken ones (no `done`, a stale
/// temporary directory) are redone. Everything is checked first: a bad spec or selection,
/// or a directory of another spec under a member's name, is refused before any run.
/// Returns the selected members' directories, in index order.
pub fn run_spec(
    what: &str,
    spec: &Spec,
    out: &Path,
    select: Selection,
    jobs: Option<usize>,
) -> Result<Vec<PathBuf>, CliError> {
    spec.check()?;
    let chosen = select.pick(spec)?;
    let hash = spec.hash();
    let mut todo: Vec<Member> = Vec::new();
    let mut dirs: Vec<(usize, PathBuf)> = Vec::new();
    for m in chosen {
        match member_dir::state(out, &m.label, &hash) {
            State::Done(_) => dirs.push((m.index, out.join(&m.label))),
            State::Foreign(info) => {
                let whose = if info.spec == spec.name {
                    format!("spec {} with other settings", info.spec)
                } else {
                    format!("spec {}", info.spec)
                };
                return Err(CliError::BadInput(format!(
                    "{} holds member {} of {whose} (hash {}), not of this spec {} (hash \
                     {hash}): use another --out, or remove it",
                    out.join(&m.label).display(),
                    info.index,
                    info.spec_hash,
                    spec.name,
                )));
            }
            State::Broken | State::Absent => todo.push(m),
        }
    }
    std::fs::create_dir_all(out)
        .map_err(|e| CliError::Io(format!("cannot create {}: {e}", out.display())))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .map_err(|e| CliError::Io(format!("cannot start worker threads: {e}")))?;
    let skipped = dirs.len();
    let progress = Progress::sim_time(
        what,
        todo.len() as f64 * (spec.warmup + spec.time),
        todo.len(),
    );
    if skipped > 0 {
        progress.println(&format!(
            "{what}: {skipped} of {} members already done in {}, skipped",
            skipped + todo.len(),
            out.display()
        ));
    }
    let clock = Instant::now();
    let ran = todo.len();
    let results: Vec<Result<(usize, PathBuf), CliError>> = pool.install(|| {
        todo.into_par_iter()
            .map(|m| {
                member_dir::clear_leftovers(out, &m.label)?;
                let r = measure(spec, &m, &progress)?;
                let info = MemberInfo::new(spec, &m);
                let dir = member_dir::write_atomically(out, &info, |tmp| write(tmp, spec, &m, &r))?;
                progress.member_done(&format!(
                    "{what}: {} done in {:.0} s wall (cells {}, width {} mm, intensity {} mm/s)",
                    m.label,
                    r.wall,
                    r.conv.cells,
                    format_value(r.conv.cell_width),
                    format_value(r.conv.intensity)
                ));
                Ok((m.index, dir))
            })
            .collect()
    });
    progress.finish();
    for r in results {
        dirs.push(r?);
    }
    dirs.sort_by_key(|d| d.0);
    if ran > 0 {
        eprintln!(
            "{what}: {ran} members run in {:.0} s wall into {}",
            clock.elapsed().as_secs_f64(),
            out.display()
        );
    }
    Ok(dirs.into_iter().map(|d| d.1).collect())
}
