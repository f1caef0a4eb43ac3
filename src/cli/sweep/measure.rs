//! One member's run: warm-up, then the fields over the averaging time, in slices of
//! simulated time that report to the progress ([`run_sliced`]); and its files
//! (`summary.json`, `fields.json`, the maps), in the formats `grainbox sweep` always wrote.

use std::path::Path;
use std::time::Instant;

use grainbox_core::{NoSampler, Simulation};
use grainbox_measure::analysis::{Convection, convection};
use grainbox_measure::fields::{FieldSampler, Fields};
use serde_json::json;

use super::spec::{Member, Spec};
use crate::cli::CliError;
use crate::cli::fields_out::{convection_json, fields_json};
use crate::cli::maps_png::write_pngs;
use crate::cli::progress::{Progress, run_sliced};

/// What one member measured.
pub struct Outcome {
    /// The time-averaged fields.
    pub fields: Fields,
    /// Their convection analysis.
    pub conv: Convection,
    /// Wall time of the run, s.
    pub wall: f64,
    /// Events of the whole run (warm-up included).
    pub events: u64,
}

/// Runs member `m` of `spec`: `spec.warmup` simulated s, then the fields for `spec.time` s.
pub fn measure(spec: &Spec, m: &Member, progress: &Progress) -> Result<Outcome, CliError> {
    let mut sim =
        Simulation::new(m.params, m.seed).map_err(|e| CliError::BadInput(e.to_string()))?;
    let clock = Instant::now();
    if spec.warmup > 0.0 {
        let t_end = sim.time() + spec.warmup;
        let end = run_sliced(&mut sim, t_end, &mut NoSampler, progress);
        crate::cli::check_run(&sim, end)?;
    }
    let mut sampler = FieldSampler::new(&sim, spec.fields);
    let t0 = sim.time();
    let end = run_sliced(&mut sim, t0 + spec.time, &mut sampler, progress);
    crate::cli::check_run(&sim, end)?;
    let fields = sampler.fields();
    let conv = convection(&fields, sim.geometry());
    Ok(Outcome {
        fields,
        conv,
        wall: clock.elapsed().as_secs_f64(),
        events: sim.counters().total(),
    })
}

/// Writes member `m`'s summary.json, fields.json and maps into `dir`.
pub fn write(dir: &Path, spec: &Spec, m: &Member, r: &Outcome) -> Result<(), CliError> {
    let summary = json!({
        "scene": spec.name,
        "member": m.label,
        "index": m.index,
        "seed": m.seed,
        "params": m.params.resolved_json(),
        "wall_time_s": r.wall,
        "events": r.events,
        "convection": convection_json(&r.fields, &r.conv),
    });
    let text = serde_json::to_string_pretty(&summary).map_err(|e| CliError::Io(e.to_string()))?;
    std::fs::write(dir.join("summary.json"), text + "\n")?;
    let text = serde_json::to_string(&fields_json(&r.fields, &r.conv))
        .map_err(|e| CliError::Io(e.to_string()))?;
    std::fs::write(dir.join("fields.json"), text + "\n")?;
    let geom = grainbox_core::geometry::BoxGeometry::new(&m.params);
    write_pngs(dir, &r.fields, &r.conv, &geom)
}
