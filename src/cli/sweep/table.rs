//! `sweep.csv`: one row per member (parameters and convection metrics), read from the
//! members' member.json and summary.json, so a merge of directories from many machines and
//! a sweep on one write the same file.

use std::io::Write as _;
use std::path::Path;

use grainbox_core::{ParamKey, SimParams};
use serde_json::Value;

use super::merge::Found;
use crate::cli::CliError;

/// The parameters sweep.csv lists, resolved, by their names in the table: those before
/// the derived `v0_sq` column and those after it.
const CSV_KEYS: ([ParamKey; 4], [ParamKey; 3]) = (
    [ParamKey::N, ParamKey::Lx, ParamKey::Ly, ParamKey::GEff],
    [ParamKey::Freq, ParamKey::Alpha, ParamKey::AlphaW],
);

/// The header of sweep.csv.
pub fn header() -> String {
    format!(
        "index,label,seed,{},v0_sq,{},span,wall_s,cells,side_flow,\
         cell_width,cell_width_err,cell_width_left,cell_width_right,intensity,intensity_err,\
         symmetry,side_velocity,side_velocity_err,t_max_over_v0sq,nu_min,nu_max,relative_error",
        names(&CSV_KEYS.0),
        names(&CSV_KEYS.1)
    )
}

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

/// A number of summary.json as the CSV writes it: as Rust prints the f64 (summary.json
/// writes NaN and ±∞ as null, read back as NaN).
fn number(v: &Value) -> String {
    v.as_f64().unwrap_or(f64::NAN).to_string()
}

/// Writes sweep.csv at `path`: the header, then one row per member of `members` (in
/// their order).
pub fn write_csv(path: &Path, members: &[Found]) -> Result<(), CliError> {
    let mut csv = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(csv, "{}", header())?;
    for m in members {
        let c = &m.summary["convection"];
        let wall = m.summary["wall_time_s"].as_f64().unwrap_or(f64::NAN);
        let mut cells: Vec<String> = vec![
            m.info.index.to_string(),
            m.info.label.clone(),
            m.info.seed.to_string(),
            values(&m.params, &CSV_KEYS.0),
            m.params.v0_sq().to_string(),
            values(&m.params, &CSV_KEYS.1),
            number(&c["span"]),
            format!("{wall:.1}"),
            c["cells"]
                .as_u64()
                .map_or_else(String::new, |n| n.to_string()),
            c["side_flow"].as_str().unwrap_or("").to_owned(),
        ];
        for key in [
            "cell_width",
            "cell_width_err",
            "cell_width_left",
            "cell_width_right",
            "intensity",
            "intensity_err",
            "symmetry",
            "side_velocity",
            "side_velocity_err",
            "t_max_over_v0sq",
            "nu_min",
            "nu_max",
            "relative_error",
        ] {
            cells.push(number(&c[key]));
        }
        writeln!(csv, "{}", cells.join(","))?;
    }
    csv.flush()?;
    Ok(())
}
