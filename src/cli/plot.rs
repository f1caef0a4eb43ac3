//! The command line's charts, and what its maps share with them: plotters drawing into an
//! RGB buffer ([`Canvas`]: its bitmap backend, text in egui's own Ubuntu Light), written
//! as PNG; a dark theme; real axes with ticks and labels.

use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::prelude::*;

use super::CliError;
use super::canvas::Canvas;

/// Background of every picture.
pub const BG: RGBColor = RGBColor(20, 20, 24);
/// Text, axes and ticks.
pub const FG: RGBColor = RGBColor(230, 230, 230);
/// Grid lines.
pub const GRID: RGBColor = RGBColor(55, 55, 62);
/// Secondary text (captions, what a scale means).
pub const MUTED: RGBColor = RGBColor(170, 170, 178);

/// Line colours of the series, in order.
pub const COLOURS: [RGBColor; 8] = [
    RGBColor(230, 80, 60),
    RGBColor(60, 150, 230),
    RGBColor(90, 200, 90),
    RGBColor(230, 190, 50),
    RGBColor(190, 90, 220),
    RGBColor(80, 210, 210),
    RGBColor(240, 140, 190),
    RGBColor(240, 240, 240),
];

/// The family every text asks for ([`Canvas`] draws all in one font).
pub const FONT: &str = "sans-serif";

/// A text style of `size` px in `colour`.
pub fn text(size: u32, colour: RGBColor) -> TextStyle<'static> {
    (FONT, size).into_font().color(&colour)
}

/// A drawing error as the command line's error.
pub fn drawing<E: std::fmt::Debug>(e: E) -> CliError {
    CliError::Io(format!("cannot draw: {e:?}"))
}

/// Draws a `w` × `h` picture with `draw` (on a cleared background).
pub fn render(
    (w, h): (u32, u32),
    draw: impl FnOnce(&DrawingArea<Canvas<'_>, Shift>) -> Result<(), CliError>,
) -> Result<image::RgbImage, CliError> {
    let mut buf = vec![0u8; w as usize * h as usize * 3];
    {
        let root = Canvas(BitMapBackend::with_buffer(&mut buf, (w, h))).into_drawing_area();
        root.fill(&BG).map_err(drawing)?;
        draw(&root)?;
        root.present().map_err(drawing)?;
    }
    image::RgbImage::from_raw(w, h, buf)
        .ok_or_else(|| CliError::Io("picture buffer of the wrong size".into()))
}

/// Writes `img` to `path` as PNG.
pub fn save(path: &Path, img: &image::RgbImage) -> Result<(), CliError> {
    img.save(path)
        .map_err(|e| CliError::Io(format!("cannot write {}: {e}", path.display())))
}

/// Draws a `w` × `h` picture with `draw` (on a cleared background) and writes it to
/// `path` as PNG.
pub fn png(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<Canvas<'_>, Shift>) -> Result<(), CliError>,
) -> Result<(), CliError> {
    save(path, &render(size, draw)?)
}

/// One line of a chart: its legend label and its (x, y) points, with an optional error
/// bar (± in y) per point.
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Points in data units (non-positive or non-finite ones are skipped on log axes).
    pub points: Vec<(f64, f64)>,
    /// Standard error of each point's y, or empty for none.
    pub errors: Vec<f64>,
}

/// The finite points of `s` (positive ones only for log axes), sorted by x, with their
/// errors (0 without).
fn usable(s: &Series, log: bool) -> Vec<(f64, f64, f64)> {
    let mut p: Vec<(f64, f64, f64)> = s
        .points
        .iter()
        .enumerate()
        .map(|(k, &(x, y))| (x, y, s.errors.get(k).copied().unwrap_or(0.0)))
        .filter(|&(x, y, _)| x.is_finite() && y.is_finite() && (!log || (x > 0.0 && y > 0.0)))
        .map(|(x, y, e)| (x, y, if e.is_finite() { e.abs() } else { 0.0 }))
        .collect();
    p.sort_by(|a, b| a.0.total_cmp(&b.0));
    p
}

/// Decade range [10^lo, 10^hi] covering `v` (at least one decade).
pub fn decades(v: impl Iterator<Item = f64>) -> (i32, i32) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for x in v.filter(|x| x.is_finite() && *x > 0.0) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if !lo.is_finite() {
        return (0, 1);
    }
    let (a, b) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    (a, b.max(a + 1))
}

/// What a chart shows: its title, axis labels (with units) and lines.
pub struct Chart<'a> {
    /// Title above the chart.
    pub title: &'a str,
    /// Label of the x axis, with its unit.
    pub x_label: &'a str,
    /// Label of the y axis, with its unit.
    pub y_label: &'a str,
    /// The lines.
    pub series: &'a [Series],
    /// What to say in the middle of the chart when no series has a point.
    pub empty: &'a str,
}

/// A chart's frame on `root`: its title, margins and the room for the axes' labels.
fn builder<'a, 'b, 'c>(
    root: &'a DrawingArea<Canvas<'c>, Shift>,
    title: &'b str,
) -> ChartBuilder<'a, 'b, Canvas<'c>> {
    let mut b = ChartBuilder::on(root);
    b.caption(title, text(20, FG))
        .margin(14)
        .margin_right(36)
        .x_label_area_size(48)
        .y_label_area_size(84);
    b
}

/// Writes a linear chart from 0 (760 × 520 px) to `path`, with error bars where the
/// series have them.
pub fn linear(path: &Path, chart: &Chart<'_>) -> Result<(), CliError> {
    let points = || chart.series.iter().flat_map(|s| usable(s, false));
    let top = |v: f64| if v > 0.0 { v } else { 1.0 };
    let x1 = top(points().map(|p| p.0).fold(0.0, f64::max)) * 1.05;
    let y1 = top(points().map(|p| p.1 + p.2).fold(0.0, f64::max)) * 1.1;
    png(path, (760, 520), |root| {
        let mut c = builder(root, chart.title)
            .build_cartesian_2d(0.0..x1, 0.0..y1)
            .map_err(drawing)?;
        axes(&mut c, chart, &|v| crate::app::maps::format_value(*v))?;
        draw_lines(&mut c, chart.series, false, chart.empty)
    })
}

/// One setting on an error chart: its expected error √(floor² + noise²(w)) against the
/// wall time w, its bias floor, and its measured points.
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// The bias floor (≥ 0).
    pub floor: f64,
    /// Whether the floor is resolved (drawn dashed only then).
    pub floor_resolved: bool,
    /// How its noise falls with the wall time of averaging (the price table's law).
    pub noise: crate::app::accuracy::prices::NoiseLaw,
    /// Measured (wall s, error, its standard error).
    pub points: Vec<(f64, f64, f64)>,
}

/// One panel of [`error_panels`].
pub struct Panel<'a> {
    /// Title above the panel.
    pub title: &'a str,
    /// Label of the x axis, with its unit.
    pub x_label: &'a str,
    /// Label of the y axis.
    pub y_label: &'a str,
    /// The settings.
    pub curves: &'a [Curve],
}

/// Writes log–log error charts side by side (760 × 560 px each) to `path`: for every
/// curve the expected error against wall time (solid), its bias floor (dashed, where
/// resolved: more time stops helping there) and the measured points with error bars.
pub fn error_panels(path: &Path, panels: &[Panel<'_>]) -> Result<(), CliError> {
    let width = 760 * panels.len().max(1) as u32;
    png(path, (width, 560), |root| {
        let areas = root.split_evenly((1, panels.len().max(1)));
        for (panel, area) in panels.iter().zip(&areas) {
            let walls = || {
                panel
                    .curves
                    .iter()
                    .flat_map(|c| c.points.iter().map(|p| p.0))
            };
            let (x0, x1) = decades(walls().map(|w| w / 3.0).chain(walls().map(|w| w * 30.0)));
            let (xa, xb) = (10f64.powi(x0), 10f64.powi(x1));
            // Every point, floor and where each curve ends on the right.
            let ys = panel.curves.iter().flat_map(|c| {
                c.points
                    .iter()
                    .map(|p| p.1)
                    .chain([c.floor, (c.floor.powi(2) + c.noise.noise2_after(xb)).sqrt()])
            });
            let (y0, y1) = decades(ys);
            let mut c = builder(area, panel.title)
                .build_cartesian_2d(
                    (xa..xb).log_scale(),
                    (10f64.powi(y0)..10f64.powi(y1)).log_scale(),
                )
                .map_err(drawing)?;
            let chart = Chart {
                title: panel.title,
                x_label: panel.x_label,
                y_label: panel.y_label,
                series: &[],
                empty: "",
            };
            axes(&mut c, &chart, &|v| format!("{v}"))?;
            for (k, curve) in panel.curves.iter().enumerate() {
                let col = COLOURS[k % COLOURS.len()];
                let line: Vec<(f64, f64)> = (0..=80)
                    .map(|i| {
                        let w = xa * (xb / xa).powf(f64::from(i) / 80.0);
                        (
                            w,
                            (curve.floor.powi(2) + curve.noise.noise2_after(w)).sqrt(),
                        )
                    })
                    .filter(|p| p.1.is_finite() && p.1 > 0.0)
                    .collect();
                c.draw_series(LineSeries::new(line, col.stroke_width(2)))
                    .map_err(drawing)?
                    .label(&curve.label)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
                    });
                if curve.floor_resolved && curve.floor > 0.0 {
                    c.draw_series(DashedLineSeries::new(
                        [(xa, curve.floor), (xb, curve.floor)],
                        8,
                        6,
                        col.stroke_width(1),
                    ))
                    .map_err(drawing)?;
                }
                let pts: Vec<&(f64, f64, f64)> = curve
                    .points
                    .iter()
                    .filter(|p| p.0 > 0.0 && p.1 > 0.0 && p.0.is_finite() && p.1.is_finite())
                    .collect();
                c.draw_series(
                    pts.iter()
                        .filter(|p| p.2.is_finite() && p.1 - p.2 > 0.0)
                        .map(|&&(x, y, e)| {
                            ErrorBar::new_vertical(x, y - e, y, y + e, col.stroke_width(1), 6)
                        }),
                )
                .map_err(drawing)?;
                c.draw_series(
                    pts.iter()
                        .map(|&&(x, y, _)| Circle::new((x, y), 3, col.filled())),
                )
                .map_err(drawing)?;
            }
            c.configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(BG.mix(0.85))
                .border_style(GRID)
                .label_font(text(13, FG))
                .draw()
                .map_err(drawing)?;
        }
        Ok(())
    })
}

/// The axes, labelled, ticks in the foreground colour, a faint grid.
fn axes<'a, 'b: 'a, X, Y>(
    c: &mut ChartContext<'a, Canvas<'b>, Cartesian2d<X, Y>>,
    chart: &Chart<'_>,
    format: &dyn Fn(&f64) -> String,
) -> Result<(), CliError>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    c.configure_mesh()
        .x_desc(chart.x_label)
        .y_desc(chart.y_label)
        .axis_desc_style(text(15, FG))
        .label_style(text(13, FG))
        .axis_style(FG)
        .bold_line_style(GRID)
        .light_line_style(BG)
        .x_label_formatter(format)
        .y_label_formatter(format)
        .draw()
        .map_err(drawing)
}

/// The series as lines with point markers and error bars, and their legend.
fn draw_lines<'a, 'b: 'a, X, Y>(
    c: &mut ChartContext<'a, Canvas<'b>, Cartesian2d<X, Y>>,
    series: &[Series],
    log: bool,
    empty: &str,
) -> Result<(), CliError>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for (k, s) in series.iter().enumerate() {
        let col = COLOURS[k % COLOURS.len()];
        let p = usable(s, log);
        c.draw_series(LineSeries::new(
            p.iter().map(|&(x, y, _)| (x, y)),
            col.stroke_width(2),
        ))
        .map_err(drawing)?
        .label(&s.label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
        c.draw_series(
            p.iter()
                .filter(|q| q.2 > 0.0 && (!log || q.1 - q.2 > 0.0))
                .map(|&(x, y, e)| {
                    ErrorBar::new_vertical(x, y - e, y, y + e, col.stroke_width(1), 6)
                }),
        )
        .map_err(drawing)?;
        c.draw_series(
            p.iter()
                .map(|&(x, y, _)| Circle::new((x, y), 3, col.filled())),
        )
        .map_err(drawing)?;
    }
    if series.iter().all(|s| usable(s, log).is_empty()) {
        let area = c.plotting_area().strip_coord_spec();
        let (w, h) = area.dim_in_pixel();
        let style = text(16, MUTED).pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Center,
        ));
        area.draw(&Text::new(empty, (w as i32 / 2, h as i32 / 2), style))
            .map_err(drawing)?;
    }
    c.configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(BG.mix(0.85))
        .border_style(GRID)
        .label_font(text(14, FG))
        .draw()
        .map_err(drawing)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decades_cover_the_data() {
        assert_eq!(decades([0.3, 7.0].into_iter()), (-1, 1));
        assert_eq!(decades([1.0].into_iter()), (0, 1));
        assert_eq!(decades([-1.0, f64::NAN].into_iter()), (0, 1));
    }

    #[test]
    fn the_embedded_font_draws_text() {
        let mut buf = vec![0u8; 200 * 40 * 3];
        {
            let root = Canvas(BitMapBackend::with_buffer(&mut buf, (200, 40))).into_drawing_area();
            root.draw_text("ν T/v0² ψ (mm)", &text(20, FG), (4, 4))
                .expect("draws");
            root.present().expect("presents");
        }
        let lit = buf.chunks(3).filter(|p| p[0] > 128).count();
        assert!(lit > 100, "{lit} lit pixels: no glyphs drawn");
    }
}
