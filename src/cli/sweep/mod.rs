//! `grainbox sweep`: the members of a sweep spec — a built-in one (`--scene v0-scan`,
//! `--scene width-series`) or a TOML file (`--spec F`) — in parallel, each into its own
//! directory `OUT/LABEL/` written atomically ([`member_dir`]), then `OUT/sweep.csv` and
//! `OUT/width_vs_v0sq.png` from those directories ([`merge`], as `grainbox merge` does).
//! `--plan` lists the members; `--member K` and `--chunk k/n` run a part (for batch
//! schedulers; `grainbox merge` joins the parts).
//!
//! Member k runs with seed `base seed + k`, so `grainbox run --spec F --member k` (or
//! `grainbox run --scene S --member k --seed N` for a built-in sweep) repeats member k
//! exactly.

pub mod builtin;
pub mod measure;
pub mod member_dir;
pub mod merge;
pub mod plan;
pub mod runner;
pub mod spec;
pub mod spec_file;
pub mod table;
pub mod width_plot;

use std::path::PathBuf;

use clap::Args;

pub use plan::{PartFlags, Selection};
pub use runner::run_spec;
pub use spec::{Member, Spec};

use super::CliError;
use super::args::{self, MemberFlags, Setting};

/// Flags of `grainbox sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Built-in sweep to run: v0-scan (Fig. 4) or width-series (Fig. 3) (default: v0-scan).
    #[arg(long, value_parser = builtin::parse, conflicts_with = "spec")]
    pub scene: Option<Spec>,
    /// Sweep spec file (TOML; docs/cli.md lists its keys, assets/sweeps/ has examples).
    #[arg(long, value_name = "FILE")]
    pub spec: Option<PathBuf>,
    /// Override a parameter of every member, `key=value` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = args::setting)]
    pub sets: Vec<Setting>,
    /// Each member's seed, warm-up, time and fields, and the worker threads.
    #[command(flatten)]
    pub run: MemberFlags,
    /// --plan, --member, --chunk.
    #[command(flatten)]
    pub part: PartFlags,
    /// Output directory (created if missing).
    #[arg(long, required_unless_present = "plan")]
    pub out: Option<PathBuf>,
}

impl SweepArgs {
    /// The spec these flags ask for: the built-in one or the file, with the overrides
    /// applied, checked.
    pub fn spec(&self) -> Result<Spec, CliError> {
        let mut spec = match (&self.spec, &self.scene) {
            (Some(path), _) => spec_file::read(path)?,
            (None, Some(s)) => s.clone(),
            (None, None) => builtin::find("v0-scan")
                .ok_or_else(|| CliError::Io("no built-in v0-scan sweep".into()))?,
        };
        for (label, p) in &mut spec.sets {
            for s in &self.sets {
                p.apply(*s)
                    .map_err(|e| CliError::BadInput(format!("--set {s} ({label}): {e}")))?;
            }
        }
        let run = &self.run;
        spec.base_seed = run.seed.unwrap_or(spec.base_seed);
        spec.time = run.time.unwrap_or(spec.time);
        spec.warmup = run.warmup.unwrap_or(spec.warmup);
        spec.fields = run.fields.config_or(spec.fields);
        spec.check()?;
        Ok(spec)
    }
}

/// Runs `grainbox sweep`.
pub fn sweep(args: &SweepArgs) -> Result<(), CliError> {
    let spec = args.spec()?;
    let select = args.part.selection(&spec)?;
    if args.part.show_plan(&spec, args.out.as_deref())? {
        return Ok(());
    }
    let Some(out) = &args.out else {
        return Err(CliError::BadInput("--out DIR is required".into()));
    };
    let dirs = run_spec("grainbox sweep", &spec, out, select, args.run.jobs)?;
    if select != Selection::All {
        eprintln!(
            "grainbox sweep: {} of {} members of {} done in {}; `grainbox merge` joins the parts",
            dirs.len(),
            spec.len(),
            spec.name,
            out.display()
        );
        return Ok(());
    }
    let merged = merge::load(&dirs)?;
    merge::write(&merged, out)?;
    eprintln!(
        "grainbox sweep: {} members; wrote {}",
        merged.members.len(),
        out.display()
    );
    Ok(())
}
