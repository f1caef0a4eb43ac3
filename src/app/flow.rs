//! The convection overlay: mean-velocity arrows on the field grid, contours of the stream
//! function ψ (marching squares), and the roll centres. Arrows and contours go into one
//! mesh of thin quads.

use egui::epaint::{Mesh, Vertex, WHITE_UV};
use egui::{Color32, Painter, Pos2, Stroke};

use super::measure::Snapshot;
use super::transform::BoxTransform;
use grainbox_measure::display::{Significance, robust_range};
use grainbox_measure::fields::Fields;

/// Colour of the velocity arrows.
pub const ARROW_COLOUR: Color32 = Color32::from_rgb(120, 230, 255);
/// Colour of ψ > 0 contours (counter-clockwise rolls).
pub const PSI_POS: Color32 = Color32::from_rgb(255, 170, 60);
/// Colour of ψ < 0 contours (clockwise rolls).
pub const PSI_NEG: Color32 = Color32::from_rgb(170, 140, 255);
/// Contour levels each side of zero.
pub const LEVELS: usize = 5;

/// Adds a line from `a` to `b`, `width` points wide, as a quad.
pub fn push_line(mesh: &mut Mesh, a: Pos2, b: Pos2, width: f32, colour: Color32) {
    let d = b - a;
    let len = d.length();
    if len <= 0.0 || !len.is_finite() {
        return;
    }
    let n = egui::vec2(-d.y, d.x) * (0.5 * width / len);
    let base = mesh.vertices.len() as u32;
    for p in [a + n, a - n, b - n, b + n] {
        mesh.vertices.push(Vertex {
            pos: p,
            uv: WHITE_UV,
            color: colour,
        });
    }
    mesh.indices
        .extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
}

/// Adds an arrow from `a` to `b` with a head.
pub fn push_arrow(mesh: &mut Mesh, a: Pos2, b: Pos2, width: f32, colour: Color32) {
    push_line(mesh, a, b, width, colour);
    let d = b - a;
    let len = d.length();
    if len < 2.0 {
        return;
    }
    let head = (0.35 * len).min(6.0);
    let dir = d / len;
    let side = egui::vec2(-dir.y, dir.x);
    push_line(mesh, b, b - head * dir + 0.5 * head * side, width, colour);
    push_line(mesh, b, b - head * dir - 0.5 * head * side, width, colour);
}

/// Segments of the contour `values = level` on an `nx × ny` grid (row-major, iy = 0 at
/// the bottom), in grid coordinates (ix, iy) of the cell centres. Squares with a corner
/// outside `valid` are skipped.
pub fn contour_segments(
    values: &[f64],
    valid: &[bool],
    nx: usize,
    ny: usize,
    level: f64,
) -> Vec<[(f64, f64); 2]> {
    let mut out = Vec::new();
    if nx < 2 || ny < 2 || values.len() < nx * ny || valid.len() < nx * ny {
        return out;
    }
    for iy in 0..ny - 1 {
        for ix in 0..nx - 1 {
            let corners = [(ix, iy), (ix + 1, iy), (ix + 1, iy + 1), (ix, iy + 1)];
            let ks = corners.map(|(x, y)| y * nx + x);
            if ks.iter().any(|&k| !valid[k] || !values[k].is_finite()) {
                continue;
            }
            let v = ks.map(|k| values[k] - level);
            // Crossing points on the four edges (0-1, 1-2, 2-3, 3-0).
            let mut pts = [(0.0, 0.0); 4];
            let mut m = 0;
            for e in 0..4 {
                let (a, b) = (e, (e + 1) % 4);
                if (v[a] < 0.0) != (v[b] < 0.0) {
                    let s = v[a] / (v[a] - v[b]);
                    let (xa, ya) = corners[a];
                    let (xb, yb) = corners[b];
                    pts[m] = (
                        xa as f64 + s * (xb as f64 - xa as f64),
                        ya as f64 + s * (yb as f64 - ya as f64),
                    );
                    m += 1;
                }
            }
            match m {
                2 => out.push([pts[0], pts[1]]),
                4 => {
                    // Saddle: pair by the centre's sign.
                    let centre = v.iter().sum::<f64>() / 4.0;
                    if (centre < 0.0) == (v[0] < 0.0) {
                        out.push([pts[0], pts[3]]);
                        out.push([pts[1], pts[2]]);
                    } else {
                        out.push([pts[0], pts[1]]);
                        out.push([pts[2], pts[3]]);
                    }
                }
                _ => {}
            }
        }
    }
    out
}

/// One contour segment in grid coordinates, and whether its level is positive.
pub type Segment = ([(f64, f64); 2], bool);

/// The ψ contours of `snap` at [`LEVELS`] symmetric levels, in grid coordinates (computed
/// once per snapshot; the view caches them).
pub fn psi_contours(snap: &Snapshot) -> Vec<Segment> {
    contours_of(&snap.fields, &snap.convection.psi)
}

/// The contours of `psi` (one value per cell of `f`) at [`LEVELS`] symmetric levels, in
/// grid coordinates.
pub fn contours_of(f: &Fields, psi: &[f64]) -> Vec<Segment> {
    let mut out = Vec::new();
    if psi.len() != f.nx * f.ny {
        return out;
    }
    let valid: Vec<bool> = f.open_area.iter().map(|&a| a > 0.0).collect();
    let p_max = psi
        .iter()
        .zip(&valid)
        .filter(|(p, v)| **v && p.is_finite())
        .fold(0.0f64, |m, (p, _)| m.max(p.abs()));
    if p_max <= 0.0 {
        return out;
    }
    for k in 1..=LEVELS {
        let level = p_max * k as f64 / (LEVELS + 1) as f64;
        for (lv, positive) in [(level, true), (-level, false)] {
            out.extend(
                contour_segments(psi, &valid, f.nx, f.ny, lv)
                    .into_iter()
                    .map(|s| (s, positive)),
            );
        }
    }
    out
}

/// Least spacing of the velocity arrows on screen, points (denser grids are thinned).
pub const ARROW_SPACING: f32 = 12.0;

/// One velocity arrow: its cell, its velocity (clamped to [`Arrows::u_max`]) and how
/// far it stands out of its noise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arrow {
    /// Column of the cell.
    pub ix: usize,
    /// Row of the cell (0 at the base).
    pub iy: usize,
    /// Mean velocity (ux, uy), mm/s, no longer than [`Arrows::u_max`].
    pub u: (f64, f64),
    /// Opacity in (0, 1] ([`Significance::Velocity`]).
    pub opacity: f64,
}

/// The velocity arrows of a map and their scale.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Arrows {
    /// The speed drawn 0.9 strides long, mm/s: the 98th percentile of the significant
    /// cells' speeds, so that one noisy cell does not shrink the rest.
    pub u_max: f64,
    /// One arrow on every `stride`-th cell that has a mean velocity and is not faded out
    /// entirely.
    pub list: Vec<Arrow>,
}

/// The arrows on every `stride`-th cell of `f`: those that do not stand out of their
/// noise fade out ([`grainbox_measure::display::FLOW_SIGMA`]). The app's flow overlay and
/// the command line's velocity.png draw these.
pub fn arrows(f: &Fields, stride: usize) -> Arrows {
    let stride = stride.max(1);
    let u_max = robust_range(f, Significance::Velocity, |k| f.ux[k].hypot(f.uy[k]))
        .map_or(0.0, |(_, hi)| hi);
    let mut list = Vec::new();
    if u_max > 0.0 && u_max.is_finite() {
        for iy in (stride / 2..f.ny).step_by(stride) {
            for ix in (stride / 2..f.nx).step_by(stride) {
                let k = iy * f.nx + ix;
                if !f.valid[k] || !f.ux[k].is_finite() || !f.uy[k].is_finite() {
                    continue;
                }
                let opacity = Significance::Velocity.opacity(f, k);
                if opacity <= 0.0 {
                    continue;
                }
                let (ux, uy) = (f.ux[k], f.uy[k]);
                let clamp = (u_max / ux.hypot(uy)).min(1.0);
                list.push(Arrow {
                    ix,
                    iy,
                    u: (ux * clamp, uy * clamp),
                    opacity,
                });
            }
        }
    }
    Arrows { u_max, list }
}

/// Draws arrows, the ψ contours `contours` (from [`psi_contours`]) and the roll centres
/// of `snap`.
pub fn draw_flow(painter: &Painter, snap: &Snapshot, contours: &[Segment], t: &BoxTransform) {
    let f = &snap.fields;
    let mut mesh = Mesh::default();
    let cell_px = f.cell as f32 * t.scale;
    let width = (0.06 * cell_px).clamp(1.0, 2.0);

    let stride = (ARROW_SPACING / cell_px.max(1e-3)).ceil().max(1.0) as usize;
    let arrows = arrows(f, stride);
    if !arrows.list.is_empty() {
        let gain = 0.9 * f64::from(cell_px) * stride as f64 / arrows.u_max;
        for a in &arrows.list {
            let c = t.to_screen(f.x[a.ix], f.y[a.iy]);
            let d = egui::vec2((a.u.0 * gain) as f32, -(a.u.1 * gain) as f32);
            let colour = ARROW_COLOUR.gamma_multiply(a.opacity as f32);
            push_arrow(&mut mesh, c - 0.5 * d, c + 0.5 * d, width, colour);
        }
    }

    // Contours of ψ only where there is convection: without it they are contours of noise.
    if snap.convection.cells > 0
        && let (Some(&x0), Some(&y0)) = (f.x.first(), f.y.first())
    {
        let to_screen = |(gx, gy): (f64, f64)| t.to_screen(x0 + gx * f.cell, y0 + gy * f.cell);
        for &([a, b], positive) in contours {
            let colour = if positive { PSI_POS } else { PSI_NEG };
            push_line(&mut mesh, to_screen(a), to_screen(b), width, colour);
        }
    }
    painter.add(mesh);

    for &(x, y) in &snap.convection.roll_centres {
        let c = t.to_screen(x, y);
        let r = (0.3 * cell_px).clamp(4.0, 10.0);
        let thin = Stroke::new(1.0, Color32::WHITE);
        painter.circle_stroke(c, r, Stroke::new(2.0, Color32::WHITE));
        painter.line_segment([c - egui::vec2(r, 0.0), c + egui::vec2(r, 0.0)], thin);
        painter.line_segment([c - egui::vec2(0.0, r), c + egui::vec2(0.0, r)], thin);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::pos2;

    #[test]
    fn a_circle_contour_closes() {
        // ψ = x² + y² around the centre of a 9 × 9 grid; the level 4 contour is a circle
        // of radius 2: every segment end lies on it, up to linear interpolation.
        let (nx, ny) = (9, 9);
        let values: Vec<f64> = (0..nx * ny)
            .map(|k| {
                let (x, y) = ((k % nx) as f64 - 4.0, (k / nx) as f64 - 4.0);
                x * x + y * y
            })
            .collect();
        let valid = vec![true; nx * ny];
        let segs = contour_segments(&values, &valid, nx, ny, 4.0);
        assert!(segs.len() >= 8, "{}", segs.len());
        for [a, b] in segs {
            for (x, y) in [a, b] {
                let r = ((x - 4.0).powi(2) + (y - 4.0).powi(2)).sqrt();
                assert!((r - 2.0).abs() < 0.3, "r = {r}");
            }
        }
    }

    #[test]
    fn invalid_cells_have_no_contours() {
        let values = vec![0.0, 1.0, 0.0, 1.0];
        assert_eq!(contour_segments(&values, &[true; 4], 2, 2, 0.5).len(), 1);
        assert!(contour_segments(&values, &[true, true, false, true], 2, 2, 0.5).is_empty());
    }

    #[test]
    fn lines_are_quads() {
        let mut m = Mesh::default();
        push_arrow(&mut m, pos2(0.0, 0.0), pos2(10.0, 0.0), 1.0, Color32::WHITE);
        assert_eq!(m.vertices.len(), 12);
        assert!(m.is_valid());
    }
}
