//! `grainbox figure fig2|fig3|fig4`: one command per figure of the paper. It runs the
//! members the figure needs (in parallel, seeded, through the sweep runner: a member
//! already done in `--out` is not run again, a broken one is redone), draws the figure in
//! the paper's layout, writes a CSV of every number drawn and `claims.csv` (one row per
//! claim of the paper: what grainbox measured for it, with its error, and whether the
//! claim holds at that error), and `figure.json` (the run's settings, cost, build and the
//! panels' places in the picture).

mod as_spec;
mod claims;
mod estimate;
mod fig2;
mod fig3;
mod fig4;
mod layout;
mod members;

use std::cell::RefCell;
use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, ValueEnum};
use serde_json::json;

use super::CliError;
use super::args::{self, MemberFlags, Setting, apply};
use super::sweep::{PartFlags, Selection, run_spec};
use grainbox_core::{ParamKey, SimParams};
use grainbox_measure::fields::FieldConfig;
use members::Plan;

/// What a figure runs without `--seeds`, `--seed`, `--warmup` and `--time` (the end of
/// `grainbox figure --help`).
const FIGURE_DEFAULTS: &str = "A figure's own defaults: --seed 1; --warmup 30 s quick, 50 s \
full; --time 100 s quick, 400 s full (fig4 full: 300 s); --seeds 2 quick, 4 full (fig4: 1 \
quick, 3 full).";

/// Which figure of the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Which {
    /// The experiment's fields, straight and inclined walls.
    Fig2,
    /// Boxes of different width with the same layers at rest.
    Fig3,
    /// Roll width against v0² for several g_eff.
    Fig4,
}

impl Which {
    /// Its name (`fig2` …).
    pub fn name(self) -> &'static str {
        match self {
            Self::Fig2 => "fig2",
            Self::Fig3 => "fig3",
            Self::Fig4 => "fig4",
        }
    }
}

/// Flags of `grainbox figure`.
#[derive(Args, Debug)]
#[command(after_help = FIGURE_DEFAULTS)]
pub struct FigureArgs {
    /// The figure.
    #[arg(value_enum)]
    pub figure: Which,
    /// A rough figure in a few minutes on 2 cores (fewer seeds, shorter runs, fewer
    /// points); without it, the full figure of docs/paper.md.
    #[arg(long)]
    pub quick: bool,
    /// Override a parameter of every member, `key=value` (repeatable); the keys a figure
    /// varies itself are refused.
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = args::setting)]
    pub sets: Vec<Setting>,
    /// fig3: the box widths, mm, comma-separated [default: 180,360,720,1440].
    #[arg(long, value_delimiter = ',', value_parser = args::positive)]
    pub lx: Option<Vec<f64>>,
    /// fig3: layers at rest N·σ/Lx [default: 2.78, i.e. 1000 disks in 360 mm].
    #[arg(long, value_parser = args::positive)]
    pub layers: Option<f64>,
    /// fig4: the g_eff values, mm/s², comma-separated.
    #[arg(long, value_delimiter = ',', value_parser = args::positive)]
    pub g: Option<Vec<f64>>,
    /// fig4: the v0² values, mm²/s², comma-separated.
    #[arg(long, value_delimiter = ',', value_parser = args::positive)]
    pub v0sq: Option<Vec<f64>>,
    /// Seeded runs per point [default: 2 quick, 4 full; fig4: 1 quick, 3 full].
    #[arg(long, value_parser = args::at_least_one)]
    pub seeds: Option<usize>,
    /// Each member's seed, warm-up, time and fields, and the worker threads. A figure's
    /// own: seed 1; warm-up 30 s quick, 50 s full; time 100 s quick, 400 s full (fig4
    /// full: 300 s); default fields.
    #[command(flatten)]
    pub run: MemberFlags,
    /// --plan lists the figure's members, --member and --chunk run a part of them (for
    /// batch schedulers); the figure is drawn when all are done.
    #[command(flatten)]
    pub part: PartFlags,
    /// Output directory (created if missing); the members go to `DIR/members/`.
    #[arg(long, required_unless_present = "plan")]
    pub out: Option<PathBuf>,
}

impl FigureArgs {
    /// `params` with the `--set`s applied.
    fn base(&self, params: SimParams) -> Result<SimParams, CliError> {
        apply(params, &self.sets)
    }

    /// `params` checked as a whole.
    fn resolve(&self, params: SimParams) -> Result<SimParams, CliError> {
        params
            .validate()
            .map_err(|e| CliError::BadInput(e.to_string()))?;
        Ok(params)
    }
}

/// Refuses a `--set` of any of `keys` (the figure varies them itself), saying `why`.
fn reject(args: &FigureArgs, keys: &[ParamKey], why: &str) -> Result<(), CliError> {
    match args.sets.iter().find(|s| keys.contains(&s.key)) {
        Some(s) => Err(CliError::BadInput(format!("--set {s}: {why}"))),
        None => Ok(()),
    }
}

/// Where a figure goes, and the panels placed so far (for figure.json).
pub struct Output {
    /// The output directory.
    pub dir: PathBuf,
    placed: RefCell<Vec<serde_json::Value>>,
}

impl Output {
    /// Notes where the panels of picture `name` went.
    fn placed(&self, name: &str, panels: Vec<layout::Placed>) -> Result<(), CliError> {
        self.placed
            .borrow_mut()
            .push(json!({ "picture": name, "panels": panels }));
        Ok(())
    }
}

/// Runs `grainbox figure`.
pub fn figure(args: &FigureArgs) -> Result<(), CliError> {
    let which = args.figure;
    let quick = args.quick;
    let (seeds, warmup, time) = match which {
        Which::Fig4 => (
            if quick { 1 } else { 3 },
            if quick { 30.0 } else { 50.0 },
            if quick { 100.0 } else { 300.0 },
        ),
        _ => (
            if quick { 2 } else { 4 },
            if quick { 30.0 } else { 50.0 },
            if quick { 100.0 } else { 400.0 },
        ),
    };
    let (seeds, warmup, time) = (
        args.seeds.unwrap_or(seeds),
        args.run.warmup.unwrap_or(warmup),
        args.run.time.unwrap_or(time),
    );
    let (points, per_line) = match which {
        Which::Fig2 => (fig2::points(args)?, 0),
        Which::Fig3 => (fig3::points(args)?, 0),
        Which::Fig4 => fig4::points(args)?,
    };
    let plan = Plan::new(&points, seeds, args.run.seed.unwrap_or(1), warmup, time);
    let spec = as_spec::spec(
        which.name(),
        &plan,
        args.run.fields.config_or(FieldConfig::default()),
    );
    let select = args.part.selection(&spec)?;
    let members_in = args.out.as_ref().map(|d| d.join("members"));
    if args.part.show_plan(&spec, members_in.as_deref())? {
        return Ok(());
    }
    let (Some(dir), Some(members)) = (&args.out, members_in) else {
        return Err(CliError::BadInput("--out DIR is required".into()));
    };
    let out = Output {
        dir: dir.clone(),
        placed: RefCell::new(Vec::new()),
    };
    let clock = Instant::now();
    eprintln!(
        "grainbox figure {}: {} points × {seeds} seeds = {} runs of {warmup} + {time} simulated s",
        which.name(),
        points.len(),
        plan.members.len()
    );
    let what = format!("grainbox figure {}", which.name());
    let ran = run_spec(&what, &spec, &members, select, args.run.jobs)?;
    if select != Selection::All {
        eprintln!(
            "{what}: {} of {} members done in {}; the same command without --member or \
             --chunk draws the figure when all are there",
            ran.len(),
            spec.len(),
            members.display()
        );
        return Ok(());
    }
    let outcomes = members::load(&members, &plan)?;
    let claims = match which {
        Which::Fig2 => fig2::finish(&out, &outcomes)?,
        Which::Fig3 => fig3::finish(&out, &outcomes, points.len())?,
        Which::Fig4 => fig4::finish(&out, &outcomes, points.len(), per_line)?,
    };
    claims::write(&out.dir.join("claims.csv"), &claims)?;
    let cost: (f64, u64) = outcomes.iter().fold((0.0, 0), |(w, e), o| {
        (
            w + o.summary["wall_time_s"].as_f64().unwrap_or(0.0),
            e + o.summary["events"].as_u64().unwrap_or(0),
        )
    });
    let summary = json!({
        "figure": which.name(),
        "quick": quick,
        "points": points.len(),
        "seeds": seeds,
        "warmup_s": warmup,
        "time_s": time,
        "members": plan.members.len(),
        "wall_s": clock.elapsed().as_secs_f64(),
        "member_wall_s": cost.0,
        "events": cost.1,
        "pictures": *out.placed.borrow(),
        "version": crate::cli::sweep::member_dir::VERSION,
        "commit": crate::cli::sweep::member_dir::COMMIT,
    });
    let text = serde_json::to_string_pretty(&summary).map_err(|e| CliError::Io(e.to_string()))?;
    std::fs::write(out.dir.join("figure.json"), text + "\n")?;
    for c in &claims {
        println!(
            "{:<9} {}: {} ± {} — {}",
            c.verdict.as_str(),
            c.claim,
            crate::app::maps::format_value(c.measured.value),
            crate::app::maps::format_value(c.measured.se),
            c.basis
        );
    }
    eprintln!(
        "grainbox figure {}: done in {:.0} s wall; wrote {}",
        which.name(),
        clock.elapsed().as_secs_f64(),
        out.dir.display()
    );
    Ok(())
}
