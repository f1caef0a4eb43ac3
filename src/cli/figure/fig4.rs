//! Fig. 4 of the paper: the roll width against the driving strength v0² for several
//! g_eff (Lx = 720 mm, N = 2000), and its claims: the width grows with v0², more slowly
//! at high v0²; it falls with g_eff at low v0² and is non-monotonic in g_eff at high v0².

use std::io::Write as _;

use super::claims::{Claim, Verdict, number};
use super::estimate::Estimate;
use super::members::{Outcome, of_point};
use super::{FigureArgs, Output, reject};
use crate::app::maps::format_value;
use crate::cli::CliError;
use crate::cli::plot::{Chart, Series, linear};
use grainbox_core::params::Gravity;
use grainbox_core::{ParamKey, SimParams};

/// g_eff of the quick figure, mm/s².
pub const G_QUICK: [f64; 3] = [150.0, 350.0, 1000.0];
/// g_eff of the full figure, mm/s².
pub const G_FULL: [f64; 5] = [100.0, 150.0, 250.0, 350.0, 1000.0];
/// v0² of the quick figure, mm²/s².
pub const V0SQ_QUICK: [f64; 5] = [2.0e4, 5.0e4, 1.0e5, 1.5e5, 2.5e5];
/// v0² of the full figure, mm²/s².
pub const V0SQ_FULL: [f64; 7] = [2.0e4, 5.0e4, 1.0e5, 1.5e5, 2.5e5, 4.0e5, 8.0e5];

/// The figure's points: g_eff outer, v0² inner, labelled `g=…_v0sq=…`; v0² is set by
/// the frequency at the given amplitude, f = √(2 v0²)/(2π A).
pub fn points(args: &FigureArgs) -> Result<(Vec<(String, SimParams)>, usize), CliError> {
    reject(
        args,
        &[ParamKey::GEff, ParamKey::Tilt, ParamKey::Freq],
        "fig4 sets g_eff and the frequency itself: use --g and --v0sq",
    )?;
    let base = args.base(SimParams {
        lx: 720.0,
        n: 2000,
        ..SimParams::default()
    })?;
    let gs = args.g.clone().unwrap_or_else(|| {
        if args.quick {
            G_QUICK.to_vec()
        } else {
            G_FULL.to_vec()
        }
    });
    let vs = args.v0sq.clone().unwrap_or_else(|| {
        if args.quick {
            V0SQ_QUICK.to_vec()
        } else {
            V0SQ_FULL.to_vec()
        }
    });
    let mut out = Vec::new();
    for &g in &gs {
        for &v in &vs {
            let freq = (2.0 * v).sqrt() / (2.0 * std::f64::consts::PI * base.amp);
            let p = args.resolve(SimParams {
                gravity: Gravity::Fixed(g),
                freq,
                ..base
            })?;
            out.push((format!("g={g}_v0sq={v}"), p));
        }
    }
    Ok((out, vs.len()))
}

/// One point of the figure.
#[derive(Clone, Copy, Debug)]
pub struct Point {
    /// g_eff, mm/s².
    pub g: f64,
    /// v0², mm²/s².
    pub v0sq: f64,
    /// Roll width, mm (grainbox's definition: where ⟨u_y⟩ changes sign).
    pub width: Estimate,
    /// Roll width by the roll centres, mm (wall to the extremum of ψ).
    pub centre: Estimate,
    /// Runs with two rolls, and runs.
    pub rolls: (usize, usize),
}

/// Draws fig4.png, writes fig4.csv and returns the claims.
pub fn finish(
    out: &Output,
    outcomes: &[Outcome],
    npoints: usize,
    per_g: usize,
) -> Result<Vec<Claim>, CliError> {
    let mut pts = Vec::new();
    for k in 0..npoints {
        let runs = of_point(outcomes, k);
        let Some(first) = runs.first() else { continue };
        let p = first.member.params;
        pts.push(Point {
            g: p.g_eff(),
            v0sq: p.v0_sq(),
            width: Estimate::of_runs(&runs.iter().map(|o| o.width()).collect::<Vec<_>>()),
            centre: Estimate::of_runs(&runs.iter().map(|o| o.centre_width()).collect::<Vec<_>>()),
            rolls: (runs.iter().filter(|o| o.cells() == 2).count(), runs.len()),
        });
    }
    let mut csv = std::io::BufWriter::new(std::fs::File::create(out.dir.join("fig4.csv"))?);
    writeln!(
        csv,
        "g_eff,v0_sq,runs,runs_with_two_rolls,width,width_se,centre_width,centre_width_se"
    )?;
    for p in &pts {
        // v0² comes back from the frequency with round-off: 9 significant digits.
        let v0sq = format!("{:.8e}", p.v0sq).parse::<f64>().unwrap_or(p.v0sq);
        writeln!(
            csv,
            "{},{v0sq},{},{},{},{},{},{}",
            p.g,
            p.rolls.1,
            p.rolls.0,
            number(p.width.value),
            number(p.width.se),
            number(p.centre.value),
            number(p.centre.se)
        )?;
    }
    csv.flush()?;
    let lines: Vec<&[Point]> = pts.chunks(per_g.max(1)).collect();
    let series: Vec<Series> = lines
        .iter()
        .map(|line| {
            let ok: Vec<&Point> = line.iter().filter(|p| p.width.value.is_finite()).collect();
            Series {
                label: format!("g_eff = {} mm/s²", format_value(line[0].g)),
                points: ok.iter().map(|p| (p.v0sq, p.width.value)).collect(),
                errors: ok.iter().map(|p| p.width.se).collect(),
            }
        })
        .collect();
    linear(
        &out.dir.join("fig4.png"),
        &Chart {
            title: "Fig. 4: roll width against v0² (Lx = 720 mm, N = 2000)",
            x_label: "v0² (mm²/s²)",
            y_label: "roll width (mm), ± standard error",
            series: &series,
            empty: "no member has a significant roll: nothing to plot",
        },
    )?;
    Ok(claims(&lines))
}

/// The claims of Fig. 4 from its lines (one per g_eff, points in v0² order).
pub fn claims(lines: &[&[Point]]) -> Vec<Claim> {
    let mut out = Vec::new();
    let mut grow = Vec::new();
    let mut slow = Vec::new();
    for line in lines {
        let (Some(a), Some(z)) = (line.first(), line.last()) else {
            continue;
        };
        let d = z.width.minus(a.width);
        let v = Verdict::positive(d);
        grow.push(v);
        out.push(Claim {
            figure: "fig4",
            claim: format!(
                "at g_eff = {} mm/s² the width grows with v0²",
                format_value(a.g)
            ),
            quantity: format!(
                "width at v0² = {} minus width at v0² = {}, mm",
                format_value(z.v0sq),
                format_value(a.v0sq)
            ),
            measured: d,
            verdict: v,
            basis: format!("{:.1} standard errors (decisive beyond 2)", d.sigmas()),
        });
        if line.len() >= 4 {
            let rate = |p: &Point, q: &Point| {
                let e = q.width.minus(p.width);
                let dv = q.v0sq - p.v0sq;
                Estimate {
                    value: e.value / dv,
                    se: e.se / dv,
                    runs: e.runs,
                }
            };
            let n = line.len();
            let d = rate(&line[0], &line[1]).minus(rate(&line[n - 2], &line[n - 1]));
            let v = Verdict::positive(d);
            slow.push(v);
            out.push(Claim {
                figure: "fig4",
                claim: format!("at g_eff = {} mm/s² the growth slows at high v0²", format_value(a.g)),
                quantity: "slope of width against v0² over the first two points minus over the last two, mm per mm²/s²".into(),
                measured: d,
                verdict: v,
                basis: format!("{:.1} standard errors", d.sigmas()),
            });
        }
    }
    let at = |k: usize| -> Vec<Point> { lines.iter().filter_map(|l| l.get(k).copied()).collect() };
    let low = at(0);
    if low.len() >= 2 {
        let diffs: Vec<Estimate> = low
            .windows(2)
            .map(|w| w[0].width.minus(w[1].width))
            .collect();
        let worst = diffs
            .iter()
            .copied()
            .min_by(|a, b| a.sigmas().total_cmp(&b.sigmas()))
            .unwrap_or(Estimate::NONE);
        out.push(Claim {
            figure: "fig4",
            claim: format!(
                "at low v0² ({} mm²/s²) the width falls monotonically with g_eff",
                format_value(low[0].v0sq)
            ),
            quantity: "the smallest drop in width from one g_eff to the next, mm".into(),
            measured: worst,
            verdict: Verdict::all(diffs.iter().map(|d| Verdict::positive(*d))),
            basis: format!(
                "drops in standard errors: {}",
                diffs
                    .iter()
                    .map(|d| format!("{:.1}", d.sigmas()))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        });
    }
    let top = lines.iter().map(|l| l.len()).min().unwrap_or(0);
    if top >= 1 && lines.len() >= 3 {
        let high = at(top - 1);
        out.push(non_monotonic(&high, |p| p.width, ""));
        out.push(non_monotonic(
            &high,
            |p| p.centre,
            " (width by the roll centres)",
        ));
    }
    out
}

/// The claim that at the largest v0² the width (`width` of a point: one definition of it,
/// named by `which`) first grows with g_eff and then falls: its maximum over g_eff lies
/// inside the range, above both ends.
fn non_monotonic(all: &[Point], width: fn(&Point) -> Estimate, which: &str) -> Claim {
    let claim = format!(
        "at high v0² ({} mm²/s²) the width is non-monotonic in g_eff: it first grows, then falls{which}",
        format_value(all.first().map_or(f64::NAN, |p| p.v0sq))
    );
    let quantity = "the width's maximum over g_eff minus the larger of the two end values, mm (or, with the maximum at an end, minus its neighbour)".to_string();
    // Only the g_eff with rolls have a width; a curve needs three of them.
    let high: Vec<Point> = all
        .iter()
        .copied()
        .filter(|p| width(p).value.is_finite())
        .collect();
    let n = high.len();
    let without = all.len() - n;
    let no_rolls = if without == 0 {
        String::new()
    } else {
        let gs: Vec<String> = all
            .iter()
            .filter(|p| !width(p).value.is_finite())
            .map(|p| format_value(p.g))
            .collect();
        format!("; no rolls at g_eff = {} mm/s²", gs.join(", "))
    };
    if n < 3 {
        return Claim {
            figure: "fig4",
            claim,
            quantity,
            measured: Estimate::NONE,
            verdict: Verdict::Undecided,
            basis: format!("only {n} of {} g_eff have rolls{no_rolls}", all.len()),
        };
    }
    let k = (0..n)
        .max_by(|&a, &b| width(&high[a]).value.total_cmp(&width(&high[b]).value))
        .unwrap_or(0);
    let peak = width(&high[k]);
    let (first, last) = (peak.minus(width(&high[0])), peak.minus(width(&high[n - 1])));
    let (measured, verdict, basis) = if k == 0 || k == n - 1 {
        // The maximum is at an end: the claim fails when the next point in falls
        // significantly below it (the curve starts out monotonic).
        let inner = if k == 0 { 1 } else { n - 2 };
        let d = peak.minus(width(&high[inner]));
        let v = match Verdict::positive(d) {
            Verdict::Holds => Verdict::Fails,
            _ => Verdict::Undecided,
        };
        (
            d,
            v,
            format!(
                "the largest width is at the {} g_eff ({} mm/s²), {:.1} standard errors above its neighbour",
                if k == 0 { "lowest" } else { "highest" },
                format_value(high[k].g),
                d.sigmas()
            ),
        )
    } else {
        let m = if first.sigmas() < last.sigmas() {
            first
        } else {
            last
        };
        (
            m,
            Verdict::positive(m),
            format!(
                "maximum at g_eff = {} mm/s², {:.1} standard errors above the lowest g_eff and {:.1} above the highest",
                format_value(high[k].g),
                first.sigmas(),
                last.sigmas()
            ),
        )
    };
    Claim {
        figure: "fig4",
        claim,
        quantity,
        measured,
        verdict,
        basis: basis + &no_rolls,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lines of `widths[g][v]` with error `se`, at v0² = 1, 2, 3, 4 (×1e5).
    fn lines(widths: &[[f64; 4]], se: f64) -> Vec<Vec<Point>> {
        widths
            .iter()
            .enumerate()
            .map(|(k, row)| {
                row.iter()
                    .enumerate()
                    .map(|(j, &w)| Point {
                        g: 100.0 * (k + 1) as f64,
                        v0sq: 1e5 * (j + 1) as f64,
                        width: Estimate {
                            value: w,
                            se,
                            runs: 1,
                        },
                        centre: Estimate {
                            value: w,
                            se,
                            runs: 1,
                        },
                        rolls: (1, 1),
                    })
                    .collect()
            })
            .collect()
    }

    fn verdicts(l: &[Vec<Point>], about: &str) -> Vec<Verdict> {
        let refs: Vec<&[Point]> = l.iter().map(Vec::as_slice).collect();
        claims(&refs)
            .into_iter()
            .filter(|c| c.claim.contains(about))
            .map(|c| c.verdict)
            .collect()
    }

    #[test]
    fn the_paper_s_picture_holds_and_a_monotonic_one_does_not() {
        // The paper: growing, saturating in v0²; at the top v0² the middle g is widest.
        let paper = lines(
            &[
                [80.0, 110.0, 125.0, 130.0],
                [70.0, 105.0, 130.0, 140.0],
                [50.0, 70.0, 85.0, 90.0],
            ],
            2.0,
        );
        assert_eq!(verdicts(&paper, "grows with v0²"), vec![Verdict::Holds; 3]);
        assert_eq!(verdicts(&paper, "slows"), vec![Verdict::Holds; 3]);
        assert_eq!(
            verdicts(&paper, "falls monotonically"),
            vec![Verdict::Holds]
        );
        assert_eq!(verdicts(&paper, "non-monotonic"), vec![Verdict::Holds; 2]);
        // grainbox at the paper's defaults: the width falls with g at every v0².
        let falling = lines(
            &[
                [80.0, 110.0, 125.0, 150.0],
                [70.0, 95.0, 110.0, 120.0],
                [50.0, 70.0, 85.0, 90.0],
            ],
            2.0,
        );
        assert_eq!(verdicts(&falling, "non-monotonic"), vec![Verdict::Fails; 2]);
        // Each definition is judged on its own numbers: roll centres that peak at the
        // middle g_eff make that claim hold while the other width still falls.
        let mut centres_peak = falling.clone();
        centres_peak[0][3].centre.value = 100.0;
        assert_eq!(
            verdicts(&centres_peak, "non-monotonic"),
            vec![Verdict::Fails, Verdict::Holds]
        );
        // A g_eff without rolls has no width: the curve is judged on the others, and two
        // are too few to decide.
        let mut gone = paper.clone();
        gone[0][3].width.value = f64::NAN;
        assert_eq!(verdicts(&gone, "non-monotonic")[0], Verdict::Undecided);
        let mut four = paper.clone();
        four.push(four[2].clone());
        for p in &mut four[3] {
            p.g = 50.0;
            p.width.value = f64::NAN;
        }
        four.rotate_right(1);
        assert_eq!(verdicts(&four, "non-monotonic")[0], Verdict::Holds);
        // A line that does not grow fails its claim.
        let flat = lines(&[[80.0, 80.0, 81.0, 79.0], [70.0, 95.0, 110.0, 120.0]], 2.0);
        assert_eq!(verdicts(&flat, "grows with v0²")[0], Verdict::Undecided);
        let shrinking = lines(&[[80.0, 70.0, 60.0, 50.0]], 2.0);
        assert_eq!(verdicts(&shrinking, "grows with v0²")[0], Verdict::Fails);
    }
}
