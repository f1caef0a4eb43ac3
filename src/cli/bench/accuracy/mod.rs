//! `grainbox bench accuracy`: what accuracy costs. For every accuracy knob, the error of
//! the maps split into bias (what the setting gets wrong however long one averages) and
//! noise (what more averaging removes), the wall time the maps took, and from those the
//! price of a target error.
//!
//! # Runs
//! Every setting runs with `--seeds` independent seeds (`--seed`, `--seed` + 1, …), in
//! parallel on every core. A run starts from the scene (default `experiment`, plus
//! `--set`s), is warmed up until the gas has relaxed (the relaxation criterion of the
//! app and `grainbox run`, [`grainbox_measure::relaxation`]) and then averages for the
//! setting's time. One knob is varied at a time from the default setting: [`AVERAGING`]
//! s of averaging, fields every 10 ms on 10 mm cells, the scene's collapse guards. The
//! field knobs (sampling interval, cell size, the app's presets, the averaging time) do
//! not change a trajectory: their samplers all run on the same default runs. The physics
//! knobs (`tc`, `v_el`, the step of the paper's time-stepped friction) have runs of
//! their own.
//!
//! # References
//! The exact model (no collapse guards, tc = v_el = 0) with `--references` other seeds
//! (`--seed` + 1000, …), [`REFERENCE`] s of averaging each: fields every 2 ms on 2.5 mm
//! cells, and every 5 ms on each cell size a row uses. Friction's step has its own
//! reference: [`FRICTION`] 1/s, exact ([`FRICTION_REFERENCE_DT`] = 0).
//!
//! # Error, bias, noise
//! [`grainbox_measure::bias`]: the relative L2 norms of the ν, T and u maps and their
//! RMS, split into bias² and noise² with jackknife errors over the seeds. Two readings:
//! *on the row's own cells* (against the reference on the same grid: the bias of the
//! cell averages the setting reports) and *against the exact fields* (against the
//! 2.5 mm reference: the detail a coarser grid cannot show counts too).
//!
//! # Wall time
//! A separate timing run of each setting (one seed, [`TIMING`] s) gives its cost per
//! simulated second as the CPU time of its thread (the wall time on an idle core; the
//! machine may be shared), or the wall time where the system does not say.
//!
//! `--scale F` multiplies every averaging time; `--quick` multiplies them by another 0.2.

mod report;
mod runs;
#[cfg(test)]
mod today;

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use rayon::prelude::*;

use super::CliError;
use crate::cli::args::{self, Setting, apply};
use grainbox_core::{BaseModel, ParamKey, ParamValue, Scene, SimParams};
use grainbox_measure::fields::FieldConfig;
use runs::{Done, Job};

/// Averaging time of every row but the `averaging_time_s` ones, simulated s (× `--scale`).
pub const AVERAGING: f64 = 40.0;
/// The `averaging_time_s` rows, simulated s (× `--scale`).
pub const AVERAGING_TIMES: [f64; 5] = [5.0, 10.0, 20.0, 40.0, 80.0];
/// Averaging time of each reference run, simulated s (× `--scale`).
pub const REFERENCE: f64 = 160.0;
/// Averaging time of the friction rows and of their reference runs, simulated s
/// (× `--scale`).
pub const FRICTION_TIME: f64 = 30.0;
/// Averaging time of each friction reference run, simulated s (× `--scale`): twice the
/// rows', so that the references' mean has 1/√2 of the rows' noise.
pub const FRICTION_REFERENCE_TIME: f64 = 60.0;
/// Friction rate of the `friction_dt_s` rows, 1/s.
pub const FRICTION: f64 = 1.0;
/// Friction's step in its reference, s: 0, exact friction (the rows measure the
/// time-stepped friction of the paper's MD against it).
pub const FRICTION_REFERENCE_DT: f64 = 0.0;
/// Averaging time of each timing run, simulated s (× `--scale`).
pub const TIMING: f64 = 10.0;
/// Added to `--seed` for the reference runs.
pub const REFERENCE_SEEDS: u64 = 1000;
/// Added to `--seed` for the model comparison's runs.
pub const MODEL_SEEDS: u64 = 2000;
/// Cell and sampling interval of the finest reference maps, mm and s.
pub const FINE: (f64, f64) = (2.5, 0.002);
/// Sampling interval of the reference maps on the rows' grids, s.
pub const REFERENCE_DT: f64 = 0.005;

/// Flags of `grainbox bench accuracy`.
#[derive(Args, Debug)]
pub struct AccuracyArgs {
    /// Output directory for accuracy.csv, accuracy.png, accuracy.md (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Scene to measure (see `grainbox scenes`).
    #[arg(long, default_value = "experiment", value_parser = args::scene)]
    pub scene: Scene,
    /// Override a scene parameter, `key=value` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = args::setting)]
    pub sets: Vec<Setting>,
    /// A rougher table in about a fifth of the time: every averaging time × 0.2.
    #[arg(long)]
    pub quick: bool,
    /// Multiplies every averaging time (rows, references, timing runs): 4 for a slower,
    /// sharper table.
    #[arg(long, default_value_t = 1.0, value_parser = args::positive)]
    pub scale: f64,
    /// First seed of the runs (the references start at seed + 1000).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Independent runs (seeds) per setting, at least 3.
    #[arg(long, default_value_t = 6, value_parser = at_least_three)]
    pub seeds: usize,
    /// Independent reference runs, at least 3.
    #[arg(long, default_value_t = 6, value_parser = at_least_three)]
    pub references: usize,
    /// Also write the app's price table (the presets' prices and the price of each
    /// target) to this Rust file: src/app/accuracy/prices_table.rs updates the app.
    #[arg(long, value_name = "FILE")]
    pub prices: Option<PathBuf>,
}

/// A whole number ≥ 3 (the jackknife over seeds needs three).
fn at_least_three(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(v) if v >= 3 => Ok(v),
        _ => Err("must be a whole number ≥ 3".to_owned()),
    }
}

/// What a row is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    /// One accuracy knob varied from the default setting.
    Knob,
    /// An accuracy preset of the app (its cells and sampling interval).
    Preset,
    /// Another model, not an accuracy knob: compared with the default model's runs.
    Model,
}

/// Which runs a row's maps come from.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Source {
    /// The default runs' sampler `sampler`, after `time` s of averaging.
    Fan { sampler: usize, time: f64 },
    /// Runs of its own: physics set `set`.
    Own { set: usize },
}

/// What a row is judged against.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Against {
    /// The exact model's reference runs.
    Exact,
    /// The friction reference runs.
    Friction,
    /// The default model's runs (a model comparison).
    Default,
}

impl Against {
    /// Its name in accuracy.csv.
    pub fn name(self) -> &'static str {
        match self {
            Against::Exact => "exact",
            Against::Friction => "friction",
            Against::Default => "default",
        }
    }
}

/// One row of the table: a setting.
#[derive(Clone, Debug)]
pub struct Row {
    /// The knob (`grid_mm`), `preset` or `model`.
    pub knob: &'static str,
    /// Its value as printed.
    pub value: String,
    /// Its value as a number (NaN for a name).
    pub number: f64,
    /// Knob, preset or model.
    pub group: Group,
    /// Whether this is the default setting.
    pub default: bool,
    /// The physics.
    pub params: SimParams,
    /// The maps.
    pub field: FieldConfig,
    /// Averaging time, simulated s.
    pub time: f64,
    /// What it is judged against.
    pub against: Against,
    source: Source,
}

/// Physics that runs with its own seeds: params, averaging time, one sampler.
#[derive(Clone, Copy, Debug, PartialEq)]
struct PhysicsSet {
    params: SimParams,
    time: f64,
    field: FieldConfig,
    /// Added to `--seed` for its first run: references and model comparisons use seeds
    /// of their own, independent of the runs they are compared with.
    seeds_from: u64,
}

/// Everything to run.
struct Plan {
    rows: Vec<Row>,
    /// The default runs' samplers.
    fan: Vec<FieldConfig>,
    /// Averaging times at which the default runs keep their maps.
    fan_times: Vec<f64>,
    /// The runs of their own (the first is the friction reference).
    sets: Vec<PhysicsSet>,
    /// The exact reference's samplers (the first is the finest).
    reference: Vec<FieldConfig>,
}

/// `p` with `key` set to `value`.
fn set(
    mut p: SimParams,
    key: ParamKey,
    value: impl Into<ParamValue>,
) -> Result<SimParams, CliError> {
    let s = Setting::new(key, value);
    p.apply(s)
        .map_err(|e| CliError::BadInput(format!("{s}: {e}")))?;
    Ok(p)
}

fn field(cell: f64, dt: f64) -> FieldConfig {
    FieldConfig {
        cell,
        dt,
        ..FieldConfig::default()
    }
}

/// The rows and runs for `scene` at `scale`.
fn plan(scene: SimParams, scale: f64) -> Result<Plan, CliError> {
    let default_field = FieldConfig::default();
    let t = AVERAGING * scale;
    let mut fan = vec![default_field];
    let mut rows = Vec::new();
    let mut sets: Vec<PhysicsSet> = Vec::new();
    let friction = set(scene, ParamKey::Friction, FRICTION)?;
    // The friction reference first.
    let friction_time = FRICTION_TIME * scale;
    sets.push(PhysicsSet {
        params: set(set(friction, ParamKey::Tc, 0.0)?, ParamKey::VEl, 0.0)
            .and_then(|p| set(p, ParamKey::FrictionDt, FRICTION_REFERENCE_DT))?,
        time: FRICTION_REFERENCE_TIME * scale,
        field: default_field,
        seeds_from: REFERENCE_SEEDS,
    });
    let mut row = |knob: &'static str,
                   value: String,
                   number: f64,
                   group: Group,
                   params: SimParams,
                   field: FieldConfig,
                   time: f64,
                   against: Against,
                   fan: &mut Vec<FieldConfig>,
                   sets: &mut Vec<PhysicsSet>| {
        let source = if params == scene {
            let sampler = match fan.iter().position(|f| *f == field) {
                Some(k) => k,
                None => {
                    fan.push(field);
                    fan.len() - 1
                }
            };
            Source::Fan { sampler, time }
        } else {
            let s = PhysicsSet {
                params,
                time,
                field,
                seeds_from: if group == Model { MODEL_SEEDS } else { 0 },
            };
            let set = match sets.iter().position(|x| *x == s) {
                Some(k) => k,
                None => {
                    sets.push(s);
                    sets.len() - 1
                }
            };
            Source::Own { set }
        };
        let default = params == scene && field == default_field && (time - t).abs() < 1e-9;
        rows.push(Row {
            knob,
            value,
            number,
            group,
            default,
            params,
            field,
            time,
            against,
            source,
        });
    };
    use Against::{Default, Exact, Friction};
    use Group::{Knob, Model, Preset};
    let (f, s) = (&mut fan, &mut sets);
    for a in AVERAGING_TIMES {
        let time = a * scale;
        row(
            "averaging_time_s",
            fmt(time),
            time,
            Knob,
            scene,
            default_field,
            time,
            Exact,
            f,
            s,
        );
    }
    for dt in [0.003, 0.01, 0.03, 0.1] {
        let c = field(default_field.cell, dt);
        row("sample_dt_s", fmt(dt), dt, Knob, scene, c, t, Exact, f, s);
    }
    for cell in [5.0, 10.0, 20.0, 40.0] {
        let c = field(cell, default_field.dt);
        row("grid_mm", fmt(cell), cell, Knob, scene, c, t, Exact, f, s);
    }
    let tc = scene.tc;
    for v in [tc, 1e-4, 1e-3] {
        let p = set(scene, ParamKey::Tc, v)?;
        row("tc_s", fmt(v), v, Knob, p, default_field, t, Exact, f, s);
    }
    let v_el = scene.v_el;
    for v in [v_el, 10.0, 50.0] {
        let p = set(scene, ParamKey::VEl, v)?;
        row(
            "v_el_mm_s",
            fmt(v),
            v,
            Knob,
            p,
            default_field,
            t,
            Exact,
            f,
            s,
        );
    }
    for dt in [0.1, 0.03, 0.01] {
        let p = set(friction, ParamKey::FrictionDt, dt)?;
        let time = friction_time;
        row(
            "friction_dt_s",
            fmt(dt),
            dt,
            Knob,
            p,
            default_field,
            time,
            Friction,
            f,
            s,
        );
    }
    for p in crate::app::accuracy::Preset::ALL {
        let k = p.knobs();
        let c = field(k.cell, k.dt);
        row(
            "preset",
            p.name().into(),
            f64::NAN,
            Preset,
            scene,
            c,
            t,
            Exact,
            f,
            s,
        );
    }
    let piston = set(scene, ParamKey::Base, BaseModel::Piston)?;
    row(
        "model",
        "base=piston".into(),
        f64::NAN,
        Model,
        piston,
        default_field,
        t,
        Default,
        f,
        s,
    );
    // The exact reference: the finest maps, then every grid a row uses.
    let mut reference = vec![field(FINE.0, FINE.1)];
    for r in &rows {
        if r.against == Exact && !reference[1..].iter().any(|c| c.cell == r.field.cell) {
            reference.push(field(r.field.cell, REFERENCE_DT));
        }
    }
    let mut fan_times: Vec<f64> = rows
        .iter()
        .filter_map(|r| match r.source {
            Source::Fan { time, .. } => Some(time),
            Source::Own { .. } => None,
        })
        .collect();
    fan_times.sort_by(f64::total_cmp);
    fan_times.dedup();
    Ok(Plan {
        rows,
        fan,
        fan_times,
        sets,
        reference,
    })
}

/// Which runs a job is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// The exact reference.
    Reference,
    /// The default runs with the field knobs' samplers.
    Fan,
    /// Runs of physics set `k` ([`Plan::sets`]).
    Set(usize),
    /// A timing run.
    Timing(Timed),
}

/// What a timing run times.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Timed {
    /// Row `k`'s setting.
    Row(usize),
    /// The bare event loop of the scene.
    Bare,
    /// The exact reference with all its samplers.
    Reference,
    /// The friction reference.
    FrictionReference,
}

/// Runs `grainbox bench accuracy`.
pub fn bench_accuracy(args: &AccuracyArgs) -> Result<(), CliError> {
    let scale = if args.quick {
        0.2 * args.scale
    } else {
        args.scale
    };
    let scene = apply(args.scene.params, &args.sets)?;
    let exact = set(set(scene, ParamKey::Tc, 0.0)?, ParamKey::VEl, 0.0)?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::Io(format!("cannot create {}: {e}", args.out.display())))?;
    let clock = Instant::now();
    let plan = plan(scene, scale)?;
    let (k, j) = (args.seeds as u64, args.references as u64);
    let mut jobs: Vec<(Kind, Job)> = Vec::new();
    let job = |params, seed, time, fields: Vec<FieldConfig>, snapshots, timing| Job {
        params,
        seed,
        time,
        fields,
        snapshots,
        timing,
    };
    for i in 0..j {
        let seed = args.seed.wrapping_add(REFERENCE_SEEDS + i);
        let refs = plan.reference.clone();
        jobs.push((
            Kind::Reference,
            job(exact, seed, REFERENCE * scale, refs, vec![], false),
        ));
    }
    let last = plan.fan_times.last().copied().unwrap_or(AVERAGING * scale);
    let mut snapshots = plan.fan_times.clone();
    snapshots.pop();
    for i in 0..k {
        let seed = args.seed.wrapping_add(i);
        let fan = plan.fan.clone();
        jobs.push((
            Kind::Fan,
            job(scene, seed, last, fan, snapshots.clone(), false),
        ));
    }
    for (n, s) in plan.sets.iter().enumerate() {
        let count = if n == 0 { j } else { k };
        for i in 0..count {
            let seed = args.seed.wrapping_add(s.seeds_from + i);
            jobs.push((
                Kind::Set(n),
                job(s.params, seed, s.time, vec![s.field], vec![], false),
            ));
        }
    }
    let timing = TIMING * scale;
    let mut timed: Vec<(SimParams, FieldConfig)> = Vec::new();
    for (n, r) in plan.rows.iter().enumerate() {
        if !timed.contains(&(r.params, r.field)) {
            timed.push((r.params, r.field));
            let tj = job(r.params, args.seed, timing, vec![r.field], vec![], true);
            jobs.push((Kind::Timing(Timed::Row(n)), tj));
        }
    }
    let fr = plan.sets[0];
    for (what, tj) in [
        (
            Timed::FrictionReference,
            job(fr.params, args.seed, timing, vec![fr.field], vec![], true),
        ),
        (
            Timed::Bare,
            job(scene, args.seed, timing, vec![], vec![], true),
        ),
        (
            Timed::Reference,
            job(
                exact,
                args.seed,
                timing,
                plan.reference.clone(),
                vec![],
                true,
            ),
        ),
    ] {
        jobs.push((Kind::Timing(what), tj));
    }
    // The longest first, so that the cores finish together.
    jobs.sort_by(|a, b| {
        let cost = |j: &Job| j.time * (1.0 + j.fields.len() as f64) / speed(&j.params);
        cost(&b.1).total_cmp(&cost(&a.1))
    });
    let total = jobs.len();
    let counter = std::sync::atomic::AtomicUsize::new(0);
    // The averaging time to do (the warm-ups until relaxed are not known ahead).
    let progress = crate::cli::progress::Progress::sim_time(
        "grainbox bench accuracy",
        jobs.iter().map(|(_, j)| j.time).sum(),
        total,
    );
    let done: Vec<Result<(Kind, Done), CliError>> = jobs
        .into_par_iter()
        .map(|(kind, job)| {
            let d = runs::run(&job, &progress)?;
            let n = counter.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress.member_done(&format!(
                "grainbox: [{:>4.0} s] {n}/{total} {kind:?} seed {}: relaxed at {:.1} s{}, \
                 {:.0} s averaged in {:.1} s",
                clock.elapsed().as_secs_f64(),
                job.seed,
                d.settled,
                if d.gave_up { " (gave up)" } else { "" },
                job.time,
                d.cost
            ));
            Ok((kind, d))
        })
        .collect();
    progress.finish();
    let mut results = Vec::with_capacity(done.len());
    for d in done {
        results.push(d?);
    }
    let measured = report::Measured::collect(&plan, results);
    report::write(args, scale, &plan, &measured, clock.elapsed().as_secs_f64())
}

/// A rough relative speed of `p`'s event loop (for ordering the jobs only).
fn speed(p: &SimParams) -> f64 {
    if p.friction > 0.0 && p.friction_dt > 0.0 {
        (p.friction_dt / 0.1).min(1.0)
    } else {
        1.0
    }
}

/// A number as short text (accuracy.csv's values).
pub fn fmt(v: f64) -> String {
    crate::app::accuracy::prices::short(v)
}
