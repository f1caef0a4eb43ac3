//! Fig. 2 of the paper: the experiment's fields with straight (A) and inclined (B) side
//! walls — velocity on top, temperature and packing fraction below, on the paper's colour
//! scales (T from black at 0 to red at T_max; ν from black at 0.05 % to yellow at
//! 0.5 %) — and its claims: two rolls in A, one in B, T_max/(m v0²) = 0.08 (A) and 0.15
//! (B).

use std::io::Write as _;

use super::claims::{Claim, Verdict, number};
use super::estimate::Estimate;
use super::layout::{Tile, compose};
use super::members::{Outcome, of_point};
use super::{FigureArgs, Output};
use crate::app::maps::{MapKind, format_value};
use crate::cli::CliError;
use crate::cli::fields_out::fields_from_json;
use crate::cli::maps_png::paper_map;
use grainbox_core::SimParams;
use grainbox_core::geometry::BoxGeometry;
use grainbox_measure::fields::Fields;

/// The paper's T_max/(m v0²): A (straight walls), B (inclined walls).
pub const T_MAX: [f64; 2] = [0.08, 0.15];
/// The paper's ν range of both panels: 0.05 % to 0.5 %.
pub const NU_RANGE: (f64, f64) = (0.0005, 0.005);
/// How far a number read off the paper's colour bars may be from grainbox's and still
/// agree: a fraction of the paper's value (beyond the measurement's 2 standard errors).
pub const READ_OFF: f64 = 0.25;

/// The two panels' scenes.
const SCENES: [(&str, &str); 2] = [("A", "experiment"), ("B", "inclined-walls")];

/// The figure's points: A (`experiment`) and B (`inclined-walls`), with the `--set`s.
pub fn points(args: &FigureArgs) -> Result<Vec<(String, SimParams)>, CliError> {
    SCENES
        .iter()
        .map(|&(panel, scene)| {
            let s = grainbox_core::scenes::find(scene)
                .ok_or_else(|| CliError::Io(format!("the built-in scene {scene} is missing")))?;
            Ok((panel.to_owned(), args.resolve(args.base(s.params)?)?))
        })
        .collect()
}

/// A run's fields, read back from its fields.json.
fn fields(o: &Outcome) -> Result<Fields, CliError> {
    let path = o.dir.join("fields.json");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| CliError::Io(format!("cannot read {}: {e}", path.display())))?;
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| CliError::Io(format!("{}: not JSON: {e}", path.display())))?;
    fields_from_json(&v).map_err(|e| CliError::Io(format!("{}: {e}", path.display())))
}

/// T_max/v0² of a run's fields and its standard error (that of the hottest reliable
/// cell).
fn t_max(f: &Fields) -> (f64, f64) {
    let hottest = (0..f.temperature.len())
        .filter(|&c| f.reliable(c) && f.temperature[c].is_finite())
        .max_by(|&a, &b| f.temperature[a].total_cmp(&f.temperature[b]));
    match hottest {
        Some(c) if f.v0_sq > 0.0 => (f.temperature[c] / f.v0_sq, f.stderr_t[c] / f.v0_sq),
        _ => (f64::NAN, f64::NAN),
    }
}

/// What one panel measured.
struct Panel {
    params: SimParams,
    runs: usize,
    two_rolls_down: usize,
    one_roll: usize,
    t_max: Estimate,
    nu_max: Estimate,
    nu_min: Estimate,
    symmetry: Estimate,
}

/// Draws fig2.png, writes fig2.csv and returns the claims.
pub fn finish(out: &Output, outcomes: &[Outcome]) -> Result<Vec<Claim>, CliError> {
    let mut panels = Vec::new();
    let mut tiles = Vec::new();
    let mut maps = Vec::new();
    for (k, (name, scene)) in SCENES.iter().enumerate() {
        let runs = of_point(outcomes, k);
        let Some(first) = runs.first() else { continue };
        let mut t = Vec::new();
        for o in &runs {
            t.push(t_max(&fields(o)?));
        }
        let p = Panel {
            params: first.member.params,
            runs: runs.len(),
            two_rolls_down: runs
                .iter()
                .filter(|o| o.cells() == 2 && o.conv_word("side_flow") == "down")
                .count(),
            one_roll: runs.iter().filter(|o| o.cells() == 1).count(),
            t_max: Estimate::of_runs(&t),
            nu_max: Estimate::of_runs(
                &runs
                    .iter()
                    .map(|o| (o.conv("nu_max"), f64::NAN))
                    .collect::<Vec<_>>(),
            ),
            nu_min: Estimate::of_runs(
                &runs
                    .iter()
                    .map(|o| (o.conv("nu_min"), f64::NAN))
                    .collect::<Vec<_>>(),
            ),
            symmetry: Estimate::of_runs(
                &runs
                    .iter()
                    .map(|o| (o.conv("symmetry"), f64::NAN))
                    .collect::<Vec<_>>(),
            ),
        };
        tiles.push(Tile {
            image: first.dir.join("velocity.png"),
            caption: format!("{name} ({scene}): {} rolls", first.cells()),
        });
        let f = fields(first)?;
        let geom = BoxGeometry::new(&p.params);
        let (tm, _) = t_max(&f);
        let tp = out.dir.join(format!("fig2_{name}_temperature.png"));
        paper_map(
            &tp,
            &f,
            &geom,
            MapKind::Temperature,
            &format!("{name}: T / v0², black at 0, red at T_max"),
            (0.0, if tm > 0.0 { tm } else { 1.0 }),
        )?;
        let np = out.dir.join(format!("fig2_{name}_density.png"));
        paper_map(
            &np,
            &f,
            &geom,
            MapKind::Density,
            &format!("{name}: ν, black at 0.05 %, yellow at 0.5 %"),
            NU_RANGE,
        )?;
        maps.push((
            Tile {
                image: tp,
                caption: format!(
                    "{name}: T_max/v0² = {} (paper {})",
                    format_value(tm),
                    T_MAX[k]
                ),
            },
            Tile {
                image: np,
                caption: format!("{name}: ν on the paper's scale"),
            },
        ));
        panels.push(p);
    }
    let mut all = tiles;
    for (t, _) in &maps {
        all.push(Tile {
            image: t.image.clone(),
            caption: t.caption.clone(),
        });
    }
    for (_, n) in maps {
        all.push(n);
    }
    out.placed(
        "fig2.png",
        compose(
            &out.dir.join("fig2.png"),
            "Fig. 2: the experiment, straight (A) and inclined (B) side walls",
            "top: mean flow and stream function; middle: temperature; bottom: packing fraction (the paper's scales); first seed",
            &all,
            2,
        )?,
    )?;
    let mut csv = std::io::BufWriter::new(std::fs::File::create(out.dir.join("fig2.csv"))?);
    writeln!(
        csv,
        "panel,scene,runs,runs_two_rolls_sinking_at_walls,runs_one_roll,symmetry,t_max_over_v0sq,t_max_se,nu_min,nu_max,nu_max_se"
    )?;
    for (k, p) in panels.iter().enumerate() {
        writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{},{},{}",
            SCENES[k].0,
            SCENES[k].1,
            p.runs,
            p.two_rolls_down,
            p.one_roll,
            number(p.symmetry.value),
            number(p.t_max.value),
            number(p.t_max.se),
            number(p.nu_min.value),
            number(p.nu_max.value),
            number(p.nu_max.se)
        )?;
    }
    csv.flush()?;
    Ok(claims(&panels))
}

/// Whether `e` agrees with the paper's `paper` value: within 2 standard errors plus the
/// read-off tolerance ([`READ_OFF`]), or beyond both.
fn agrees(e: Estimate, paper: f64) -> Verdict {
    let tol = READ_OFF * paper;
    let two = if e.se.is_finite() { 2.0 * e.se } else { 0.0 };
    let off = (e.value - paper).abs();
    if !off.is_finite() {
        Verdict::Undecided
    } else if off <= tol + two && e.se.is_finite() {
        Verdict::Holds
    } else if off > tol + two {
        Verdict::Fails
    } else {
        Verdict::Undecided
    }
}

fn count_verdict(k: usize, n: usize) -> Verdict {
    if n > 0 && k == n {
        Verdict::Holds
    } else if k == 0 {
        Verdict::Fails
    } else {
        Verdict::Undecided
    }
}

fn claims(panels: &[Panel]) -> Vec<Claim> {
    let mut out = Vec::new();
    if let Some(a) = panels.first() {
        out.push(Claim {
            figure: "fig2",
            claim: "A (straight walls): two convection rolls, the gas sinking along the walls"
                .into(),
            quantity: format!(
                "runs with two rolls and down-flow at both walls, of {}",
                a.runs
            ),
            measured: Estimate {
                value: a.two_rolls_down as f64,
                se: 0.0,
                runs: a.runs,
            },
            verdict: count_verdict(a.two_rolls_down, a.runs),
            basis: "the convection analysis: two significant ψ regions, side flow down".into(),
        });
    }
    if let Some(b) = panels.get(1) {
        out.push(Claim {
            figure: "fig2",
            claim: "B (walls inclined 12°): a single convection roll".into(),
            quantity: format!(
                "runs with one roll, of {} (mean symmetry {}: −1 is one roll)",
                b.runs,
                format_value(b.symmetry.value)
            ),
            measured: Estimate {
                value: b.one_roll as f64,
                se: 0.0,
                runs: b.runs,
            },
            verdict: count_verdict(b.one_roll, b.runs),
            basis: "the convection analysis counts one significant ψ region".into(),
        });
    }
    for (k, p) in panels.iter().enumerate() {
        let name = SCENES[k].0;
        out.push(Claim {
            figure: "fig2",
            claim: format!("{name}: T_max/(m v0²) = {}", T_MAX[k]),
            quantity: "T/v0² of the hottest reliable cell".into(),
            measured: p.t_max,
            verdict: agrees(p.t_max, T_MAX[k]),
            basis: format!(
                "agrees within 2 standard errors + {} % of the paper's value",
                READ_OFF * 100.0
            ),
        });
        out.push(Claim {
            figure: "fig2",
            claim: format!("{name}: ν up to 0.5 %"),
            quantity: "the largest ν of a reliable cell".into(),
            measured: p.nu_max,
            verdict: agrees(p.nu_max, NU_RANGE.1),
            basis: format!(
                "agrees within 2 standard errors + {} % of the paper's value",
                READ_OFF * 100.0
            ),
        });
    }
    if let [a, b] = panels {
        let d = b.t_max.minus(a.t_max);
        out.push(Claim {
            figure: "fig2",
            claim:
                "T_max/(m v0²) is higher with inclined walls (0.15) than with straight ones (0.08)"
                    .into(),
            quantity: "T_max/v0² of B minus that of A".into(),
            measured: d,
            verdict: Verdict::positive(d),
            basis: format!("{:.1} standard errors", d.sigmas()),
        });
    }
    out
}
