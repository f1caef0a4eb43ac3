//! `width_vs_v0sq.png`: roll width (mm, ± jackknife error) against v0² (mm²/s²), one line
//! per g_eff, from the members' summary.json. Members without a significant roll are left
//! out.

use std::path::Path;

use super::merge::Found;
use crate::app::maps::format_value;
use crate::cli::CliError;
use crate::cli::plot::{Chart, Series, linear};

/// The member's roll width and its error, mm (NaN where there is no roll).
fn width(m: &Found) -> (f64, f64) {
    let c = &m.summary["convection"];
    let get = |k: &str| c[k].as_f64().unwrap_or(f64::NAN);
    (get("cell_width"), get("cell_width_err"))
}

/// Draws width_vs_v0sq.png at `path` from `members`.
pub fn plot_widths(path: &Path, members: &[Found]) -> Result<(), CliError> {
    let same = |a: f64, b: f64| (a - b).abs() < 1e-9 * b.abs().max(1.0);
    let mut gs: Vec<f64> = members.iter().map(|m| m.params.g_eff()).collect();
    gs.sort_by(f64::total_cmp);
    gs.dedup_by(|a, b| same(*a, *b));
    let series: Vec<Series> = gs
        .iter()
        .map(|&g| {
            let of_g: Vec<&Found> = members
                .iter()
                .filter(|m| same(m.params.g_eff(), g))
                .filter(|m| width(m).0.is_finite())
                .collect();
            Series {
                label: format!("g_eff = {} mm/s²", format_value(g)),
                points: of_g
                    .iter()
                    .map(|m| (m.params.v0_sq(), width(m).0))
                    .collect(),
                errors: of_g.iter().map(|m| width(m).1).collect(),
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
