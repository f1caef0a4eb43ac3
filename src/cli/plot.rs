//! A log–log line chart drawn by hand into an image (axes, decade ticks, one coloured
//! line per series with point markers, a legend), in the style of the other PNGs.

use std::path::Path;

use image::{Rgb, RgbImage};

use super::CliError;
use super::fields_out::{CHAR_H, CHAR_W, fmt_num, line, put, text};

/// Line colours of the series, in order.
pub const COLOURS: [[u8; 3]; 8] = [
    [230, 80, 60],
    [60, 150, 230],
    [90, 200, 90],
    [230, 190, 50],
    [190, 90, 220],
    [80, 210, 210],
    [240, 140, 190],
    [240, 240, 240],
];

/// One line of a chart: its legend label and its (x, y) points (non-positive or
/// non-finite points are skipped on log axes).
pub struct Series {
    /// Legend text (the bitmap font has upper-case letters, digits and `.,:-+/%=^()`).
    pub label: String,
    /// Points in data units.
    pub points: Vec<(f64, f64)>,
}

/// A 5 × 5 point marker centred on (x, y), pixels.
pub fn marker(img: &mut RgbImage, x: f64, y: f64, colour: [u8; 3]) {
    for dx in -2..=2 {
        for dy in -2..=2 {
            put(img, x as i64 + dx, y as i64 + dy, colour);
        }
    }
}

/// A legend entry with its top-left corner at (x, y), pixels: a short line in `colour`,
/// then `label`.
pub fn legend_entry(img: &mut RgbImage, x: i64, y: i64, label: &str, colour: [u8; 3]) {
    line(
        img,
        x as f64,
        (y + 5) as f64,
        (x + 20) as f64,
        (y + 5) as f64,
        colour,
    );
    text(img, x + 26, y, label, colour);
}

/// Decade range [10^lo, 10^hi] covering `v` (at least one decade).
fn decades(v: impl Iterator<Item = f64>) -> (i32, i32) {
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

/// Writes a log–log chart of `series` to `path` (PNG).
pub fn loglog(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), CliError> {
    let (w, h) = (900u32, 560u32);
    let (l, r, t, b) = (80.0, 230.0, 56.0, 60.0);
    let bg = [20, 20, 24];
    let fg = [230, 230, 230];
    let grid = [55, 55, 62];
    let mut img = RgbImage::from_pixel(w, h, Rgb(bg));
    let pts = || {
        series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .filter(|p| p.0 > 0.0 && p.1 > 0.0 && p.0.is_finite() && p.1.is_finite())
    };
    let (x0, x1) = decades(pts().map(|p| p.0));
    let (y0, y1) = decades(pts().map(|p| p.1));
    let (pw, ph) = (w as f64 - l - r, h as f64 - t - b);
    let to = |x: f64, y: f64| {
        let fx = (x.log10() - x0 as f64) / (x1 - x0) as f64;
        let fy = (y.log10() - y0 as f64) / (y1 - y0) as f64;
        (l + fx * pw, t + ph - fy * ph)
    };
    text(&mut img, l as i64, 10, title, fg);
    // Grid lines at 1, 2, 5 × 10^k, labels at the decades.
    for k in x0..=x1 {
        for m in [1.0, 2.0, 5.0] {
            let v = m * 10f64.powi(k);
            if k == x1 && m > 1.0 {
                break;
            }
            let (px, _) = to(v, 10f64.powi(y0));
            line(&mut img, px, t, px, t + ph, grid);
            if m == 1.0 {
                let s = fmt_num(v);
                let half = (s.len() as u32 * CHAR_W / 2) as i64;
                text(&mut img, px as i64 - half, (t + ph + 8.0) as i64, &s, fg);
            }
        }
    }
    for k in y0..=y1 {
        for m in [1.0, 2.0, 5.0] {
            let v = m * 10f64.powi(k);
            if k == y1 && m > 1.0 {
                break;
            }
            let (_, py) = to(10f64.powi(x0), v);
            line(&mut img, l, py, l + pw, py, grid);
            if m == 1.0 {
                let s = fmt_num(v);
                let width = (s.len() as u32 * CHAR_W) as i64;
                text(
                    &mut img,
                    l as i64 - 8 - width,
                    py as i64 - CHAR_H as i64 / 2,
                    &s,
                    fg,
                );
            }
        }
    }
    line(&mut img, l, t, l, t + ph, fg);
    line(&mut img, l, t + ph, l + pw, t + ph, fg);
    let xw = (x_label.len() as u32 * CHAR_W) as f64;
    text(
        &mut img,
        (l + 0.5 * (pw - xw)) as i64,
        (t + ph + 30.0) as i64,
        x_label,
        fg,
    );
    text(&mut img, 8, (t - 24.0) as i64, y_label, fg);
    for (k, s) in series.iter().enumerate() {
        let col = COLOURS[k % COLOURS.len()];
        let mut p: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0 > 0.0 && p.1 > 0.0 && p.0.is_finite() && p.1.is_finite())
            .collect();
        p.sort_by(|a, b| a.0.total_cmp(&b.0));
        for pair in p.windows(2) {
            let (a, b) = (to(pair[0].0, pair[0].1), to(pair[1].0, pair[1].1));
            line(&mut img, a.0, a.1, b.0, b.1, col);
        }
        for q in &p {
            let (px, py) = to(q.0, q.1);
            marker(&mut img, px, py, col);
        }
        let ly = t as i64 + 10 + k as i64 * (CHAR_H as i64 + 10);
        legend_entry(&mut img, (l + pw + 20.0) as i64, ly, &s.label, col);
    }
    img.save(path)
        .map_err(|e| CliError::Io(format!("cannot write {}: {e}", path.display())))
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
}
