//! What the root package's integration tests share: running the `grainbox` binary and a
//! fresh output directory for it. Each test binary uses a part of it.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the `grainbox` binary with `args`, whatever its exit code.
pub fn grainbox(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_grainbox"))
        .args(args)
        .output()
        .expect("grainbox runs")
}

/// Runs the `grainbox` binary with `args` and requires it to succeed.
pub fn grainbox_ok(args: &[&str]) -> Output {
    let out = grainbox(args);
    assert!(
        out.status.success(),
        "grainbox {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// An empty directory `name` under the tests' temporary directory (`CARGO_TARGET_TMPDIR`),
/// removed first if a previous run left it.
pub fn out_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("creates the output directory");
    dir
}

/// `path` as UTF-8, for an argument.
pub fn arg(path: &std::path::Path) -> &str {
    path.to_str().expect("a UTF-8 path")
}

/// A colour scale of the field maps (`grainbox::palette`), as read back from pixels.
#[derive(Clone, Copy, Debug)]
pub enum Palette {
    /// `palette::density`: black to yellow, r = g, b = 0.
    Density,
    /// `palette::temperature_between`: black to red, g = b = 0.
    Temperature,
}

impl Palette {
    /// The brightness (0–255) of pixel `p` if it is on this scale (±1 for rounding).
    fn level(self, p: &image::Rgba<u8>) -> Option<u8> {
        let [r, g, b, _] = p.0;
        let on = match self {
            Palette::Density => r.abs_diff(g) <= 1 && b <= 1,
            Palette::Temperature => g <= 1 && b <= 1,
        };
        on.then_some(r)
    }
}

/// What a map picture shows, read from its pixels: the map and its colour bar are the
/// pixels of one [`Palette`], in columns left to right: the map's cells, a gap, then the
/// bar (the last run of columns). Cells without data have `palette::NO_DATA` (grey)
/// instead, and cells too noisy to be data are faded towards it (off the palette).
pub struct MapPicture {
    /// Columns of the map (first, last), pixels.
    pub map_columns: (u32, u32),
    /// Width of the colour bar, pixels.
    pub bar_width: u32,
    /// Pixels of the map's rectangle (its columns, its first to last lit row).
    pub map_area: usize,
    /// Pixels of the map's rectangle on the palette (black included).
    pub map_pixels: usize,
    /// Distinct brightness levels among the map's pixels.
    pub levels: usize,
    /// Mean brightness (0–255) of the map's lower and upper half.
    pub lower_upper: (f64, f64),
    /// Pixels of the whole picture coloured as "no data".
    pub no_data: usize,
}

impl MapPicture {
    /// One line saying what was read, for assertion messages.
    pub fn describe(&self) -> String {
        let ((x0, x1), (lower, upper)) = (self.map_columns, self.lower_upper);
        format!(
            "map columns {x0}..={x1}, colour bar {} px, {} of {} map pixels on the palette, \
             {} levels, lower/upper half {lower:.1}/{upper:.1}, {} \"no data\" pixels",
            self.bar_width, self.map_pixels, self.map_area, self.levels, self.no_data
        )
    }
}

/// Reads the map picture at `path`, drawn in `palette`.
pub fn read_map_picture(path: &std::path::Path, palette: Palette) -> MapPicture {
    let image = image::open(path).expect("a PNG").to_rgba8();
    let level = |x: u32, y: u32| palette.level(image.get_pixel(x, y));
    // Columns with palette pixels (black background pixels aside: those with r > 0).
    let lit = |x: u32| (0..image.height()).any(|y| level(x, y).is_some_and(|v| v > 0));
    let columns: Vec<u32> = (0..image.width()).filter(|&x| lit(x)).collect();
    let mut runs: Vec<(u32, u32)> = Vec::new();
    for &x in &columns {
        match runs.last_mut() {
            Some(run) if run.1 + 1 == x => run.1 = x,
            _ => runs.push((x, x)),
        }
    }
    assert!(
        runs.len() >= 2,
        "{}: no map beside the colour bar (columns {runs:?})",
        path.display()
    );
    let bar = runs[runs.len() - 1];
    let map_columns = (runs[0].0, runs[runs.len() - 2].1);
    // The map's rows: those with a lit palette pixel in the map's columns.
    let rows: Vec<u32> = (0..image.height())
        .filter(|&y| (map_columns.0..=map_columns.1).any(|x| level(x, y).is_some_and(|v| v > 0)))
        .collect();
    let (top, bottom) = (rows[0], rows[rows.len() - 1]);
    let mut levels = [false; 256];
    let (mut sums, mut counts) = ([0.0; 2], [0usize; 2]);
    for y in top..=bottom {
        let half = usize::from(y > (top + bottom) / 2);
        for x in map_columns.0..=map_columns.1 {
            if let Some(v) = level(x, y) {
                levels[usize::from(v)] = true;
                sums[half] += f64::from(v);
                counts[half] += 1;
            }
        }
    }
    let no_data = image
        .pixels()
        .filter(|p| p.0[..3] == grainbox::palette::NO_DATA)
        .count();
    MapPicture {
        map_columns,
        bar_width: bar.1 - bar.0 + 1,
        map_area: ((map_columns.1 - map_columns.0 + 1) * (bottom - top + 1)) as usize,
        map_pixels: counts[0] + counts[1],
        levels: levels.iter().filter(|&&l| l).count(),
        lower_upper: (sums[1] / counts[1] as f64, sums[0] / counts[0] as f64),
        no_data,
    }
}
