//! `grainbox merge DIR…`: the finished member directories under DIRs (member
//! directories themselves or folders holding them, from any machines) into `sweep.csv`
//! and `width_vs_v0sq.png`, naming the members of the spec that are missing. Members of
//! different specs (hash) or of different builds (version, commit) are refused.

use std::path::{Path, PathBuf};

use clap::Args;
use grainbox_core::SimParams;

use super::member_dir::{self, MEMBER_JSON, MemberInfo};
use super::{table, width_plot};
use crate::cli::CliError;

/// How deep below a DIR member directories are looked for (DIR/a/b/member).
const DEPTH: usize = 3;

/// Flags of `grainbox merge`.
#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Member directories, or directories that hold them (e.g. each machine's --out).
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Where to write sweep.csv and width_vs_v0sq.png (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Fail (exit 1) when members of the spec are missing, after writing what there is.
    #[arg(long)]
    pub require_all: bool,
}

/// One finished member found by [`load`].
#[derive(Clone, Debug)]
pub struct Found {
    /// Its member.json.
    pub info: MemberInfo,
    /// Its directory.
    pub dir: PathBuf,
    /// Its summary.json.
    pub summary: serde_json::Value,
    /// Its parameters (from member.json, through the parameter table).
    pub params: SimParams,
}

/// The members of one spec found under some directories.
#[derive(Clone, Debug)]
pub struct Merged {
    /// The spec's name.
    pub spec: String,
    /// The spec's hash.
    pub spec_hash: String,
    /// How many members the spec has.
    pub total: usize,
    /// The members found, one per index, in index order.
    pub members: Vec<Found>,
    /// The indices of the spec's members not found, ascending.
    pub missing: Vec<usize>,
    /// Member directories without `done` (a run killed or still going): left out.
    pub unfinished: Vec<PathBuf>,
    /// Members found more than once: (index, the directory left out).
    pub duplicates: Vec<(usize, PathBuf)>,
}

/// Collects the member directories under `dir` (itself included), finished or not.
fn walk(dir: &Path, depth: usize, out: &mut Vec<PathBuf>) -> Result<(), CliError> {
    if dir.join(MEMBER_JSON).is_file() {
        out.push(dir.to_path_buf());
        return Ok(());
    }
    if depth == 0 {
        return Ok(());
    }
    let entries = std::fs::read_dir(dir)
        .map_err(|e| CliError::BadInput(format!("cannot read directory {}: {e}", dir.display())))?;
    let mut children: Vec<PathBuf> = entries
        .flatten()
        .filter(|e| !e.file_name().to_string_lossy().starts_with('.'))
        .map(|e| e.path())
        .filter(|p| p.is_dir())
        .collect();
    children.sort();
    for c in children {
        walk(&c, depth - 1, out)?;
    }
    Ok(())
}

/// Reads the finished members under `dirs`. Refuses directories that hold no member,
/// members of more than one spec, and members written by different builds.
pub fn load(dirs: &[PathBuf]) -> Result<Merged, CliError> {
    let mut found_dirs = Vec::new();
    for d in dirs {
        let before = found_dirs.len();
        walk(d, DEPTH, &mut found_dirs)?;
        if found_dirs.len() == before {
            return Err(CliError::BadInput(format!(
                "{} holds no member directory (none with a {MEMBER_JSON})",
                d.display()
            )));
        }
    }
    let mut unfinished = Vec::new();
    let mut found: Vec<Found> = Vec::new();
    for dir in found_dirs {
        if !member_dir::is_done(&dir) {
            unfinished.push(dir);
            continue;
        }
        let info = member_dir::read_info(&dir)?;
        let path = dir.join("summary.json");
        let text = std::fs::read_to_string(&path)
            .map_err(|e| CliError::BadInput(format!("cannot read {}: {e}", path.display())))?;
        let summary = serde_json::from_str(&text)
            .map_err(|e| CliError::BadInput(format!("{}: not JSON: {e}", path.display())))?;
        let params = info.sim_params()?;
        found.push(Found {
            info,
            dir,
            summary,
            params,
        });
    }
    let Some(first) = found.first().cloned() else {
        return Err(CliError::BadInput(format!(
            "no finished member (with a `done` marker) under {}",
            list(dirs)
        )));
    };
    for f in &found {
        if f.info.spec_hash != first.info.spec_hash {
            return Err(CliError::BadInput(format!(
                "these directories hold members of different specs: {} (spec {}, hash {}) and \
                 {} (spec {}, hash {}); merge one spec at a time",
                first.dir.display(),
                first.info.spec,
                first.info.spec_hash,
                f.dir.display(),
                f.info.spec,
                f.info.spec_hash
            )));
        }
        if f.info.build() != first.info.build() {
            return Err(CliError::BadInput(format!(
                "these directories were written by different grainbox builds: {} ({}) and \
                 {} ({}); rerun the members of one build",
                first.dir.display(),
                first.info.build(),
                f.dir.display(),
                f.info.build()
            )));
        }
    }
    // One member per index: the first found (in the order of `dirs`).
    let mut members: Vec<Found> = Vec::new();
    let mut duplicates = Vec::new();
    for f in found {
        if members.iter().any(|m| m.info.index == f.info.index) {
            duplicates.push((f.info.index, f.dir));
        } else {
            members.push(f);
        }
    }
    members.sort_by_key(|m| m.info.index);
    let total = first.info.members;
    let missing = (0..total)
        .filter(|k| !members.iter().any(|m| m.info.index == *k))
        .collect();
    Ok(Merged {
        spec: first.info.spec.clone(),
        spec_hash: first.info.spec_hash.clone(),
        total,
        members,
        missing,
        unfinished,
        duplicates,
    })
}

fn list(dirs: &[PathBuf]) -> String {
    dirs.iter()
        .map(|d| d.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Writes `out/sweep.csv` and `out/width_vs_v0sq.png` from `merged`.
pub fn write(merged: &Merged, out: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(out)
        .map_err(|e| CliError::Io(format!("cannot create {}: {e}", out.display())))?;
    table::write_csv(&out.join("sweep.csv"), &merged.members)?;
    width_plot::plot_widths(&out.join("width_vs_v0sq.png"), &merged.members)
}

/// "3, 5, 7" (the first 20, then "… (N in all)").
pub fn indices(v: &[usize]) -> String {
    let mut s: Vec<String> = v.iter().take(20).map(|k| k.to_string()).collect();
    if v.len() > 20 {
        s.push(format!("… ({} in all)", v.len()));
    }
    s.join(", ")
}

/// Runs `grainbox merge`.
pub fn merge(args: &MergeArgs) -> Result<(), CliError> {
    let merged = load(&args.dirs)?;
    for dir in &merged.unfinished {
        eprintln!(
            "grainbox merge: {} is not finished (no `done`): left out",
            dir.display()
        );
    }
    for (k, dir) in &merged.duplicates {
        eprintln!(
            "grainbox merge: member {k} found again in {}: left out",
            dir.display()
        );
    }
    write(&merged, &args.out)?;
    eprintln!(
        "grainbox merge: spec {} (hash {}): {} of {} members into {}",
        merged.spec,
        merged.spec_hash,
        merged.members.len(),
        merged.total,
        args.out.display()
    );
    if !merged.missing.is_empty() {
        eprintln!(
            "grainbox merge: missing members: {}",
            indices(&merged.missing)
        );
        if args.require_all {
            return Err(CliError::Io(format!(
                "{} of {} members of spec {} are missing (--require-all)",
                merged.missing.len(),
                merged.total,
                merged.spec
            )));
        }
    }
    Ok(())
}
