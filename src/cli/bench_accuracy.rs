//! `grainbox bench accuracy`: what accuracy costs. For every accuracy knob, the error of
//! the maps against a long reference run and the wall time the maps took.
//!
//! # Runs
//! Every run starts from the scene (default `experiment`, plus `--set`s) with seed
//! `--seed`, warms up for [`WARMUP`] simulated seconds (not timed; the same for every
//! row) and then samples the fields for the knob's averaging time. `wall_time_s` is the
//! wall time of that sampling phase, the simulation included. One knob is varied at a
//! time from the default setting: averaging [`AVERAGING`] s, fields every 10 ms on 10 mm
//! cells, the scene's tc and v_el, its base.
//!
//! # References
//! The most accurate setting, with another seed (`--seed` + 1000), for [`REFERENCE`]
//! simulated seconds: fields every 2 ms on 5 mm cells, no collapse guards
//! (tc = v_el = 0, the exact inelastic hard-disk model). The `friction_dt` knob runs with
//! friction γ = [`FRICTION`] 1/s and has its own reference (the same, with friction at
//! dt = 1 ms, the scene's default step; each tick costs O(N)); the `base` knob compares both bases with a reference on the exact
//! piston. `--scale F` multiplies every duration; `--quick` multiplies all but the
//! warm-ups by another 0.2.
//!
//! # Error
//! [`grainbox_measure::compare`]: the RMS of the relative L2 differences of the density,
//! temperature and velocity maps, the reference's cells as points. `intensity_error` is
//! |I − I_ref|/|I_ref| of the convection intensity.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;

use super::CliError;
use super::args::{self, Setting, apply};
use super::plot::{Chart, Series, loglog};
use grainbox_core::{BaseModel, ParamKey, ParamValue, Scene, SimParams, Simulation};
use grainbox_measure::analysis::convection;
use grainbox_measure::compare::{MapError, map_error, reference_noise};
use grainbox_measure::fields::{FieldConfig, FieldSampler, Fields};

/// Warm-up before every run, simulated s (× `--scale`; `--quick` keeps it).
pub const WARMUP: f64 = 20.0;
/// Averaging time of the runs that vary another knob, simulated s (× `--scale`).
pub const AVERAGING: f64 = 50.0;
/// Averaging time of the reference runs, simulated s (× `--scale`).
pub const REFERENCE: f64 = 1000.0;
/// Averaging time of the piston reference, simulated s (× `--scale`).
pub const PISTON_REFERENCE: f64 = 500.0;
/// Averaging time of the friction runs and of their reference, simulated s (× `--scale`).
pub const FRICTION_TIMES: (f64, f64) = (30.0, 60.0);
/// Friction rate of the `friction_dt` knob, 1/s.
pub const FRICTION: f64 = 1.0;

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
    /// A rougher run in about a third of the time: averaging times and references × 0.2
    /// (the warm-ups stay).
    #[arg(long)]
    pub quick: bool,
    /// Multiplies every simulated duration (warm-up, averaging, references): 4 for
    /// a slower, more accurate table.
    #[arg(long, default_value_t = 1.0, value_parser = args::positive)]
    pub scale: f64,
    /// Seed of the runs (the references use seed + 1000).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// How one run is set up.
#[derive(Clone, Copy, Debug)]
struct Setup {
    params: SimParams,
    seed: u64,
    warmup: f64,
    time: f64,
    field: FieldConfig,
}

/// What one run gave.
struct Outcome {
    fields: Fields,
    intensity: f64,
    wall: f64,
}

fn run(s: &Setup) -> Result<Outcome, CliError> {
    let mut sim =
        Simulation::new(s.params, s.seed).map_err(|e| CliError::BadInput(e.to_string()))?;
    sim.advance(s.warmup);
    let mut sampler = FieldSampler::new(&sim, s.field);
    let t0 = sim.time();
    let clock = Instant::now();
    sim.run(t0 + s.time, u64::MAX, &mut sampler);
    let wall = clock.elapsed().as_secs_f64();
    let fields = sampler.fields();
    let intensity = convection(&fields, sim.geometry()).intensity;
    Ok(Outcome {
        fields,
        intensity,
        wall,
    })
}

/// One row of accuracy.csv.
struct Row {
    knob: &'static str,
    value: String,
    wall: f64,
    error: MapError,
    intensity_error: f64,
    sim_time: f64,
    reference: &'static str,
}

/// The CSV header of accuracy.csv.
pub const HEADER: &str = "knob,value,wall_time_s,error,error_density,error_temperature,\
error_velocity,intensity_error,coverage,sim_time_s,reference";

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

/// Runs `grainbox bench accuracy`.
pub fn bench_accuracy(args: &AccuracyArgs) -> Result<(), CliError> {
    let scale = if args.quick {
        0.2 * args.scale
    } else {
        args.scale
    };
    let scene = apply(args.scene.params, &args.sets)?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::Io(format!("cannot create {}: {e}", args.out.display())))?;
    let clock = Instant::now();
    let default_field = FieldConfig::default();
    let fine_field = FieldConfig {
        cell: 5.0,
        dt: 0.002,
        ..FieldConfig::default()
    };
    let base = Setup {
        params: scene,
        seed: args.seed,
        warmup: WARMUP * args.scale,
        time: AVERAGING * scale,
        field: default_field,
    };
    let exact = set(set(scene, ParamKey::Tc, 0.0)?, ParamKey::VEl, 0.0)?;
    let reference = |params: SimParams, time: f64| Setup {
        params,
        seed: args.seed.wrapping_add(1000),
        time: time * scale,
        field: fine_field,
        ..base
    };
    let say = |what: &str, o: &Outcome| {
        eprintln!(
            "grainbox: [{:>5.0} s] {what}: {:.1} s wall",
            clock.elapsed().as_secs_f64(),
            o.wall
        );
    };
    // References.
    let main_ref = run(&reference(exact, REFERENCE))?;
    say("reference", &main_ref);
    let friction_exact = set(
        set(exact, ParamKey::Friction, FRICTION)?,
        ParamKey::FrictionDt,
        1e-3,
    )?;
    let friction_ref = run(&reference(friction_exact, FRICTION_TIMES.1))?;
    say("friction reference", &friction_ref);
    let piston_ref = run(&reference(
        set(exact, ParamKey::Base, BaseModel::Piston)?,
        PISTON_REFERENCE,
    ))?;
    say("piston reference", &piston_ref);

    let mut cases: Vec<(&'static str, String, Setup, &'static str)> = Vec::new();
    for t in [10.0, 30.0, 100.0, 300.0] {
        let s = Setup {
            time: t * scale,
            ..base
        };
        cases.push(("averaging_time_s", fmt(t * scale), s, "main"));
    }
    for dt in [0.003, 0.01, 0.03, 0.1] {
        let field = FieldConfig {
            dt,
            ..default_field
        };
        cases.push(("sample_dt_s", fmt(dt), Setup { field, ..base }, "main"));
    }
    for cell in [5.0, 10.0, 20.0, 40.0] {
        let field = FieldConfig {
            cell,
            ..default_field
        };
        cases.push(("grid_mm", fmt(cell), Setup { field, ..base }, "main"));
    }
    for tc in [1e-5, 1e-4, 1e-3] {
        let params = set(scene, ParamKey::Tc, tc)?;
        cases.push(("tc_s", format!("{tc:e}"), Setup { params, ..base }, "main"));
    }
    for v in [0.1, 10.0, 50.0] {
        let params = set(scene, ParamKey::VEl, v)?;
        cases.push(("v_el_mm_s", v.to_string(), Setup { params, ..base }, "main"));
    }
    for dt in [0.03, 0.01, 0.003] {
        let params = set(
            set(scene, ParamKey::Friction, FRICTION)?,
            ParamKey::FrictionDt,
            dt,
        )?;
        let s = Setup {
            params,
            time: FRICTION_TIMES.0 * scale,
            ..base
        };
        cases.push(("friction_dt_s", dt.to_string(), s, "friction"));
    }
    for b in [BaseModel::Thermal, BaseModel::Piston] {
        let params = set(scene, ParamKey::Base, b)?;
        let name = ParamValue::Base(b).to_string();
        cases.push(("base", name, Setup { params, ..base }, "piston"));
    }

    let mut rows = Vec::new();
    for (knob, value, setup, against) in cases {
        let o = run(&setup)?;
        say(&format!("{knob} = {value}"), &o);
        let r = match against {
            "friction" => &friction_ref,
            "piston" => &piston_ref,
            _ => &main_ref,
        };
        rows.push(Row {
            knob,
            value,
            wall: o.wall,
            error: map_error(&o.fields, &r.fields),
            intensity_error: ((o.intensity - r.intensity) / r.intensity).abs(),
            sim_time: setup.time,
            reference: against,
        });
    }
    let total = clock.elapsed().as_secs_f64();
    write_csv(&args.out.join("accuracy.csv"), &rows)?;
    let series = knob_series(&rows);
    loglog(
        &args.out.join("accuracy.png"),
        &Chart {
            title: &format!(
                "Error of the maps against wall time ({}), one knob varied per line",
                args.scene.name
            ),
            x_label: "wall time of the averaging (s)",
            y_label: "RMS relative error of ν, T, u",
            series: &series,
            empty: "no run had cells to compare with its reference",
        },
    )?;
    let refs = [
        ("main", &main_ref, REFERENCE),
        ("friction", &friction_ref, FRICTION_TIMES.1),
        ("piston", &piston_ref, PISTON_REFERENCE),
    ];
    let md = markdown(args, scale, &rows, &refs, total);
    std::fs::write(args.out.join("accuracy.md"), &md)?;
    print!("{md}");
    eprintln!(
        "grainbox: bench accuracy took {total:.0} s; wrote accuracy.csv, accuracy.png, \
         accuracy.md in {}",
        args.out.display()
    );
    Ok(())
}

/// A number as short text: up to 4 significant digits.
fn fmt(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-" || v.abs() < 1e-3 {
        format!("{v:e}")
    } else {
        s.to_string()
    }
}

fn knob_series(rows: &[Row]) -> Vec<Series> {
    let mut knobs: Vec<&str> = Vec::new();
    for r in rows {
        if !knobs.contains(&r.knob) {
            knobs.push(r.knob);
        }
    }
    knobs
        .iter()
        .map(|k| Series {
            label: k
                .trim_end_matches("_mm_s")
                .trim_end_matches("_mm")
                .trim_end_matches("_s")
                .replace('_', " "),
            points: rows
                .iter()
                .filter(|r| r.knob == *k)
                .map(|r| (r.wall, r.error.combined()))
                .collect(),
            errors: Vec::new(),
        })
        .collect()
}

fn write_csv(path: &Path, rows: &[Row]) -> Result<(), CliError> {
    let mut csv = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(csv, "{HEADER}")?;
    for r in rows {
        writeln!(
            csv,
            "{},{},{:.4},{:.5},{:.5},{:.5},{:.5},{:.5},{:.4},{},{}",
            r.knob,
            r.value,
            r.wall,
            r.error.combined(),
            r.error.density,
            r.error.temperature,
            r.error.velocity,
            r.intensity_error,
            r.error.coverage,
            r.sim_time,
            r.reference
        )?;
    }
    csv.flush()?;
    Ok(())
}

fn pct(v: f64) -> String {
    if v.is_finite() {
        format!("{:.1} %", 100.0 * v)
    } else {
        "–".into()
    }
}

fn markdown(
    args: &AccuracyArgs,
    scale: f64,
    rows: &[Row],
    refs: &[(&str, &Outcome, f64)],
    total: f64,
) -> String {
    let mut s = String::new();
    s.push_str(&format!(
        "Scene `{}`{}, seed {}, averaging times × {scale}, warm-ups {:.0} s; {total:.0} s in all. Error = RMS of the \
         relative L2 errors of ν, T and u against the reference (see README).\n\n",
        args.scene.name,
        if args.sets.is_empty() {
            String::new()
        } else {
            let sets: Vec<String> = args.sets.iter().map(ToString::to_string).collect();
            format!(" ({})", sets.join(", "))
        },
        args.seed,
        WARMUP * args.scale,
    ));
    s.push_str("| knob | value | wall s | error | ν | T | u | intensity |\n");
    s.push_str("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for r in rows {
        s.push_str(&format!(
            "| {} | {} | {:.2} | {} | {} | {} | {} | {} |\n",
            r.knob,
            r.value,
            r.wall,
            pct(r.error.combined()),
            pct(r.error.density),
            pct(r.error.temperature),
            pct(r.error.velocity),
            pct(r.intensity_error),
        ));
    }
    s.push_str("\nReferences (their own statistical error in the same norm; an independent run as good as a reference reads ≈ √2 × this):\n\n");
    s.push_str("| reference | simulated s | wall s | noise | ν | T | u |\n");
    s.push_str("| --- | --- | --- | --- | --- | --- | --- |\n");
    for (name, o, t) in refs {
        let n = reference_noise(&o.fields);
        s.push_str(&format!(
            "| {name} | {:.0} | {:.1} | {} | {} | {} | {} |\n",
            t * scale,
            o.wall,
            pct(n.combined()),
            pct(n.density),
            pct(n.temperature),
            pct(n.velocity),
        ));
    }
    s
}
