//! Field output of `grainbox run` and `grainbox sweep`: `fields.json` and the convection
//! summary (the PNG maps are [`super::maps_png`]).

use serde_json::{Value, json};

use grainbox_core::{Sampler, Simulation};
use grainbox_measure::analysis::Convection;
use grainbox_measure::fields::Fields;

/// Two samplers as one: each is called at its own times.
pub struct Pair<'a> {
    /// First sampler.
    pub a: &'a mut dyn Sampler,
    /// Second sampler.
    pub b: &'a mut dyn Sampler,
}

impl Sampler for Pair<'_> {
    fn next_sample_time(&self) -> f64 {
        self.a.next_sample_time().min(self.b.next_sample_time())
    }

    fn sample(&mut self, sim: &Simulation) {
        let t = sim.time();
        if self.a.next_sample_time() <= t {
            self.a.sample(sim);
        }
        if self.b.next_sample_time() <= t {
            self.b.sample(sim);
        }
    }
}

/// Finite numbers as JSON numbers, NaN and ±∞ as null.
fn num(v: f64) -> Value {
    if v.is_finite() { json!(v) } else { Value::Null }
}

fn grid2(f: &Fields, v: &[f64]) -> Value {
    if v.len() != f.nx * f.ny {
        return Value::Null;
    }
    Value::Array(
        (0..f.ny)
            .map(|iy| Value::Array(f.row(v, iy).iter().map(|&x| num(x)).collect()))
            .collect(),
    )
}

/// `fields.json`: every map as a 2D array `[row y][column x]` (row 0 at the base), NaN as
/// null.
pub fn fields_json(f: &Fields, conv: &Convection) -> Value {
    let valid: Vec<f64> = f.valid.iter().map(|&v| if v { 1.0 } else { 0.0 }).collect();
    json!({
        "layout": "2D arrays are [row][column]: row 0 is the base (y = y[0]), column 0 the left edge (x = x[0])",
        "units": {
            "x": "mm", "y": "mm", "cell": "mm", "nu": "packing fraction n·π/4",
            "ux": "mm/s", "uy": "mm/s", "T": "mm²/s² (per degree of freedom, ⟨|v−u|²⟩/2)",
            "samples": "disk-samples", "stderr_T": "mm²/s²", "stderr_u": "mm/s per component",
            "psi": "1/s (disks per second; > 0 counter-clockwise)", "span": "s", "v0_sq": "mm²/s²",
            "open_area": "fraction of the cell inside the walls", "area": "mm² where a centre can be",
        },
        "nx": f.nx,
        "ny": f.ny,
        "cell": f.cell,
        "span": f.span,
        "dt": f.dt,
        "v0_sq": f.v0_sq,
        "batches": f.batch_span.len(),
        "relative_error": num(f.relative_error()),
        "x": f.x,
        "y": f.y,
        "nu": grid2(f, &f.nu),
        "ux": grid2(f, &f.ux),
        "uy": grid2(f, &f.uy),
        "T": grid2(f, &f.temperature),
        "samples": grid2(f, &f.samples),
        "stderr_T": grid2(f, &f.stderr_t),
        "stderr_u": grid2(f, &f.stderr_u),
        "stderr_nu": grid2(f, &f.stderr_nu),
        "valid": grid2(f, &valid),
        "open_area": grid2(f, &f.open_area),
        "area": grid2(f, &f.area),
        "psi": grid2(f, &conv.psi),
        "stderr_psi": grid2(f, &conv.stderr_psi),
    })
}

/// The `convection` object of summary.json (and the columns of sweep.csv).
pub fn convection_json(f: &Fields, c: &Convection) -> Value {
    let (nu_min, nu_max) = f.nu_range();
    json!({
        "cells": c.cells,
        "side_flow": c.side_flow.as_str(),
        "cell_width": num(c.cell_width),
        "cell_width_err": num(c.cell_width_err),
        "cell_width_left": num(c.cell_width_left),
        "cell_width_right": num(c.cell_width_right),
        "intensity": num(c.intensity),
        "intensity_err": num(c.intensity_err),
        "intensity_sq": num(c.intensity_sq.0),
        "intensity_sq_err": num(c.intensity_sq.1),
        "symmetry": num(c.symmetry),
        "side_flow_left": c.side_flow_left.as_str(),
        "side_flow_right": c.side_flow_right.as_str(),
        "side_velocity": num(c.side_velocity.0),
        "side_velocity_err": num(c.side_velocity.1),
        "roll_centres": c.roll_centres.iter().map(|&(x, y)| json!([x, y])).collect::<Vec<_>>(),
        "t_max_over_v0sq": num(f.t_max() / f.v0_sq),
        "nu_min": num(nu_min),
        "nu_max": num(nu_max),
        "relative_error": num(f.relative_error()),
        "span": f.span,
    })
}

/// The maps of a `fields.json` read back (the inverse of [`fields_json`] for what the
/// file holds: ν, u, T, the samples, the errors, validity and the cells' areas; the
/// number of disks per cell is rebuilt from ν and the area, and the batches, which the
/// file does not hold, are left empty). `Err` names what is missing or malformed.
pub fn fields_from_json(v: &Value) -> Result<Fields, String> {
    let size = |k: &str| {
        v[k].as_u64()
            .map(|n| n as usize)
            .ok_or_else(|| format!("no `{k}`"))
    };
    let number = |k: &str| v[k].as_f64().ok_or_else(|| format!("no `{k}`"));
    let (nx, ny) = (size("nx")?, size("ny")?);
    let list = |k: &str| -> Result<Vec<f64>, String> {
        v[k].as_array()
            .ok_or_else(|| format!("no `{k}`"))?
            .iter()
            .map(|x| x.as_f64().ok_or_else(|| format!("`{k}`: not a number")))
            .collect()
    };
    let grid = |k: &str| -> Result<Vec<f64>, String> {
        let rows = v[k].as_array().ok_or_else(|| format!("no `{k}`"))?;
        if rows.len() != ny {
            return Err(format!("`{k}`: {} rows, not ny = {ny}", rows.len()));
        }
        let mut out = Vec::with_capacity(nx * ny);
        for row in rows {
            let row = row
                .as_array()
                .ok_or_else(|| format!("`{k}`: a row is not a list"))?;
            if row.len() != nx {
                return Err(format!(
                    "`{k}`: a row of {} cells, not nx = {nx}",
                    row.len()
                ));
            }
            out.extend(row.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)));
        }
        Ok(out)
    };
    let cell = number("cell")?;
    let x = list("x")?;
    let nu = grid("nu")?;
    let area = grid("area")?;
    let number_per_cell = nu
        .iter()
        .zip(&area)
        .map(|(&n, &a)| {
            if n.is_finite() {
                n * a / std::f64::consts::FRAC_PI_4
            } else {
                0.0
            }
        })
        .collect();
    Ok(Fields {
        nx,
        ny,
        cell,
        x0: x.first().map_or(0.0, |x0| x0 - 0.5 * cell),
        x,
        y: list("y")?,
        nu,
        ux: grid("ux")?,
        uy: grid("uy")?,
        temperature: grid("T")?,
        samples: grid("samples")?,
        stderr_t: grid("stderr_T")?,
        stderr_u: grid("stderr_u")?,
        stderr_nu: grid("stderr_nu")?,
        valid: grid("valid")?.iter().map(|&c| c > 0.5).collect(),
        open_area: grid("open_area")?,
        area,
        number: number_per_cell,
        span: number("span")?,
        v0_sq: number("v0_sq")?,
        dt: number("dt")?,
        ..Fields::default()
    })
}
