//! The plots under the view (egui_plot): convection intensity over time; T/v0²(x) and
//! ν(x) along a horizontal cut; ν(y) with the barometric law ν0·exp(−g y/T̄). Profiles are
//! computed by pure functions from the latest snapshot.

use egui::{Color32, Ui};
use egui_plot::{Legend, Line, Plot, PlotPoints};

use super::session::Session;
use grainbox_measure::fields::Fields;

/// Colour of A's lines.
pub const A_COLOUR: Color32 = Color32::from_rgb(110, 200, 255);
/// Colour of B's lines.
pub const B_COLOUR: Color32 = Color32::from_rgb(255, 170, 80);

/// Index of the row whose centre is nearest height `y`, mm.
pub fn row_at(f: &Fields, y: f64) -> Option<usize> {
    (0..f.ny).min_by(|&a, &b| {
        (f.y[a] - y)
            .abs()
            .partial_cmp(&(f.y[b] - y).abs())
            .unwrap_or(std::cmp::Ordering::Equal)
    })
}

/// (x, value(k)) along row `iy`, over the cells inside the box where the value is
/// known (finite).
pub fn row_profile(f: &Fields, iy: usize, value: impl Fn(usize) -> f64) -> Vec<[f64; 2]> {
    (0..f.nx)
        .filter_map(|ix| {
            let k = iy * f.nx + ix;
            (f.open_area[k] > 0.0).then(|| [f.x[ix], value(k)])
        })
        .filter(|p| p[1].is_finite())
        .collect()
}

/// (y, ν̄(y)): the packing fraction averaged over each row (weighted by open area).
pub fn density_by_height(f: &Fields) -> Vec<[f64; 2]> {
    (0..f.ny)
        .filter_map(|iy| {
            let (mut s, mut w) = (0.0, 0.0);
            for ix in 0..f.nx {
                let k = iy * f.nx + ix;
                if f.open_area[k] > 0.0 && f.nu[k].is_finite() {
                    s += f.nu[k] * f.open_area[k];
                    w += f.open_area[k];
                }
            }
            (w > 0.0).then(|| [f.y[iy], s / w])
        })
        .collect()
}

/// The barometric law for `f` under gravity `g`: T̄ is the density-weighted mean
/// temperature, ν0 is fitted so that the law holds as many disks as the profile.
/// Returns (ν0, T̄, points), or `None` without data or gravity.
pub fn barometric(f: &Fields, g: f64) -> Option<(f64, f64, Vec<[f64; 2]>)> {
    let (mut st, mut sw) = (0.0, 0.0);
    for k in 0..f.nx * f.ny {
        if f.valid[k] && f.temperature[k].is_finite() && f.nu[k].is_finite() {
            let w = f.nu[k] * f.open_area[k];
            st += f.temperature[k] * w;
            sw += w;
        }
    }
    if sw <= 0.0 || g <= 0.0 {
        return None;
    }
    let t = st / sw;
    if t <= 0.0 {
        return None;
    }
    let profile = density_by_height(f);
    let total: f64 = profile.iter().map(|p| p[1]).sum();
    let shape: f64 = profile.iter().map(|p| (-g * p[0] / t).exp()).sum();
    if shape <= 0.0 {
        return None;
    }
    let nu0 = total / shape;
    let points = profile
        .iter()
        .map(|p| [p[0], nu0 * (-g * p[0] / t).exp()])
        .collect();
    Some((nu0, t, points))
}

/// Splits a series at NaN gaps (parameter changes) into drawable runs.
pub fn runs(points: &[[f64; 2]]) -> Vec<Vec<[f64; 2]>> {
    let mut out = vec![Vec::new()];
    for p in points {
        if p[1].is_finite() {
            if let Some(last) = out.last_mut() {
                last.push(*p);
            }
        } else if out.last().is_some_and(|r| !r.is_empty()) {
            out.push(Vec::new());
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

/// The plots, side by side.
pub fn show(ui: &mut Ui, session: &Session) {
    let worlds: Vec<(&str, Color32, &super::world::World)> =
        std::iter::once(("A", A_COLOUR, &session.a))
            .chain(session.b.as_ref().map(|b| ("B", B_COLOUR, b)))
            .collect();
    let cut = session.settings.fields.cut;
    let width = (ui.available_width() - 3.0 * 8.0) / 4.0;
    let height = ui.available_height().max(80.0);
    ui.horizontal(|ui| {
        let plot = |id: &str, x: &str, y: &str| {
            Plot::new(id.to_owned())
                .width(width)
                .height(height)
                .x_axis_label(x.to_owned())
                .y_axis_label(y.to_owned())
                .legend(Legend::default())
                .allow_scroll(false)
        };
        plot("intensity", "t (s)", "convection intensity (mm/s)").show(ui, |p| {
            for (name, colour, w) in &worlds {
                for run in runs(&w.measure.history) {
                    p.line(Line::new(*name, PlotPoints::new(run)).color(*colour));
                }
            }
        });
        let cut_label = format!("x (mm) at y = {:.0} mm", cut * session.a.sim.geometry().ly);
        plot("t-of-x", &cut_label, "T/v0²").show(ui, |p| {
            for (name, colour, w) in &worlds {
                if let Some(s) = w.measure.snapshot() {
                    let f = &s.fields;
                    if let Some(iy) = row_at(f, cut * w.sim.geometry().ly) {
                        let v0 = f.v0_sq.max(1e-12);
                        let pts = row_profile(f, iy, |k| f.temperature[k] / v0);
                        p.line(Line::new(*name, PlotPoints::new(pts)).color(*colour));
                    }
                }
            }
        });
        plot("nu-of-x", &cut_label, "ν").show(ui, |p| {
            for (name, colour, w) in &worlds {
                if let Some(s) = w.measure.snapshot() {
                    let f = &s.fields;
                    if let Some(iy) = row_at(f, cut * w.sim.geometry().ly) {
                        let pts = row_profile(f, iy, |k| f.nu[k]);
                        p.line(Line::new(*name, PlotPoints::new(pts)).color(*colour));
                    }
                }
            }
        });
        plot("nu-of-y", "y (mm)", "ν (row mean)").show(ui, |p| {
            for (name, colour, w) in &worlds {
                if let Some(s) = w.measure.snapshot() {
                    let f = &s.fields;
                    p.line(Line::new(*name, PlotPoints::new(density_by_height(f))).color(*colour));
                    if let Some((_, t, pts)) = barometric(f, w.sim.params().g_eff()) {
                        let label = format!(
                            "{name}: ν0·exp(−g y/T̄), T̄/v0² = {:.3}",
                            t / f.v0_sq.max(1e-12)
                        );
                        p.line(
                            Line::new(label, PlotPoints::new(pts))
                                .color(colour.gamma_multiply(0.6))
                                .style(egui_plot::LineStyle::dashed_loose()),
                        );
                    }
                }
            }
        });
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fields(nx: usize, ny: usize) -> Fields {
        let n = nx * ny;
        Fields {
            nx,
            ny,
            cell: 10.0,
            x: (0..nx).map(|i| 5.0 + 10.0 * i as f64).collect(),
            y: (0..ny).map(|i| 5.0 + 10.0 * i as f64).collect(),
            nu: vec![0.0; n],
            ux: vec![0.0; n],
            uy: vec![0.0; n],
            temperature: vec![0.0; n],
            samples: vec![100.0; n],
            valid: vec![true; n],
            open_area: vec![1.0; n],
            span: 1.0,
            v0_sq: 1.0,
            ..Fields::default()
        }
    }

    #[test]
    fn an_isothermal_atmosphere_matches_its_barometric_law() {
        let (nx, ny, g, t) = (4, 30, 2.0, 40.0);
        let mut f = fields(nx, ny);
        for iy in 0..ny {
            for ix in 0..nx {
                let k = iy * nx + ix;
                f.nu[k] = 0.1 * (-g * f.y[iy] / t).exp();
                f.temperature[k] = t;
            }
        }
        let (nu0, tm, pts) = barometric(&f, g).expect("data");
        assert!((tm - t).abs() < 1e-9);
        assert!((nu0 - 0.1).abs() < 1e-9, "{nu0}");
        let profile = density_by_height(&f);
        for (a, b) in pts.iter().zip(&profile) {
            assert!((a[1] - b[1]).abs() < 1e-12);
        }
    }

    #[test]
    fn cuts_pick_the_nearest_row_and_skip_empty_cells() {
        let mut f = fields(3, 5);
        assert_eq!(row_at(&f, 21.0), Some(2));
        f.open_area[2 * 3 + 1] = 0.0;
        let p = row_profile(&f, 2, |k| k as f64);
        assert_eq!(p, vec![[5.0, 6.0], [25.0, 8.0]]);
    }

    #[test]
    fn series_split_at_gaps() {
        let pts = [
            [0.0, 1.0],
            [1.0, f64::NAN],
            [2.0, 2.0],
            [3.0, 3.0],
            [4.0, f64::NAN],
        ];
        assert_eq!(
            runs(&pts),
            vec![vec![[0.0, 1.0]], vec![[2.0, 2.0], [3.0, 3.0]]]
        );
    }
}
