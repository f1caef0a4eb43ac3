//! Converged reference flows for measuring the time to picture: `grainbox bench picture`
//! writes them (`reference-<case>.json`), the browser benchmark hands one to the page
//! (`window.grainbox.reference(json)`), and the app then reports the correlation of its
//! own flow with it ([`grainbox_measure::picture::velocity_correlation`]).
//!
//! The JSON holds what the correlation and the intensity criterion need: the grid (`nx`,
//! `ny`, `cell`, `x0`, cell centres `x`, `y`), row-major flat arrays (row 0 at the base)
//! `ux`, `uy` (mm/s), `number` (mean disks per cell), `valid` (0/1), and the convection
//! intensity with its standard error (mm/s) and the averaged span (s).

use serde::{Deserialize, Serialize};

use grainbox_measure::analysis::Convection;
use grainbox_measure::fields::Fields;

/// A reference flow, as written to and read from JSON.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    /// What it is the reference of (e.g. `experiment`, `alpha_w=1`).
    pub name: String,
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// Cell side, mm.
    pub cell: f64,
    /// Left edge of the grid, mm.
    pub x0: f64,
    /// Column centres, mm.
    pub x: Vec<f64>,
    /// Row centres, mm.
    pub y: Vec<f64>,
    /// Mean velocity, x, mm/s (NaN is written as null: invalid cells).
    pub ux: Vec<Option<f64>>,
    /// Mean velocity, y, mm/s.
    pub uy: Vec<Option<f64>>,
    /// Mean number of disk centres per cell.
    pub number: Vec<f64>,
    /// Whether u is measured in the cell.
    pub valid: Vec<bool>,
    /// Convection intensity, mm/s.
    pub intensity: f64,
    /// Its standard error, mm/s.
    pub intensity_err: f64,
    /// Simulated time averaged, s.
    pub span: f64,
}

/// `Some(v)` for a finite `v`.
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

impl Reference {
    /// The reference made of converged `fields` and their analysis.
    pub fn new(name: &str, fields: &Fields, convection: &Convection) -> Self {
        Self {
            name: name.to_owned(),
            nx: fields.nx,
            ny: fields.ny,
            cell: fields.cell,
            x0: fields.x0,
            x: fields.x.clone(),
            y: fields.y.clone(),
            ux: fields.ux.iter().map(|&v| finite(v)).collect(),
            uy: fields.uy.iter().map(|&v| finite(v)).collect(),
            number: fields.number.clone(),
            valid: fields.valid.clone(),
            intensity: convection.intensity,
            intensity_err: convection.intensity_err,
            span: fields.span,
        }
    }

    /// Reads a reference from its JSON, checking that the arrays fit the grid.
    pub fn from_json(text: &str) -> Result<Self, String> {
        let r: Self = serde_json::from_str(text).map_err(|e| format!("not a reference: {e}"))?;
        let cells = r.nx * r.ny;
        let sizes = [r.ux.len(), r.uy.len(), r.number.len(), r.valid.len()];
        if r.nx == 0 || r.ny == 0 || sizes.iter().any(|&s| s != cells) {
            return Err(format!(
                "reference '{}': arrays of {sizes:?} for a {}×{} grid",
                r.name, r.nx, r.ny
            ));
        }
        if r.x.len() != r.nx || r.y.len() != r.ny || r.cell.is_nan() || r.cell <= 0.0 {
            return Err(format!("reference '{}': bad grid", r.name));
        }
        Ok(r)
    }

    /// The reference as fields (only the grid, u, the numbers and validity are set), for
    /// [`grainbox_measure::picture::velocity_correlation`].
    pub fn fields(&self) -> Fields {
        let nan = |v: &[Option<f64>]| v.iter().map(|x| x.unwrap_or(f64::NAN)).collect();
        Fields {
            nx: self.nx,
            ny: self.ny,
            cell: self.cell,
            x0: self.x0,
            x: self.x.clone(),
            y: self.y.clone(),
            ux: nan(&self.ux),
            uy: nan(&self.uy),
            number: self.number.clone(),
            valid: self.valid.clone(),
            span: self.span,
            ..Fields::default()
        }
    }
}
