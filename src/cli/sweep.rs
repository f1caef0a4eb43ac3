//! `grainbox sweep`: every member of a sweep scene (e.g. `v0-scan`), in parallel with
//! rayon. Writes `DIR/sweep.csv` (one row per member: parameters and convection
//! metrics), `DIR/width_vs_v0sq.png` (roll width against v0², one line per g_eff), and
//! per member `DIR/LABEL/{fields.json,summary.json,*.png}`.
//!
//! Member k runs with seed `--seed` + k, so `grainbox run --scene S --member k --seed N`
//! repeats member k of `grainbox sweep --scene S --seed N` exactly (for batch schedulers).

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use rayon::prelude::*;
use serde_json::json;

use super::CliError;
use super::args::{self, FieldFlags, Setting, apply};
use super::fields_out::{convection_json, fields_json};
use super::maps_png::write_pngs;
use super::plot::{Chart, Series, linear};
use crate::app::maps::format_value;
use grainbox_core::{ParamKey, Scene, SimParams, Simulation};
use grainbox_measure::analysis::{Convection, convection};
use grainbox_measure::fields::{FieldConfig, FieldSampler, Fields};

/// Flags of `grainbox sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Sweep scene whose members to run (see `grainbox scenes`).
    #[arg(long, default_value = "v0-scan", value_parser = args::sweep_scene)]
    pub scene: Scene,
    /// Override a parameter of every member, `key=value` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = args::setting)]
    pub sets: Vec<Setting>,
    /// Base seed; member k uses seed + k.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Simulated time to measure each member for, s (after the warm-up).
    #[arg(long, default_value_t = 200.0, value_parser = args::positive)]
    pub time: f64,
    /// Simulated warm-up time of each member, s.
    #[arg(long, default_value_t = 50.0, value_parser = args::non_negative)]
    pub warmup: f64,
    /// The fields' cells and sampling interval.
    #[command(flatten)]
    pub fields: FieldFlags,
    /// Worker threads (default: one per core).
    #[arg(long, value_parser = args::at_least_one)]
    pub jobs: Option<usize>,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
}

/// The outcome of one member.
pub(crate) struct Row {
    /// Member index.
    pub index: usize,
    /// Member label (its directory's name).
    pub label: String,
    /// Its seed.
    pub seed: u64,
    /// Its parameters.
    pub params: SimParams,
    /// Wall time of the run, s.
    pub wall: f64,
    /// Events of the run.
    pub events: u64,
    /// Its time-averaged fields.
    pub fields: Fields,
    /// Their convection analysis.
    pub conv: Convection,
}

/// Runs one parameter set: warm-up, then fields for `time` s.
pub(crate) fn measure(
    params: SimParams,
    seed: u64,
    warmup: f64,
    time: f64,
    config: FieldConfig,
) -> Result<(Fields, Convection, f64, u64), CliError> {
    let mut sim = Simulation::new(params, seed).map_err(|e| CliError::BadInput(e.to_string()))?;
    let clock = Instant::now();
    if warmup > 0.0 {
        let end = sim.advance(warmup);
        super::check_run(&sim, end)?;
    }
    let mut sampler = FieldSampler::new(&sim, config);
    let t0 = sim.time();
    let end = sim.run(t0 + time, u64::MAX, &mut sampler);
    super::check_run(&sim, end)?;
    let fields = sampler.fields();
    let conv = convection(&fields, sim.geometry());
    Ok((
        fields,
        conv,
        clock.elapsed().as_secs_f64(),
        sim.counters().total(),
    ))
}

/// Runs `grainbox sweep`.
pub fn sweep(args: &SweepArgs) -> Result<(), CliError> {
    let mut jobs = Vec::new();
    for (k, (label, p)) in args.scene.members.iter().enumerate() {
        jobs.push((k, label.clone(), apply(*p, &args.sets)?));
    }
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::Io(format!("cannot create {}: {e}", args.out.display())))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.unwrap_or(0))
        .build()
        .map_err(|e| CliError::Io(format!("cannot start worker threads: {e}")))?;
    let total = jobs.len();
    let clock = Instant::now();
    let results: Vec<Result<Row, CliError>> = pool.install(|| {
        jobs.into_par_iter()
            .map(|(index, label, params)| {
                let seed = args.seed.wrapping_add(index as u64);
                let (fields, conv, wall, events) =
                    measure(params, seed, args.warmup, args.time, args.fields.config())?;
                let row = Row {
                    index,
                    label,
                    seed,
                    params,
                    wall,
                    events,
                    fields,
                    conv,
                };
                write_member(&args.out, args.scene.name, &row)?;
                eprintln!(
                    "grainbox sweep: {} done in {:.0} s wall (cells {}, width {} mm, intensity {} mm/s)",
                    row.label,
                    row.wall,
                    row.conv.cells,
                    format_value(row.conv.cell_width),
                    format_value(row.conv.intensity)
                );
                Ok(row)
            })
            .collect()
    });
    let mut rows = Vec::with_capacity(total);
    for r in results {
        rows.push(r?);
    }
    rows.sort_by_key(|r| r.index);
    write_csv(&args.out.join("sweep.csv"), &rows)?;
    plot_widths(&args.out.join("width_vs_v0sq.png"), &rows)?;
    eprintln!(
        "grainbox sweep: {total} members in {:.0} s wall; wrote {}",
        clock.elapsed().as_secs_f64(),
        args.out.display()
    );
    Ok(())
}

/// Writes member `r`'s directory `out/LABEL`: summary.json, fields.json and the maps.
pub(crate) fn write_member(out: &Path, scene: &str, r: &Row) -> Result<(), CliError> {
    let dir = out.join(&r.label);
    std::fs::create_dir_all(&dir)
        .map_err(|e| CliError::Io(format!("cannot create {}: {e}", dir.display())))?;
    let summary = json!({
        "scene": scene,
        "member": r.label,
        "index": r.index,
        "seed": r.seed,
        "params": r.params.resolved_json(),
        "wall_time_s": r.wall,
        "events": r.events,
        "convection": convection_json(&r.fields, &r.conv),
    });
    let text = serde_json::to_string_pretty(&summary).map_err(|e| CliError::Io(e.to_string()))?;
    std::fs::write(dir.join("summary.json"), text + "\n")?;
    let text = serde_json::to_string(&fields_json(&r.fields, &r.conv))
        .map_err(|e| CliError::Io(e.to_string()))?;
    std::fs::write(dir.join("fields.json"), text + "\n")?;
    let geom = grainbox_core::geometry::BoxGeometry::new(&r.params);
    write_pngs(&dir, &r.fields, &r.conv, &geom)
}

/// The parameters sweep.csv lists, resolved, by their names in the table: those before
/// the derived `v0_sq` column and those after it.
const CSV_KEYS: ([ParamKey; 4], [ParamKey; 3]) = (
    [ParamKey::N, ParamKey::Lx, ParamKey::Ly, ParamKey::GEff],
    [ParamKey::Freq, ParamKey::Alpha, ParamKey::AlphaW],
);

/// The keys' names, comma-separated (CSV header cells).
fn names(keys: &[ParamKey]) -> String {
    keys.iter().map(|k| k.name()).collect::<Vec<_>>().join(",")
}

/// The keys' resolved values in `p`, comma-separated (empty where there is none).
fn values(p: &SimParams, keys: &[ParamKey]) -> String {
    keys.iter()
        .map(|&k| p.resolved(k).map_or_else(String::new, |v| v.to_string()))
        .collect::<Vec<_>>()
        .join(",")
}

fn write_csv(path: &Path, rows: &[Row]) -> Result<(), CliError> {
    let mut csv = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(
        csv,
        "index,label,seed,{},v0_sq,{},span,wall_s,cells,side_flow,\
         cell_width,cell_width_err,cell_width_left,cell_width_right,intensity,intensity_err,\
         symmetry,side_velocity,side_velocity_err,t_max_over_v0sq,nu_min,nu_max,relative_error",
        names(&CSV_KEYS.0),
        names(&CSV_KEYS.1)
    )?;
    for r in rows {
        let p = &r.params;
        let c = &r.conv;
        let (lo, hi) = r.fields.nu_range();
        writeln!(
            csv,
            "{},{},{},{},{},{},{},{:.1},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.index,
            r.label,
            r.seed,
            values(p, &CSV_KEYS.0),
            p.v0_sq(),
            values(p, &CSV_KEYS.1),
            r.fields.span,
            r.wall,
            c.cells,
            c.side_flow.as_str(),
            c.cell_width,
            c.cell_width_err,
            c.cell_width_left,
            c.cell_width_right,
            c.intensity,
            c.intensity_err,
            c.symmetry,
            c.side_velocity.0,
            c.side_velocity.1,
            r.fields.t_max() / r.fields.v0_sq,
            lo,
            hi,
            r.fields.relative_error()
        )?;
    }
    csv.flush()?;
    Ok(())
}

/// width_vs_v0sq.png: roll width (mm, ± jackknife error) against v0² (mm²/s²), one line
/// per g_eff. Members without a significant roll are left out.
fn plot_widths(path: &Path, rows: &[Row]) -> Result<(), CliError> {
    let mut gs: Vec<f64> = rows.iter().map(|r| r.params.g_eff()).collect();
    gs.sort_by(f64::total_cmp);
    gs.dedup_by(|a, b| (*a - *b).abs() < 1e-9 * b.abs().max(1.0));
    let series: Vec<Series> = gs
        .iter()
        .map(|&g| {
            let of_g: Vec<&Row> = rows
                .iter()
                .filter(|r| (r.params.g_eff() - g).abs() < 1e-9 * g.abs().max(1.0))
                .filter(|r| r.conv.cell_width.is_finite())
                .collect();
            Series {
                label: format!("g_eff = {} mm/s²", format_value(g)),
                points: of_g
                    .iter()
                    .map(|r| (r.params.v0_sq(), r.conv.cell_width))
                    .collect(),
                errors: of_g.iter().map(|r| r.conv.cell_width_err).collect(),
            }
        })
        .collect();
    linear(
        path,
        &Chart {
            title: "Roll width against the driving strength",
            x_label: "v0² (mm²/s²)",
            y_label: "roll width (mm), ± standard error",
            series: &series,
            empty: "no member has a significant roll: nothing to plot",
        },
    )
}
