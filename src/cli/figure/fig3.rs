//! Fig. 3 of the paper: the velocity fields of four boxes of different width Lx with the
//! same layers at rest, N·σ/Lx = 2.78 (Lx = 180, 360, 720, 1440 mm with N = 500 … 4000),
//! and its claim that the roll width does not depend on Lx.

use std::io::Write as _;

use super::claims::{Claim, Verdict, number};
use super::estimate::{Estimate, slope};
use super::layout::{Tile, compose};
use super::members::{Outcome, of_point};
use super::{FigureArgs, Output, reject};
use crate::app::maps::format_value;
use crate::cli::CliError;
use crate::cli::plot::{Chart, Series, linear};
use grainbox_core::{ParamKey, SimParams};

/// The paper's box widths, mm.
pub const LX: [f64; 4] = [180.0, 360.0, 720.0, 1440.0];
/// The paper's layers at rest, N·σ/Lx (N = 1000 in 360 mm).
pub const LAYERS: f64 = 1000.0 / 360.0;
/// The claim's tolerance: the width "does not depend on Lx" when it changes by less
/// than this fraction of its mean over the whole range of Lx (at 2 standard errors).
pub const CONSTANT_WITHIN: f64 = 0.10;

/// The figure's points: one box per width, labelled `lx=…`.
pub fn points(args: &FigureArgs) -> Result<Vec<(String, SimParams)>, CliError> {
    reject(
        args,
        &[ParamKey::Lx, ParamKey::N],
        "fig3 sets lx and n itself: use --lx and --layers",
    )?;
    let base = args.base(SimParams::default())?;
    let layers = args.layers.unwrap_or(LAYERS);
    let lxs = args.lx.clone().unwrap_or_else(|| LX.to_vec());
    lxs.iter()
        .map(|&lx| {
            let n = (layers * lx).round() as usize;
            let p = args.resolve(SimParams { lx, n, ..base })?;
            Ok((format!("lx={lx}"), p))
        })
        .collect()
}

/// Draws fig3.png (the four velocity fields), fig3_width.png (width against Lx), writes
/// fig3.csv, and returns the claims.
pub fn finish(out: &Output, outcomes: &[Outcome], npoints: usize) -> Result<Vec<Claim>, CliError> {
    let mut rows = Vec::new();
    for k in 0..npoints {
        let runs = of_point(outcomes, k);
        let Some(first) = runs.first() else { continue };
        let p = first.member.params;
        let width = Estimate::of_runs(&runs.iter().map(|o| o.width()).collect::<Vec<_>>());
        let intensity = Estimate::of_runs(&runs.iter().map(|o| o.intensity()).collect::<Vec<_>>());
        let rolls = runs.iter().filter(|o| o.cells() == 2).count();
        rows.push((
            p,
            width,
            intensity,
            rolls,
            runs.len(),
            first.dir.join("velocity.png"),
        ));
    }
    let mut csv = std::io::BufWriter::new(std::fs::File::create(out.dir.join("fig3.csv"))?);
    writeln!(
        csv,
        "lx,n,layers,g_eff,v0_sq,alpha,alpha_w,runs,runs_with_two_rolls,width,width_se,intensity,intensity_se"
    )?;
    for (p, w, i, rolls, n, _) in &rows {
        writeln!(
            csv,
            "{},{},{},{},{},{},{},{n},{rolls},{},{},{},{}",
            p.lx,
            p.n,
            p.layers(),
            p.g_eff(),
            p.v0_sq(),
            p.alpha,
            p.alpha_w,
            number(w.value),
            number(w.se),
            number(i.value),
            number(i.se)
        )?;
    }
    csv.flush()?;
    let tiles: Vec<Tile> = rows
        .iter()
        .map(|(p, w, _, rolls, n, img)| Tile {
            image: img.clone(),
            caption: format!(
                "Lx = {} mm (N = {}): {}, two rolls in {rolls} of {n} runs",
                format_value(p.lx),
                p.n,
                if w.value.is_finite() {
                    format!(
                        "roll width {} ± {} mm",
                        format_value(w.value),
                        format_value(w.se)
                    )
                } else {
                    "no rolls".to_owned()
                }
            ),
        })
        .collect();
    let p0 = rows.first().map(|r| r.0).unwrap_or_default();
    let subtitle = format!(
        "N·σ/Lx = {}, g_eff = {} mm/s², v0² = {} mm²/s², α = {}, α_w = {}; fields of the first seed",
        format_value(p0.layers()),
        format_value(p0.g_eff()),
        format_value(p0.v0_sq()),
        p0.alpha,
        p0.alpha_w
    );
    out.placed(
        "fig3.png",
        compose(
            &out.dir.join("fig3.png"),
            "Fig. 3: boxes of different width, the same layers at rest",
            &subtitle,
            &tiles,
            2,
        )?,
    )?;
    let series = [Series {
        label: "roll width (wall to roll centre)".into(),
        points: rows
            .iter()
            .filter(|r| r.1.value.is_finite())
            .map(|r| (r.0.lx, r.1.value))
            .collect(),
        errors: rows
            .iter()
            .filter(|r| r.1.value.is_finite())
            .map(|r| r.1.se)
            .collect(),
    }];
    linear(
        &out.dir.join("fig3_width.png"),
        &Chart {
            title: "Roll width against the box width",
            x_label: "Lx (mm)",
            y_label: "roll width (mm), ± standard error",
            series: &series,
            empty: "no box has significant rolls: nothing to plot",
        },
    )?;
    Ok(claims(
        &rows
            .iter()
            .map(|r| (r.0.lx, r.1, r.3, r.4))
            .collect::<Vec<_>>(),
    ))
}

/// The claims of Fig. 3 from (Lx, width, runs with two rolls, runs) per box.
pub fn claims(rows: &[(f64, Estimate, usize, usize)]) -> Vec<Claim> {
    let mut out = Vec::new();
    let boxes_with_rolls = rows.iter().filter(|r| r.2 == r.3 && r.3 > 0).count();
    out.push(Claim {
        figure: "fig3",
        claim: "every box shows two convection rolls".into(),
        quantity: format!("boxes in which every run has two rolls, of {}", rows.len()),
        measured: Estimate {
            value: boxes_with_rolls as f64,
            se: 0.0,
            runs: rows.len(),
        },
        verdict: if boxes_with_rolls == rows.len() {
            Verdict::Holds
        } else {
            Verdict::Fails
        },
        basis: "the convection analysis counts two significant ψ regions".into(),
    });
    for (lx, w, _, _) in rows {
        out.push(Claim {
            figure: "fig3",
            claim: format!("(the roll width at Lx = {} mm)", format_value(*lx)),
            quantity: "roll width: wall to roll centre, mm".into(),
            measured: *w,
            verdict: Verdict::Measured,
            basis: "mean over seeds".into(),
        });
    }
    let pts: Vec<(f64, Estimate)> = rows.iter().map(|r| (r.0, r.1)).collect();
    let (b, se) = slope(&pts);
    let finite: Vec<f64> = pts
        .iter()
        .map(|p| p.1.value)
        .filter(|v| v.is_finite())
        .collect();
    let mean = finite.iter().sum::<f64>() / finite.len().max(1) as f64;
    let span = pts.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max)
        - pts.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let change = Estimate {
        value: b * span / mean,
        se: se * span / mean,
        runs: finite.len(),
    };
    let tol = CONSTANT_WITHIN;
    let two = 2.0 * change.se;
    let verdict = if !change.value.is_finite() || finite.len() < rows.len() {
        Verdict::Fails
    } else if change.value.abs() + two <= tol {
        Verdict::Holds
    } else if change.value.abs() - two > tol {
        Verdict::Fails
    } else {
        Verdict::Undecided
    };
    out.push(Claim {
        figure: "fig3",
        claim: "the roll width does not depend on Lx".into(),
        quantity: format!(
            "change of the width over Lx = {}…{} mm from a weighted straight-line fit, as a fraction of the mean width ({} mm)",
            format_value(pts.first().map_or(f64::NAN, |p| p.0)),
            format_value(pts.last().map_or(f64::NAN, |p| p.0)),
            format_value(mean)
        ),
        measured: change,
        verdict,
        basis: format!(
            "slope {} ± {} (mm per mm of Lx); holds when |change| + 2σ ≤ {tol}, fails when |change| − 2σ > {tol} or a box has no rolls",
            format_value(b),
            format_value(se)
        ),
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(widths: &[f64], se: f64) -> Vec<(f64, Estimate, usize, usize)> {
        LX.iter()
            .zip(widths)
            .map(|(&lx, &w)| {
                (
                    lx,
                    Estimate {
                        value: w,
                        se,
                        runs: 2,
                    },
                    2,
                    2,
                )
            })
            .collect()
    }

    fn verdict(rows: &[(f64, Estimate, usize, usize)]) -> Verdict {
        let c = claims(rows);
        c.iter()
            .find(|c| c.claim.contains("does not depend"))
            .expect("the claim")
            .verdict
    }

    #[test]
    fn a_constant_width_holds_and_a_growing_one_fails() {
        assert_eq!(
            verdict(&rows(&[30.0, 30.5, 29.8, 30.2], 0.5)),
            Verdict::Holds
        );
        // grainbox at the paper's g_eff = 350: 87 / 132 / 191 mm, growing with Lx.
        assert_eq!(
            verdict(&rows(&[60.0, 87.0, 132.0, 191.0], 5.0)),
            Verdict::Fails
        );
        // So noisy that it cannot tell.
        assert_eq!(
            verdict(&rows(&[30.0, 36.0, 28.0, 33.0], 8.0)),
            Verdict::Undecided
        );
    }

    #[test]
    fn a_box_without_rolls_fails_both_claims() {
        let mut r = rows(&[30.0, 30.0, 30.0, 30.0], 0.5);
        r[0] = (180.0, Estimate::NONE, 0, 2);
        let c = claims(&r);
        assert_eq!(c[0].verdict, Verdict::Fails, "{c:?}");
        assert_eq!(verdict(&r), Verdict::Fails);
    }
}
