//! `grainbox run`: one headless simulation, written to `DIR/summary.json`,
//! `DIR/series.csv`, `DIR/fields.json` and the maps `DIR/{density,temperature,velocity}.png`.

use std::io::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use serde_json::json;

use super::CliError;
use super::args::{self, FieldFlags, Setting, apply};
use super::fields_out::{convection_json, fields_json};
use super::maps_png::write_pngs;
use super::progress::{Progress, run_events_sliced, run_sliced};
use super::samplers::RunSampler;
use super::sweep::{builtin, spec_file};
use super::windows::WindowSampler;
use grainbox_core::effects::LocalKind;
use grainbox_core::{NoSampler, Scene, SimParams, Simulation};
use grainbox_measure::Pair;
use grainbox_measure::analysis::convection;
use grainbox_measure::fields::{FieldConfig, FieldSampler};

/// Flags of `grainbox run`.
#[derive(Args, Debug)]
#[command(group(clap::ArgGroup::new("length").args(["time", "events"])))]
pub struct RunArgs {
    /// Built-in scene to start from (see `grainbox scenes`).
    #[arg(long, default_value = "experiment", value_parser = args::scene)]
    pub scene: Scene,
    /// Run member --member of this sweep spec file exactly as `grainbox sweep --spec`
    /// does: its parameters, seed, warm-up, averaging time and fields (flags given
    /// override them).
    #[arg(
        long,
        value_name = "FILE",
        requires = "member",
        conflicts_with = "scene"
    )]
    pub spec: Option<PathBuf>,
    /// Override a parameter, `key=value` (repeatable), e.g. `--set alpha_w=0.5`.
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = args::setting)]
    pub sets: Vec<Setting>,
    /// Run one member of a sweep (its label or 0-based index): of --spec, or of the
    /// built-in sweep --scene; the member's seed is the base seed (--seed) + index, as in
    /// `grainbox sweep`.
    #[arg(long, value_name = "LABEL_OR_INDEX")]
    pub member: Option<String>,
    /// Seed of the run's random stream (with --member: the sweep's base seed; default 1,
    /// or the spec's).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Simulated time to measure for, s (after the warm-up; with --spec, default the
    /// spec's).
    #[arg(long, value_parser = args::positive, required_unless_present_any = ["events", "spec"])]
    pub time: Option<f64>,
    /// Number of events to measure for (after the warm-up).
    #[arg(long)]
    pub events: Option<u64>,
    /// Simulated warm-up time before measuring, s (default 0; with --spec, the spec's).
    #[arg(long, value_parser = args::non_negative)]
    pub warmup: Option<f64>,
    /// Interval of the rows of series.csv, simulated s.
    #[arg(long, default_value_t = 0.1, value_parser = args::positive)]
    pub series_dt: f64,
    /// Interval of the density-profile samples, simulated s.
    #[arg(long, default_value_t = 0.02, value_parser = args::positive)]
    pub sample_dt: f64,
    /// The fields' cells and sampling interval.
    #[command(flatten)]
    pub fields: FieldFlags,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Also analyse each successive window of this many simulated s on its own, into
    /// windows.csv (rolls, symmetry, wall flows, which way a single roll turns): for long
    /// runs whose flow changes.
    #[arg(long, value_parser = args::positive)]
    pub window: Option<f64>,
}

/// What a run runs: parameters, seed, member label, warm-up, length and fields.
struct Plan {
    scene: String,
    params: SimParams,
    seed: u64,
    member: Option<String>,
    warmup: f64,
    time: Option<f64>,
    fields: FieldConfig,
}

/// The plan of `args`: a scene with its `--set`s, or a member of a sweep (a spec file or
/// a built-in sweep), whose seed, warm-up, time and fields the flags may override.
fn plan(args: &RunArgs) -> Result<Plan, CliError> {
    let spec = match (&args.spec, &args.member) {
        (Some(path), _) => Some(spec_file::read(path)?),
        (None, Some(which)) => Some(builtin::find(args.scene.name).ok_or_else(|| {
            CliError::BadInput(format!(
                "--member {which}: scene {} has no members (sweep scenes: {})",
                args.scene.name,
                builtin::NAMES.join(", ")
            ))
        })?),
        (None, None) => None,
    };
    let Some(mut spec) = spec else {
        return Ok(Plan {
            scene: args.scene.name.to_owned(),
            params: apply(args.scene.params, &args.sets)?,
            seed: args.seed.unwrap_or(1),
            member: None,
            warmup: args.warmup.unwrap_or(0.0),
            time: args.time,
            fields: args.fields.config_or(FieldConfig::default()),
        });
    };
    let from_file = args.spec.is_some();
    if let Some(seed) = args.seed {
        spec.base_seed = seed;
    }
    let which = args.member.as_deref().unwrap_or("0");
    let m = spec.member(which)?;
    // A built-in sweep's member runs as `grainbox run` always did (no warm-up unless
    // asked, --time required); a spec file's member as the spec says.
    let (warmup, time, fields) = if from_file {
        (spec.warmup, Some(spec.time), spec.fields)
    } else {
        (0.0, None, FieldConfig::default())
    };
    Ok(Plan {
        scene: spec.name.clone(),
        params: apply(m.params, &args.sets)?,
        seed: m.seed,
        member: Some(m.label),
        warmup: args.warmup.unwrap_or(warmup),
        time: args.time.or(time),
        fields: args.fields.config_or(fields),
    })
}

/// Runs `grainbox run`.
pub fn run(args: &RunArgs) -> Result<(), CliError> {
    let Plan {
        scene,
        params,
        seed,
        member,
        warmup,
        time,
        fields: field_config,
    } = plan(args)?;
    let mut sim = Simulation::new(params, seed).map_err(|e| CliError::BadInput(e.to_string()))?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::Io(format!("cannot create {}: {e}", args.out.display())))?;

    let progress = match (time, args.events) {
        (Some(t), _) => Progress::sim_time("grainbox run", warmup + t, 0),
        (None, Some(n)) => Progress::events("grainbox run", n),
        (None, None) => {
            return Err(CliError::BadInput(
                "give --time or --events (how long to measure)".into(),
            ));
        }
    };
    if warmup > 0.0 {
        let t_end = sim.time() + warmup;
        let end = run_sliced(&mut sim, t_end, &mut NoSampler, &progress);
        super::check_run(&sim, end)?;
    }
    sim.enable_observables();
    sim.reset_measurements();
    let start_counters = *sim.counters();
    let energy_initial = sim.kinetic_energy() + sim.potential_energy();
    let bin = 5.0f64.min(params.ly / 20.0);
    let mut sampler = RunSampler::new(&sim, args.series_dt, args.sample_dt, bin);
    let mut field_sampler = FieldSampler::new(&sim, field_config);
    let mut windows = args
        .window
        .map(|s| WindowSampler::new(&sim, field_config, s));
    let t0 = sim.time();

    let clock = Instant::now();
    {
        let mut fields_and_windows = Pair {
            a: &mut field_sampler,
            b: match &mut windows {
                Some(w) => w,
                None => &mut NoSampler,
            },
        };
        let mut both = Pair {
            a: &mut sampler,
            b: &mut fields_and_windows,
        };
        let end = match (time, args.events) {
            (Some(t), _) => run_sliced(&mut sim, t0 + t, &mut both, &progress),
            (None, Some(n)) => run_events_sliced(&mut sim, n, &mut both, &progress),
            (None, None) => unreachable!("checked above"),
        };
        super::check_run(&sim, end)?;
    }
    progress.finish();
    let wall = clock.elapsed().as_secs_f64();
    let fields = field_sampler.fields();
    let conv = convection(&fields, sim.geometry());

    let sim_time = sim.time() - t0;
    let c = *sim.counters();
    let obs = sim.observables().copied().unwrap_or_default();
    let n = sim.len() as f64;
    let temperature_mean = if obs.span > 0.0 {
        obs.kinetic_integral / obs.span / n
    } else {
        obs.kinetic / n
    };
    let imp = sim.impulses();
    let rate = |v: f64| if imp.span > 0.0 { v / imp.span } else { 0.0 };
    let validation = sim.validate();
    // `run` always samples the fields, so that effect is always on.
    let mut effects = sim.effects().active();
    effects.push(grainbox_core::effects::FIELD_SAMPLING);
    let mut summary = json!({
        "scene": scene,
        "member": member,
        "seed": seed,
        "params": params.resolved_json(),
        "effects": effects,
        "warmup": warmup,
        "sim_time": sim_time,
        "wall_time_s": wall,
        "events": {
            "total": c.total() - start_counters.total(),
            "disk_disk": c.disk_disk - start_counters.disk_disk,
            "cell": c.cell - start_counters.cell,
            "other": c.other() - start_counters.other(),
            "stale": c.stale - start_counters.stale,
        },
        "events_per_wall_s": (c.total() - start_counters.total()) as f64 / wall.max(1e-9),
        "temperature_mean": temperature_mean,
        "energy": {
            "total_initial": energy_initial,
            "total_final": sim.kinetic_energy() + sim.potential_energy(),
        },
        "impulse_rate": {
            "base": rate(imp.given(LocalKind::Base)),
            "top": rate(imp.taken(LocalKind::TopWall)),
        },
        "weight": n * sim.effects().gravity,
        "profile_y": { "bin": bin, "density": sampler.density(&sim), "samples": sampler.samples },
        "convection": convection_json(&fields, &conv),
        "validation": {
            "max_overlap": validation.max_overlap,
            "escaped": validation.escaped,
            "nan": validation.nan,
            "queue_errors": validation.queue_errors,
        },
    });
    // One count per kind of local (side walls, base, top, ...), named as in the counters.
    for kind in LocalKind::ALL {
        summary["events"][kind.counter_name()] = json!(c.local(kind) - start_counters.local(kind));
    }
    let text = serde_json::to_string_pretty(&summary).map_err(|e| CliError::Io(e.to_string()))?;
    std::fs::write(args.out.join("summary.json"), text + "\n")?;

    if let Some(w) = &mut windows {
        w.finish(&sim);
        w.write(&args.out)?;
    }
    let mut csv = std::io::BufWriter::new(std::fs::File::create(args.out.join("series.csv"))?);
    writeln!(
        csv,
        "t,temperature,kinetic,potential,mean_height,collisions"
    )?;
    for r in &sampler.rows {
        writeln!(
            csv,
            "{},{},{},{},{},{}",
            r.t, r.temperature, r.kinetic, r.potential, r.mean_height, r.collisions
        )?;
    }
    csv.flush()?;
    let text = serde_json::to_string(&fields_json(&fields, &conv))
        .map_err(|e| CliError::Io(e.to_string()))?;
    std::fs::write(args.out.join("fields.json"), text + "\n")?;
    write_pngs(&args.out, &fields, &conv, sim.geometry())?;
    eprintln!(
        "grainbox: {:.3} s simulated in {:.2} s wall ({} events, {:.2} M events/s); wrote {}",
        sim_time,
        wall,
        c.total() - start_counters.total(),
        (c.total() - start_counters.total()) as f64 / wall.max(1e-9) / 1e6,
        args.out.display()
    );
    Ok(())
}
