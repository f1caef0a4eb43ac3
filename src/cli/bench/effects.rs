//! `grainbox bench effects`: what each effect of the paper scene costs, on and off.
//!
//! # The bare engine
//! The paper scene (N = 2000, lx = 720 mm, ly = 600 mm, g_eff = 350 mm/s², thermal base
//! at v0²) with every optional effect off: elastic disks (α = 1) and side walls
//! (α_w = 1), straight walls, no collapse guards (tc = v_el = 0), no friction, no field
//! sampler. Gravity and a base are kept because the scene cannot do without them: the
//! gas is held by gravity and must be driven. With everything elastic, the thermal wall
//! at v0² is exactly an equilibrium gas at T = v0², steady from the start.
//!
//! # Rows
//! For every effect, `off` is the bare engine with that effect's key explicitly at its
//! off value (and, where there is one, its other knob at a value that would be costly
//! if the effect ran anyway: friction is off with a 0.1 ms step); `on` is the bare engine
//! with that one effect at the paper scene's value (see [`EFFECTS`]). Gravity is the
//! exception: its `on` state is the bare engine, and `off` (g = 0, straight flights
//! through the same code) changes the state of the gas, so only its per-event cost
//! (`events_per_wall_s`) is comparable. The piston's row uses α_b = 0.9: an elastic gas
//! on an elastic piston heats without bound, with α_b = 0.9 it settles (at T ≈ 18 v0²,
//! so again compare `events_per_wall_s`). The last rows, `paper-scene,on` and
//! `paper-scene-piston,on`, have all the paper's effects on at once, with the thermal
//! wall and with the piston.
//!
//! # Method
//! Each configuration is built and warmed up once (seed 1). Every measurement then runs
//! a clone of that warmed state for `--time` simulated seconds, so all repeats of one
//! configuration do exactly the same work and differ only by the machine's noise. The
//! repeats are interleaved (bare, effect 1 off, effect 1 on, …, then again), and each row
//! reports the median over repeats and the spread (max − min)/median.

use std::io::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use super::CliError;
use super::stats::{median, spread};
use crate::cli::args;
use grainbox_core::scenes::paper_scene;
use grainbox_core::{
    BaseModel, NoSampler, ParamKey, ParamValue, Sampler, Setting, SimParams, Simulation,
};
use grainbox_measure::fields::{FieldConfig, FieldSampler};

/// Flags of `grainbox bench effects`.
#[derive(Args, Debug)]
pub struct EffectsArgs {
    /// Output directory for effects.csv (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Simulated seconds per measurement.
    #[arg(long, default_value_t = 5.0, value_parser = args::positive)]
    pub time: f64,
    /// Measurements per configuration (interleaved); the median is reported.
    #[arg(long, default_value_t = 5, value_parser = args::at_least_one)]
    pub repeats: usize,
    /// Simulated warm-up of each configuration before its first measurement, s.
    #[arg(long, default_value_t = 10.0, value_parser = args::non_negative)]
    pub warmup: f64,
    /// Number of disks (the paper scene has 2000; fewer for a quick check).
    #[arg(long, default_value_t = 2000, value_parser = args::at_least_one)]
    pub n: usize,
    /// Measure only the rows `EFFECT,STATE` (repeatable; e.g. `none,bare`), for
    /// instruction counts under `valgrind --tool=callgrind --toggle-collect='*measure_one*'`.
    #[arg(long, value_name = "EFFECT,STATE", hide = true)]
    pub only: Vec<String>,
}

/// One knob of a row: a parameter of the table set to a value, or the field sampler.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Knob {
    /// A parameter (see [`grainbox_core::params::SPECS`]).
    Set(Setting),
    /// The field sampler runs (written `sample=fields`).
    Sample,
}

impl std::fmt::Display for Knob {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Set(s) => write!(f, "{s}"),
            Self::Sample => write!(f, "sample=fields"),
        }
    }
}

/// `key` set to the number `v`.
const fn num(key: ParamKey, v: f64) -> Knob {
    Knob::Set(Setting {
        key,
        value: ParamValue::Number(v),
    })
}

/// `base` set to `b`.
const fn base(b: BaseModel) -> Knob {
    Knob::Set(Setting {
        key: ParamKey::Base,
        value: ParamValue::Base(b),
    })
}

/// One effect of the table: its name, what switches it off and what switches it on, as
/// knobs on top of the bare engine.
pub struct EffectCase {
    /// Name, as in `Effects::active()` where it has one.
    pub name: &'static str,
    /// Knobs of the `off` row.
    pub off: &'static [Knob],
    /// Knobs of the `on` row.
    pub on: &'static [Knob],
}

use ParamKey::{Alpha, AlphaB, AlphaW, Friction, FrictionDt, GEff, Tc, VEl, WallAngle};

/// Every effect the benchmark switches, in table order.
pub const EFFECTS: &[EffectCase] = &[
    EffectCase {
        name: "gravity",
        off: &[num(GEff, 0.0)],
        on: &[],
    },
    EffectCase {
        name: "disk-disk-inelasticity",
        off: &[num(Alpha, 1.0)],
        on: &[num(Alpha, 0.9)],
    },
    EffectCase {
        name: "side-wall-inelasticity",
        off: &[num(AlphaW, 1.0)],
        on: &[num(AlphaW, 0.7)],
    },
    EffectCase {
        name: "tilted-walls",
        off: &[num(WallAngle, 0.0)],
        on: &[num(WallAngle, 12.0)],
    },
    EffectCase {
        name: "piston-base",
        off: &[base(BaseModel::Thermal)],
        on: &[base(BaseModel::Piston), num(AlphaB, 0.9)],
    },
    EffectCase {
        name: "collapse-guards",
        off: &[num(Tc, 0.0), num(VEl, 0.0)],
        on: &[num(Tc, 1e-5), num(VEl, 0.1)],
    },
    EffectCase {
        name: "friction",
        off: &[num(Friction, 0.0), num(FrictionDt, 1e-4)],
        on: &[num(Friction, 1.0)],
    },
    EffectCase {
        name: "friction-stepped",
        off: &[num(Friction, 0.0), num(FrictionDt, 1e-3)],
        on: &[num(Friction, 1.0), num(FrictionDt, 1e-3)],
    },
    EffectCase {
        name: "field-sampling",
        off: &[],
        on: &[Knob::Sample],
    },
];

/// The paper scene's own effects, all on: the last rows, with the thermal base and with
/// the piston.
const PAPER: &[Knob] = &[
    num(Alpha, 0.9),
    num(AlphaW, 0.7),
    num(Tc, 1e-5),
    num(VEl, 0.1),
    Knob::Sample,
];
const PAPER_PISTON: &[Knob] = &[
    num(Alpha, 0.9),
    num(AlphaW, 0.7),
    num(Tc, 1e-5),
    num(VEl, 0.1),
    base(BaseModel::Piston),
    Knob::Sample,
];

/// The bare engine of the benchmark with `n` disks (see the module doc).
pub fn bare(n: usize) -> SimParams {
    SimParams {
        n,
        alpha: 1.0,
        alpha_w: 1.0,
        wall_angle: 0.0,
        base: BaseModel::Thermal,
        tc: 0.0,
        v_el: 0.0,
        friction: 0.0,
        ..paper_scene()
    }
}

/// A configuration to measure.
struct Config {
    effect: &'static str,
    state: &'static str,
    knobs: &'static [Knob],
    sim: Simulation,
    sample: bool,
    /// Per repeat: (sim s per wall s, events per wall s, events per sim s).
    results: Vec<(f64, f64, f64)>,
}

fn build(
    effect: &'static str,
    state: &'static str,
    knobs: &'static [Knob],
    args: &EffectsArgs,
) -> Result<Config, CliError> {
    let mut p = bare(args.n);
    let mut sample = false;
    for knob in knobs {
        match knob {
            Knob::Sample => sample = true,
            Knob::Set(s) => p
                .apply(*s)
                .map_err(|e| CliError::BadInput(format!("{effect} {state}: {e}")))?,
        }
    }
    let mut sim = Simulation::new(p, 1).map_err(|e| CliError::BadInput(format!("--n: {e}")))?;
    sim.advance(args.warmup);
    Ok(Config {
        effect,
        state,
        knobs,
        sim,
        sample,
        results: Vec::new(),
    })
}

/// One measurement: a clone of the warmed state run for `time` simulated seconds.
#[inline(never)]
fn measure_one(c: &Config, time: f64) -> (f64, f64, f64) {
    let mut sim = c.sim.clone();
    let mut fields;
    let mut none = NoSampler;
    let sampler: &mut dyn Sampler = if c.sample {
        fields = FieldSampler::new(&sim, FieldConfig::default());
        &mut fields
    } else {
        &mut none
    };
    let (e0, t0) = (sim.counters().total(), sim.time());
    let clock = Instant::now();
    sim.run(t0 + time, u64::MAX, sampler);
    let wall = clock.elapsed().as_secs_f64().max(1e-9);
    let events = (sim.counters().total() - e0) as f64;
    let span = sim.time() - t0;
    (span / wall, events / wall, events / span)
}

/// The CSV header of effects.csv.
pub const HEADER: &str = "effect,state,sim_s_per_wall_s,spread,events_per_wall_s,\
events_per_sim_s,vs_bare,repeats,settings";

/// Runs `grainbox bench effects`.
pub fn bench_effects(args: &EffectsArgs) -> Result<(), CliError> {
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::Io(format!("cannot create {}: {e}", args.out.display())))?;
    let clock = Instant::now();
    let mut rows: Vec<(&'static str, &'static str, &'static [Knob])> = vec![("none", "bare", &[])];
    for e in EFFECTS {
        rows.push((e.name, "off", e.off));
        rows.push((e.name, "on", e.on));
    }
    rows.push(("paper-scene", "on", PAPER));
    rows.push(("paper-scene-piston", "on", PAPER_PISTON));
    let wanted = |effect: &str, state: &str| {
        args.only.is_empty() || args.only.iter().any(|o| *o == format!("{effect},{state}"))
    };
    let mut configs = Vec::new();
    for (effect, state, knobs) in rows {
        if wanted(effect, state) {
            configs.push(build(effect, state, knobs, args)?);
        }
    }
    if configs.is_empty() {
        return Err(CliError::BadInput(format!(
            "--only {}: no such row (e.g. none,bare or friction,on)",
            args.only.join(" ")
        )));
    }
    eprintln!(
        "grainbox: {} configurations warmed up ({:.0} s); measuring {} × {} s simulated each",
        configs.len(),
        clock.elapsed().as_secs_f64(),
        args.repeats,
        args.time
    );
    for r in 0..args.repeats {
        for c in &mut configs {
            let m = measure_one(c, args.time);
            c.results.push(m);
        }
        eprintln!("grainbox: repeat {}/{} done", r + 1, args.repeats);
    }
    let bare_speed = median(&configs[0].results.iter().map(|r| r.0).collect::<Vec<_>>());
    let path = args.out.join("effects.csv");
    let mut csv = std::io::BufWriter::new(std::fs::File::create(&path)?);
    writeln!(csv, "{HEADER}")?;
    println!(
        "{:<24} {:<5} {:>12} {:>8} {:>10} {:>10} {:>8}",
        "effect", "state", "sim s/wall s", "spread", "Mev/wall s", "ev/sim s", "vs bare"
    );
    for c in &configs {
        let speeds: Vec<f64> = c.results.iter().map(|r| r.0).collect();
        let (speed, spread) = (median(&speeds), spread(&speeds));
        let ev_wall = median(&c.results.iter().map(|r| r.1).collect::<Vec<_>>());
        let ev_sim = median(&c.results.iter().map(|r| r.2).collect::<Vec<_>>());
        let ratio = speed / bare_speed;
        writeln!(
            csv,
            "{},{},{:.4},{:.4},{:.0},{:.0},{:.4},{},{}",
            c.effect,
            c.state,
            speed,
            spread,
            ev_wall,
            ev_sim,
            ratio,
            c.results.len(),
            c.knobs
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(" ")
        )?;
        println!(
            "{:<24} {:<5} {:>12.2} {:>7.0}% {:>10.3} {:>10.0} {:>7.2}×",
            c.effect,
            c.state,
            speed,
            100.0 * spread,
            ev_wall / 1e6,
            ev_sim,
            ratio
        );
    }
    csv.flush()?;
    let bare_spread = spread(&configs[0].results.iter().map(|r| r.0).collect::<Vec<_>>());
    // Gravity's off row changes the gas, so it is not a same-work comparison.
    let worst_off = configs
        .iter()
        .filter(|c| c.state == "off" && c.effect != "gravity")
        .map(|c| {
            let m = median(&c.results.iter().map(|r| r.0).collect::<Vec<_>>());
            (m / bare_speed - 1.0).abs()
        })
        .fold(0.0, f64::max);
    println!(
        "bare engine: {bare_speed:.2} sim s per wall s, spread {:.0} % over {} repeats; \
         'off' rows (but gravity's) differ from it by at most {:.1} %",
        100.0 * bare_spread,
        args.repeats,
        100.0 * worst_off
    );
    eprintln!(
        "grainbox: bench effects took {:.0} s; wrote {}",
        clock.elapsed().as_secs_f64(),
        path.display()
    );
    Ok(())
}
