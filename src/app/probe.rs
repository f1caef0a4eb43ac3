//! The probe: hovering a cell of the view, or tapping it (the probe stays there until
//! the next tap), shows what was measured there, ν, T and u with their standard errors
//! and the number of disk-samples behind them, in a tooltip, and outlines the cell.

use egui::{Color32, Id, Painter, PopupAnchor, Pos2, Stroke, StrokeKind, Tooltip, Ui};

use super::transform::BoxTransform;
use grainbox_measure::fields::{Fields, MIN_SAMPLES};

/// The cell of `f` holding the point (x, y), mm (`None` outside the grid).
pub fn cell_at(f: &Fields, x: f64, y: f64) -> Option<usize> {
    if f.nx == 0 || f.ny == 0 || f.cell.is_nan() || f.cell <= 0.0 {
        return None;
    }
    let fx = ((x - f.x0) / f.cell).floor();
    let fy = (y / f.cell).floor();
    let inside = (0.0..f.nx as f64).contains(&fx) && (0.0..f.ny as f64).contains(&fy);
    inside.then(|| f.index(fx as usize, fy as usize))
}

/// `v ± e` with as many decimals as two significant digits of `e` need ("0.123 ±
/// 0.0041" → "0.1230 ± 0.0041"); `v` alone when `e` is not a finite positive number.
pub fn with_error(v: f64, e: f64) -> String {
    if !v.is_finite() {
        return "–".to_owned();
    }
    if !(e.is_finite() && e > 0.0) {
        return format!("{v:.3}");
    }
    let decimals = (1.0 - e.log10().floor()).clamp(0.0, 6.0) as usize;
    format!("{v:.decimals$} ± {e:.decimals$}")
}

/// The probe's text for cell `c` of `f`: where it is, then ν, T and u with their
/// errors, and the samples; a line each.
pub fn describe(f: &Fields, c: usize) -> Vec<String> {
    let (ix, iy) = (c % f.nx, c / f.nx);
    let mut lines = vec![format!(
        "cell at x = {:.0} mm, y = {:.0} mm ({:.0} mm square)",
        f.x[ix], f.y[iy], f.cell
    )];
    let samples = f.samples[c];
    if f.area[c] <= 0.0 {
        lines.push("outside the box: no data".to_owned());
        return lines;
    }
    lines.push(format!(
        "density ν = {}",
        with_error(f.nu[c], f.stderr_nu[c])
    ));
    if f.valid[c] {
        lines.push(format!(
            "temperature T = {} mm²/s²",
            with_error(f.temperature[c], f.stderr_t[c])
        ));
        lines.push(format!(
            "flow u_x = {} mm/s, u_y = {} mm/s",
            with_error(f.ux[c], f.stderr_ux[c]),
            with_error(f.uy[c], f.stderr_uy[c])
        ));
    } else {
        lines.push(format!(
            "T and u: too few samples yet (fewer than {MIN_SAMPLES})"
        ));
    }
    lines.push(format!("{samples:.0} disk-samples over {:.1} s", f.span));
    lines
}

/// Outlines the cell of `f` (drawn with `t`) under the screen point `at` and shows its
/// [`describe`] text there. `id` names the pane.
pub fn show(ui: &Ui, painter: &Painter, (f, t): (&Fields, &BoxTransform), at: Pos2, id: Id) {
    let (x, y) = t.to_world(at);
    let Some(c) = cell_at(f, x, y) else {
        return;
    };
    let (ix, iy) = (c % f.nx, c / f.nx);
    let h = 0.5 * f.cell;
    let cell = t.rect(f.x[ix] - h, f.x[ix] + h, f.y[iy] - h, f.y[iy] + h);
    painter.rect_stroke(
        cell,
        0.0,
        Stroke::new(1.5, Color32::WHITE),
        StrokeKind::Middle,
    );
    let lines = describe(f, c);
    Tooltip::always_open(
        ui.ctx().clone(),
        ui.layer_id(),
        id,
        PopupAnchor::Position(at),
    )
    .show(|ui| {
        for line in lines {
            ui.label(line);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use grainbox_core::{SimParams, Simulation};
    use grainbox_measure::fields::{FieldConfig, FieldSampler};

    #[test]
    fn errors_set_the_decimals() {
        assert_eq!(with_error(0.1234, 0.0041), "0.1234 ± 0.0041");
        assert_eq!(with_error(1234.5, 56.0), "1234 ± 56");
        assert_eq!(with_error(-12.04, 1.2), "-12.0 ± 1.2");
        assert_eq!(with_error(3.0, f64::NAN), "3.000");
        assert_eq!(with_error(f64::NAN, 1.0), "–");
    }

    #[test]
    fn the_probe_finds_the_cell_under_a_point_and_says_what_it_holds() {
        let mut sim = Simulation::new(SimParams::default(), 1).expect("valid");
        sim.advance(5.0);
        let mut fields = FieldSampler::new(&sim, FieldConfig::default());
        let t = sim.time() + 5.0;
        sim.run(t, u64::MAX, &mut fields);
        let f = fields.fields();
        // A point low in the middle: the cell whose centre is nearest to it.
        let (x, y) = (87.0, 13.0);
        let c = cell_at(&f, x, y).expect("inside the grid");
        let (ix, iy) = (c % f.nx, c / f.nx);
        assert!((f.x[ix] - x).abs() <= 0.5 * f.cell && (f.y[iy] - y).abs() <= 0.5 * f.cell);
        assert_eq!(cell_at(&f, x, -1.0), None);
        assert_eq!(cell_at(&f, f.x0 - 1.0, y), None);
        assert!(f.valid[c]);
        let text = describe(&f, c).join("\n");
        let nu = with_error(f.nu[c], f.stderr_nu[c]);
        assert!(text.contains(&format!("density ν = {nu}")), "{text}");
        assert!(
            text.contains("temperature T = ") && text.contains(" ± "),
            "{text}"
        );
        assert!(text.contains("u_y = "), "{text}");
        assert!(
            text.contains(&format!("{:.0} disk-samples over 5.0 s", f.samples[c])),
            "{text}"
        );
        // A cell high up, with too few samples for T and u.
        let empty = (0..f.nx * f.ny)
            .rev()
            .find(|&c| f.area[c] > 0.0 && !f.valid[c]);
        if let Some(c) = empty {
            assert!(describe(&f, c).join(" ").contains("too few samples"));
        }
    }
}
