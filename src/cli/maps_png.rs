//! The maps of `grainbox run` and `grainbox sweep` as PNG: density.png, temperature.png
//! and velocity.png, by the app's display rules (`grainbox_measure::display`, and the
//! app's own [`MapKind`] and [`flow`] pieces):
//! - cut just above the gas ([`gas_height`] of [`GAS_FRACTION`] + [`view_top`]), the cut
//!   dashed and labelled; the whole box when the gas fills most of it;
//! - cells too noisy to be data faded towards the "no data" grey
//!   ([`MapKind::cell_colour`]), colour limits from the significant cells
//!   ([`MapKind::range`]), the colour bar labelled with the quantity and how it maps;
//! - velocity arrows faded by their significance ([`flow::arrows`]), ψ contours only
//!   where the convection analysis finds cells, roll centres marked.

use std::path::Path;

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::CliError;
use super::canvas::Canvas;
use super::plot::{FG, GRID, MUTED, drawing, png, text};
use crate::app::flow::{self, ARROW_SPACING, PSI_NEG, PSI_POS};
use crate::app::maps::{MapKind, format_value};
use crate::app::transform::extent_to;
use crate::app::view::{CUT_COLOUR, WHOLE_BOX_ABOVE};
use grainbox_core::geometry::BoxGeometry;
use grainbox_measure::analysis::Convection;
use grainbox_measure::display::{GAS_FRACTION, cut_label, gas_height, view_top};
use grainbox_measure::fields::Fields;

/// Longest side of the map itself, px.
const MAP_PX: f64 = 560.0;
/// Room left of the map for the y axis, px.
const LEFT: u32 = 64;
/// Room above the map for the title, px.
const TOP: u32 = 58;
/// Room under the map for the x axis and the caption, px.
const BOTTOM: u32 = 74;
/// Width of the column right of the map (colour bar or legend), px.
const RIGHT: u32 = 190;
/// Background of the box where no map is drawn (the app's pane colour).
const PANE: RGBColor = RGBColor(14, 14, 14);

fn rgb(c: egui::Color32) -> RGBColor {
    RGBColor(c.r(), c.g(), c.b())
}

/// Where a map's picture is: the part of the box shown and its scale.
struct Frame {
    /// x range shown (the box's), mm.
    x: (f64, f64),
    /// The height the view is cut at, mm (None: the whole box is shown).
    cut: Option<f64>,
    /// Top of what is shown, mm.
    top: f64,
    /// Pixels per mm.
    ppm: f64,
    /// Size of the map, px.
    w: u32,
    h: u32,
}

impl Frame {
    fn new(f: &Fields, geom: &BoxGeometry) -> Self {
        // The box's own extent, as the app shows it (the grid may reach past the walls).
        let (x0, x1, _, _) = extent_to(geom, None);
        let x = (x0, x1);
        let cut = gas_height(f, GAS_FRACTION)
            .map(|h| view_top(h, geom.ly))
            .filter(|&t| t < WHOLE_BOX_ABOVE * geom.ly);
        let top = cut.unwrap_or(geom.ly);
        let ppm = (MAP_PX / (x.1 - x.0).max(top)).clamp(0.2, 6.0);
        Self {
            x,
            cut,
            top,
            ppm,
            w: ((x.1 - x.0) * ppm).round().max(1.0) as u32,
            h: (top * ppm).round().max(1.0) as u32,
        }
    }

    /// Size of the whole picture, px.
    fn size(&self) -> (u32, u32) {
        (LEFT + self.w + 16 + RIGHT, TOP + self.h + BOTTOM)
    }

    /// Pixel of (x, y) mm.
    fn px(&self, x: f64, y: f64) -> (i32, i32) {
        (
            LEFT as i32 + ((x - self.x.0) * self.ppm).round() as i32,
            TOP as i32 + ((self.top - y) * self.ppm).round() as i32,
        )
    }

    /// Whether height `y` mm is shown.
    fn shows(&self, y: f64) -> bool {
        y <= self.top
    }
}

type Root<'a, 'b> = DrawingArea<Canvas<'b>, Shift>;

/// The title over the map, what the fields averaged, and the map's background.
fn title(root: &Root<'_, '_>, fr: &Frame, f: &Fields, title: &str) -> Result<(), CliError> {
    let subtitle = format!(
        "averaged over {} s on {} mm cells",
        format_value(f.span),
        f.cell
    );
    root.draw_text(title, &text(20, FG), (LEFT as i32, 8))
        .map_err(drawing)?;
    root.draw_text(&subtitle, &text(13, MUTED), (LEFT as i32, 34))
        .map_err(drawing)?;
    let (w, h) = (fr.w as i32, fr.h as i32);
    let map = [(LEFT as i32, TOP as i32), (LEFT as i32 + w, TOP as i32 + h)];
    root.draw(&Rectangle::new(map, PANE.filled()))
        .map_err(drawing)
}

/// The axes in mm around the map (ticks and labels) and the caption under them.
fn axes(root: &Root<'_, '_>, fr: &Frame, caption: &str) -> Result<(), CliError> {
    let area = root.margin(TOP, BOTTOM - 44, LEFT - 54, 16 + RIGHT);
    let mut c = ChartBuilder::on(&area)
        .x_label_area_size(44)
        .y_label_area_size(54)
        .build_cartesian_2d(fr.x.0..fr.x.1, 0.0..fr.top)
        .map_err(drawing)?;
    c.configure_mesh()
        .disable_mesh()
        .x_desc("x (mm)")
        .y_desc("y (mm)")
        .axis_desc_style(text(14, FG))
        .label_style(text(12, FG))
        .axis_style(FG)
        .x_labels(6)
        .y_labels(8)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .draw()
        .map_err(drawing)?;
    let (_, h) = fr.size();
    root.draw_text(caption, &text(12, MUTED), (LEFT as i32, h as i32 - 22))
        .map_err(drawing)
}

/// The side walls, the base, the top wall if shown, and the cut with its label.
fn walls(root: &Root<'_, '_>, fr: &Frame, geom: &BoxGeometry) -> Result<(), CliError> {
    let white = WHITE.stroke_width(2);
    let line = |a: (f64, f64), b: (f64, f64), style: ShapeStyle| {
        root.draw(&PathElement::new(
            vec![fr.px(a.0, a.1), fr.px(b.0, b.1)],
            style,
        ))
        .map_err(drawing)
    };
    let t = fr.top;
    line((geom.x_left(0.0), 0.0), (geom.x_left(t), t), white)?;
    line((geom.x_right(0.0), 0.0), (geom.x_right(t), t), white)?;
    line((geom.x_left(0.0), 0.0), (geom.x_right(0.0), 0.0), white)?;
    match fr.cut {
        None if geom.top.is_some() => line((geom.x_left(t), t), (geom.x_right(t), t), white)?,
        None => {}
        Some(cut) => {
            let (a, b) = (fr.px(geom.x_left(cut), cut), fr.px(geom.x_right(cut), cut));
            root.draw(&DashedPathElement::new(
                vec![a, b],
                5,
                4,
                rgb(CUT_COLOUR).stroke_width(1),
            ))
            .map_err(drawing)?;
            let label = cut_label(cut, geom.ly);
            let style = text(11, rgb(CUT_COLOUR));
            let (tw, th) = root.estimate_text_size(&label, &style).map_err(drawing)?;
            let x = (a.0 + b.0) / 2 - tw as i32 / 2;
            let plate = [(x - 3, a.1 + 2), (x + tw as i32 + 3, a.1 + th as i32 + 7)];
            root.draw(&Rectangle::new(plate, BLACK.mix(0.65).filled()))
                .map_err(drawing)?;
            root.draw_text(&label, &style, (x, a.1 + 4))
                .map_err(drawing)?;
        }
    }
    Ok(())
}

/// The part of `poly` where `inside` ≥ 0 (Sutherland–Hodgman against one straight edge;
/// `inside` is linear in x and y).
fn clip(poly: &[(f64, f64)], inside: impl Fn((f64, f64)) -> f64) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(poly.len() + 2);
    for (i, &a) in poly.iter().enumerate() {
        let b = poly[(i + 1) % poly.len()];
        let (da, db) = (inside(a), inside(b));
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            let s = da / (da - db);
            out.push((a.0 + s * (b.0 - a.0), a.1 + s * (b.1 - a.1)));
        }
    }
    out
}

/// Fills every cell of the map `kind` that lies in the view, cut to the walls.
fn cells(
    root: &Root<'_, '_>,
    fr: &Frame,
    f: &Fields,
    geom: &BoxGeometry,
    kind: MapKind,
    range: (f64, f64),
) -> Result<(), CliError> {
    for iy in 0..f.ny {
        let (y0, y1) = (iy as f64 * f.cell, ((iy + 1) as f64 * f.cell).min(fr.top));
        if !fr.shows(y0) {
            break;
        }
        for ix in 0..f.nx {
            let Some(c) = kind.cell_colour(f, iy * f.nx + ix, range) else {
                continue;
            };
            let (x0, x1) = (f.x0 + ix as f64 * f.cell, f.x0 + (ix + 1) as f64 * f.cell);
            let cell = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)];
            let cell = clip(&cell, |(x, y)| x - geom.x_left(y));
            let cell = clip(&cell, |(x, y)| geom.x_right(y) - x);
            if cell.len() < 3 {
                continue;
            }
            let points: Vec<(i32, i32)> = cell.iter().map(|&(x, y)| fr.px(x, y)).collect();
            root.draw(&Polygon::new(points, rgb(c).filled()))
                .map_err(drawing)?;
        }
    }
    Ok(())
}

/// The colour bar of `kind` right of the map: its quantity, ticks in its unit, and what
/// the mapping is.
fn colour_bar(
    root: &Root<'_, '_>,
    fr: &Frame,
    kind: MapKind,
    (lo, hi): (f64, f64),
    mapping: &str,
) -> Result<(), CliError> {
    let x = (LEFT + fr.w + 16) as i32;
    let bar_h = fr.h.min(320) as i32;
    let top = TOP as i32;
    root.draw_text(kind.label(), &text(15, FG), (x, top - 22))
        .map_err(drawing)?;
    let steps = 64;
    for i in 0..steps {
        let u = (i as f64 + 0.5) / steps as f64;
        let c = kind.colour(kind.bar_value(u, (lo, hi)), lo, hi);
        let y1 = top + bar_h - (i * bar_h) / steps;
        let y0 = top + bar_h - ((i + 1) * bar_h) / steps;
        root.draw(&Rectangle::new([(x, y0), (x + 14, y1)], rgb(c).filled()))
            .map_err(drawing)?;
    }
    root.draw(&Rectangle::new(
        [(x, top), (x + 14, top + bar_h)],
        GRID.stroke_width(1),
    ))
    .map_err(drawing)?;
    for k in 0..=4 {
        let u = k as f64 / 4.0;
        let y = top + bar_h - (u * bar_h as f64).round() as i32;
        root.draw(&PathElement::new(
            vec![(x + 14, y), (x + 19, y)],
            FG.stroke_width(1),
        ))
        .map_err(drawing)?;
        root.draw_text(
            &format_value(kind.bar_value(u, (lo, hi))),
            &text(12, FG),
            (x + 22, y - 6),
        )
        .map_err(drawing)?;
    }
    for (k, line) in mapping.lines().enumerate() {
        root.draw_text(
            line,
            &text(11, MUTED),
            (x, top + bar_h + 12 + 14 * k as i32),
        )
        .map_err(drawing)?;
    }
    Ok(())
}

/// Lines of text in the column right of the map.
fn legend(root: &Root<'_, '_>, fr: &Frame, lines: &[(String, RGBColor)]) -> Result<(), CliError> {
    let x = (LEFT + fr.w + 16) as i32;
    for (k, (line, colour)) in lines.iter().enumerate() {
        root.draw_text(line, &text(12, *colour), (x, TOP as i32 + 16 * k as i32))
            .map_err(drawing)?;
    }
    Ok(())
}

/// One map of a value (density or temperature).
fn value_map(
    path: &Path,
    f: &Fields,
    geom: &BoxGeometry,
    kind: MapKind,
    heading: &str,
) -> Result<(), CliError> {
    value_map_in(
        path,
        f,
        geom,
        kind,
        heading,
        (kind.range(f), kind.mapping()),
    )
}

/// One map of a value on a given colour scale: `(lo, hi)` and the words under the bar.
fn value_map_in(
    path: &Path,
    f: &Fields,
    geom: &BoxGeometry,
    kind: MapKind,
    heading: &str,
    (range, mapping): ((f64, f64), &str),
) -> Result<(), CliError> {
    let fr = Frame::new(f, geom);
    png(path, fr.size(), |root| {
        title(root, &fr, f, heading)?;
        cells(root, &fr, f, geom, kind, range)?;
        walls(root, &fr, geom)?;
        axes(
            root,
            &fr,
            "grey: no data (too few samples, or outside the walls)",
        )?;
        colour_bar(root, &fr, kind, range, mapping)
    })
}

/// A density or temperature map on the paper's own scale (its Fig. 2): linear from `lo`
/// to `hi` (ν for density; T/v0² for temperature, black at 0 in the paper).
pub fn paper_map(
    path: &Path,
    f: &Fields,
    geom: &BoxGeometry,
    kind: MapKind,
    heading: &str,
    range: (f64, f64),
) -> Result<(), CliError> {
    value_map_in(
        path,
        f,
        geom,
        kind,
        heading,
        (range, "linear, the paper's\nscale; grey: noisier"),
    )
}

/// velocity.png: the arrows of the mean velocity, the ψ contours where there is
/// convection, and the roll centres.
fn velocity_map(
    path: &Path,
    f: &Fields,
    conv: &Convection,
    geom: &BoxGeometry,
) -> Result<(), CliError> {
    let fr = Frame::new(f, geom);
    let cell_px = f.cell * fr.ppm;
    let stride = (f64::from(ARROW_SPACING) / cell_px.max(1e-3))
        .ceil()
        .max(1.0) as usize;
    let arrows = flow::arrows(f, stride);
    let contours = conv.cells > 0;
    png(path, fr.size(), |root| {
        title(root, &fr, f, "Mean flow u and stream function ψ")?;
        if contours && let (Some(&x0), Some(&y0)) = (f.x.first(), f.y.first()) {
            for ([a, b], positive) in flow::contours_of(f, &conv.psi) {
                let (a, b) = (
                    (x0 + a.0 * f.cell, y0 + a.1 * f.cell),
                    (x0 + b.0 * f.cell, y0 + b.1 * f.cell),
                );
                if !fr.shows(a.1) || !fr.shows(b.1) {
                    continue;
                }
                let colour = rgb(if positive { PSI_POS } else { PSI_NEG });
                root.draw(&PathElement::new(
                    vec![fr.px(a.0, a.1), fr.px(b.0, b.1)],
                    colour.stroke_width(1),
                ))
                .map_err(drawing)?;
            }
        }
        let gain = 0.9 * cell_px * stride as f64 / arrows.u_max;
        for a in &arrows.list {
            let (cx, cy) = (f.x[a.ix], f.y[a.iy]);
            if !fr.shows(cy) {
                continue;
            }
            let c = fr.px(cx, cy);
            let d = (a.u.0 * gain, -a.u.1 * gain);
            let from = (c.0 as f64 - 0.5 * d.0, c.1 as f64 - 0.5 * d.1);
            let to = (c.0 as f64 + 0.5 * d.0, c.1 as f64 + 0.5 * d.1);
            let style = rgb(flow::ARROW_COLOUR).mix(a.opacity).stroke_width(1);
            let p = |p: (f64, f64)| (p.0.round() as i32, p.1.round() as i32);
            root.draw(&PathElement::new(vec![p(from), p(to)], style))
                .map_err(drawing)?;
            let len = d.0.hypot(d.1);
            if len >= 2.0 {
                let head = (0.35 * len).min(6.0);
                let dir = (d.0 / len, d.1 / len);
                let side = (-dir.1, dir.0);
                for s in [0.5, -0.5] {
                    let back = (
                        to.0 - head * dir.0 + s * head * side.0,
                        to.1 - head * dir.1 + s * head * side.1,
                    );
                    root.draw(&PathElement::new(vec![p(to), p(back)], style))
                        .map_err(drawing)?;
                }
            }
        }
        for &(x, y) in &conv.roll_centres {
            if !fr.shows(y) {
                continue;
            }
            let c = fr.px(x, y);
            let r = (0.3 * cell_px).clamp(4.0, 10.0) as i32;
            root.draw(&Circle::new(c, r, WHITE.stroke_width(2)))
                .map_err(drawing)?;
            root.draw(&PathElement::new(
                vec![(c.0 - r, c.1), (c.0 + r, c.1)],
                WHITE.stroke_width(1),
            ))
            .map_err(drawing)?;
            root.draw(&PathElement::new(
                vec![(c.0, c.1 - r), (c.0, c.1 + r)],
                WHITE.stroke_width(1),
            ))
            .map_err(drawing)?;
        }
        walls(root, &fr, geom)?;
        axes(root, &fr, "arrows on every cell of a coarser grid")?;
        let mut lines = vec![(
            "arrows: mean velocity u".to_owned(),
            rgb(flow::ARROW_COLOUR),
        )];
        if arrows.u_max > 0.0 && arrows.u_max.is_finite() {
            lines.push((format!("longest: {} mm/s", format_value(arrows.u_max)), FG));
            lines.push(("(98 % of the flowing cells".to_owned(), MUTED));
            lines.push((" are slower); fainter:".to_owned(), MUTED));
            lines.push((" |u| < 3 standard errors".to_owned(), MUTED));
        } else {
            lines.push(("no flow above the noise".to_owned(), MUTED));
        }
        lines.push((String::new(), FG));
        if contours {
            lines.push(("contours: stream function ψ".to_owned(), FG));
            lines.push(("ψ > 0, counter-clockwise".to_owned(), rgb(PSI_POS)));
            lines.push(("ψ < 0, clockwise".to_owned(), rgb(PSI_NEG)));
            lines.push((
                format!("white circles: roll centres ({})", conv.roll_centres.len()),
                FG,
            ));
        } else {
            lines.push(("no convection cells found:".to_owned(), MUTED));
            lines.push(("no ψ contours".to_owned(), MUTED));
        }
        legend(root, &fr, &lines)
    })
}

/// Writes density.png, temperature.png and velocity.png into `dir`.
pub fn write_pngs(
    dir: &Path,
    f: &Fields,
    conv: &Convection,
    geom: &BoxGeometry,
) -> Result<(), CliError> {
    if f.nx == 0 || f.ny == 0 {
        return Ok(());
    }
    value_map(
        &dir.join("density.png"),
        f,
        geom,
        MapKind::Density,
        "Packing fraction ν",
    )?;
    value_map(
        &dir.join("temperature.png"),
        f,
        geom,
        MapKind::Temperature,
        &format!(
            "Temperature T / v0² (v0² = {} mm²/s²)",
            format_value(f.v0_sq)
        ),
    )?;
    velocity_map(&dir.join("velocity.png"), f, conv, geom)
}
