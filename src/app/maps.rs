//! Density and temperature maps as egui textures (one [`ColorImage`] pixel per field
//! cell, updated with `TextureHandle::set` when a new snapshot arrives), and their colour
//! bars.

use egui::epaint::{Mesh, Vertex, WHITE_UV};
use egui::{Align2, Color32, ColorImage, FontId, Painter, Rect, TextureHandle, TextureOptions};

use super::accuracy;
use super::measure::Snapshot;
use super::transform::BoxTransform;
use crate::map_scale::MapScale;
use crate::palette;
use grainbox_measure::display::{Significance, robust_range};
use grainbox_measure::fields::Fields;

/// Which field a map shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MapKind {
    /// Packing fraction ν, black → yellow.
    Density,
    /// Temperature T/v0², black → red.
    Temperature,
    /// Relative standard error of ν per cell, SE(ν)/ν in % (logarithmic scale, see
    /// [`accuracy::error_colour`]).
    DensityError,
    /// Relative standard error of T per cell, SE(T)/T in %.
    TemperatureError,
}

impl MapKind {
    /// Label of the colour bar, with its unit.
    pub fn label(self) -> &'static str {
        match self {
            MapKind::Density => "ν",
            MapKind::Temperature => "T/v0²",
            MapKind::DensityError => "SE(ν)/ν %",
            MapKind::TemperatureError => "SE(T)/T %",
        }
    }

    /// The map of the same field showing its relative standard error (`stderr`) or its
    /// value.
    pub fn with_error(self, stderr: bool) -> Self {
        match (self, stderr) {
            (MapKind::Density | MapKind::DensityError, false) => MapKind::Density,
            (MapKind::Density | MapKind::DensityError, true) => MapKind::DensityError,
            (MapKind::Temperature | MapKind::TemperatureError, false) => MapKind::Temperature,
            (MapKind::Temperature | MapKind::TemperatureError, true) => MapKind::TemperatureError,
        }
    }

    /// Whether the map shows a standard error (else a value).
    pub fn is_error(self) -> bool {
        matches!(self, MapKind::DensityError | MapKind::TemperatureError)
    }

    /// The mapped value of cell `k` (NaN without data).
    pub fn value(self, f: &Fields, k: usize) -> f64 {
        match self {
            MapKind::Density => f.nu[k],
            MapKind::Temperature => {
                if f.v0_sq > 0.0 {
                    f.temperature[k] / f.v0_sq
                } else {
                    f64::NAN
                }
            }
            // Only where the cell is valid: a few samples give no meaningful error.
            MapKind::DensityError if f.valid[k] && f.nu[k] > 0.0 => {
                100.0 * f.stderr_nu[k] / f.nu[k]
            }
            MapKind::TemperatureError if f.valid[k] && f.temperature[k] > 0.0 => {
                100.0 * f.stderr_t[k] / f.temperature[k]
            }
            MapKind::DensityError | MapKind::TemperatureError => f64::NAN,
        }
    }

    /// The colour range: the robust range of the cells that are data
    /// ([`grainbox_measure::display::robust_range`]: 2nd to 98th percentile of the cells
    /// whose relative error is at most 25 %), so that the noise of nearly empty cells does
    /// not set the scale; the errors on the fixed scale [`accuracy::ERROR_SCALE`] (so that
    /// maps compare over time).
    pub fn range(self, f: &Fields) -> (f64, f64) {
        let robust = |kind| {
            robust_range(f, kind, |c| self.value(f, c))
                .map(|(lo, hi)| {
                    if hi > lo {
                        (lo, hi)
                    } else {
                        (lo, lo + lo.abs().max(1e-12))
                    }
                })
                .unwrap_or((0.0, 1.0))
        };
        match self {
            MapKind::Density => robust(Significance::Density),
            MapKind::Temperature => robust(Significance::Temperature),
            MapKind::DensityError | MapKind::TemperatureError => accuracy::ERROR_SCALE,
        }
    }

    /// How the colour bar maps values, in a few words (shown under it).
    pub fn mapping(self) -> &'static str {
        if self.is_error() {
            "log scale"
        } else {
            "linear, 2–98 %\nof cells ±25 %;\ngrey: noisier"
        }
    }

    /// Opacity of cell `k` on this map, in [0, 1]: 1 where the cell is data, fading out
    /// where its relative error exceeds the limit (the error maps show every valid cell).
    pub fn opacity(self, f: &Fields, k: usize) -> f64 {
        match self {
            MapKind::Density => Significance::Density.opacity(f, k),
            MapKind::Temperature => Significance::Temperature.opacity(f, k),
            MapKind::DensityError | MapKind::TemperatureError => 1.0,
        }
    }

    /// Colour of `v` on the range `lo..hi` of colour scale `scale` (grey for NaN: no
    /// data; the error maps keep their own scale).
    pub fn colour(self, scale: MapScale, v: f64, lo: f64, hi: f64) -> Color32 {
        let s = if hi > lo {
            (v - lo) / (hi - lo)
        } else {
            f64::from(u8::from(v > lo))
        };
        let [r, g, b] = match self {
            MapKind::Density => scale.at(s, |s| palette::density(s, 0.0, 1.0)),
            MapKind::Temperature => scale.at(s, |s| palette::temperature_between(s, 0.0, 1.0)),
            MapKind::DensityError | MapKind::TemperatureError => {
                return accuracy::error_colour(v);
            }
        };
        Color32::from_rgb(r, g, b)
    }

    /// Colour of cell `k` on the scale `lo..hi` (from [`MapKind::range`]): its value's
    /// colour, faded towards the "no data" grey as far as it is too noisy to be data
    /// ([`MapKind::opacity`]); `None` outside the box. The app's maps and the command
    /// line's PNGs colour their cells with it.
    pub fn cell_colour(
        self,
        scale: MapScale,
        f: &Fields,
        k: usize,
        (lo, hi): (f64, f64),
    ) -> Option<Color32> {
        if f.open_area[k] <= 0.0 {
            return None;
        }
        let c = self.colour(scale, self.value(f, k), lo, hi);
        let a = self.opacity(f, k) as f32;
        Some(if a < 1.0 {
            // Fade into the "no data" grey: a noisy cell is not a low value.
            let [r, g, b] = palette::NO_DATA;
            Color32::from_rgb(r, g, b).lerp_to_gamma(c, 0.25 * a)
        } else {
            c
        })
    }

    /// The value at `u` (0 = bottom … 1 = top) up the colour bar of `lo..hi`: linear for
    /// the values, logarithmic for the errors.
    pub fn bar_value(self, u: f64, (lo, hi): (f64, f64)) -> f64 {
        if self.is_error() {
            accuracy::error_at(u)
        } else {
            lo + u * (hi - lo)
        }
    }
}

/// The map of `kind` as an image: row 0 at the top (the highest cells), cells outside the
/// box transparent, cells without data grey, cells too noisy to be data faded out
/// ([`MapKind::opacity`]); coloured on `scale`.
pub fn map_image(f: &Fields, kind: MapKind, scale: MapScale) -> ColorImage {
    let range = kind.range(f);
    let mut pixels = Vec::with_capacity(f.nx * f.ny);
    for row in 0..f.ny {
        let iy = f.ny - 1 - row;
        for ix in 0..f.nx {
            let k = iy * f.nx + ix;
            pixels.push(
                kind.cell_colour(scale, f, k, range)
                    .unwrap_or(Color32::TRANSPARENT),
            );
        }
    }
    ColorImage::new([f.nx.max(1), f.ny.max(1)], pixels)
}

/// The screen rectangle the field grid covers.
pub fn grid_rect(f: &Fields, t: &BoxTransform) -> Rect {
    let half = 0.5 * f.cell;
    let x0 = f.x.first().copied().unwrap_or(0.0) - half;
    let x1 = f.x.last().copied().unwrap_or(0.0) + half;
    let y0 = f.y.first().copied().unwrap_or(0.0) - half;
    let y1 = f.y.last().copied().unwrap_or(0.0) + half;
    t.rect(x0, x1, y0, y1)
}

/// One map texture that follows a world's snapshots (and the colour scale).
#[derive(Default)]
pub struct MapTexture {
    handle: Option<TextureHandle>,
    version: Option<(u64, MapScale)>,
}

impl MapTexture {
    /// The texture of `kind` for `snap` on `scale`, uploaded again only when `snap` or
    /// the scale is new.
    pub fn update(
        &mut self,
        ctx: &egui::Context,
        name: &str,
        snap: &Snapshot,
        (kind, scale): (MapKind, MapScale),
    ) -> &TextureHandle {
        let options = TextureOptions::NEAREST;
        if self.version != Some((snap.version, scale)) {
            let image = map_image(&snap.fields, kind, scale);
            match &mut self.handle {
                Some(h) => h.set(image, options),
                None => self.handle = Some(ctx.load_texture(name, image, options)),
            }
            self.version = Some((snap.version, scale));
        }
        self.handle.get_or_insert_with(|| {
            ctx.load_texture(name, map_image(&snap.fields, kind, scale), options)
        })
    }
}

/// Paints the texture over the field grid.
pub fn draw_map(painter: &Painter, tex: &TextureHandle, f: &Fields, t: &BoxTransform) {
    let mut mesh = Mesh::with_texture(tex.id());
    mesh.add_rect_with_uv(
        grid_rect(f, t),
        Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
        Color32::WHITE,
    );
    painter.add(mesh);
}

/// A vertical colour bar in `rect` from `lo` (bottom) to `hi` (top) on `scale`, with
/// its label.
pub fn colour_bar(
    painter: &Painter,
    rect: Rect,
    (kind, scale): (MapKind, MapScale),
    (lo, hi): (f64, f64),
) {
    let bar = Rect::from_min_max(
        rect.min + egui::vec2(0.0, 16.0),
        rect.max - egui::vec2(0.0, 34.0),
    );
    let bar = Rect::from_min_size(bar.min, egui::vec2(bar.width().min(12.0), bar.height()));
    let steps = 32;
    let mut mesh = Mesh::default();
    for i in 0..=steps {
        let u = i as f32 / steps as f32;
        let y = bar.bottom() - u * bar.height();
        let c = kind.colour(scale, kind.bar_value(f64::from(u), (lo, hi)), lo, hi);
        let base = mesh.vertices.len() as u32;
        for x in [bar.left(), bar.right()] {
            mesh.vertices.push(Vertex {
                pos: egui::pos2(x, y),
                uv: WHITE_UV,
                color: c,
            });
        }
        if i > 0 {
            mesh.indices
                .extend_from_slice(&[base - 2, base - 1, base, base - 1, base + 1, base]);
        }
    }
    painter.add(mesh);
    let text = Color32::from_gray(220);
    let font = FontId::proportional(11.0);
    painter.text(
        egui::pos2(bar.left(), rect.top()),
        Align2::LEFT_TOP,
        kind.label(),
        font.clone(),
        text,
    );
    painter.text(
        egui::pos2(bar.right() + 2.0, bar.top()),
        Align2::LEFT_CENTER,
        format_value(hi),
        font.clone(),
        text,
    );
    painter.text(
        egui::pos2(bar.right() + 2.0, bar.bottom()),
        Align2::LEFT_CENTER,
        format_value(lo),
        font.clone(),
        text,
    );
    if kind.is_error() {
        // A logarithmic scale needs its middle marked.
        painter.text(
            egui::pos2(bar.right() + 2.0, bar.center().y),
            Align2::LEFT_CENTER,
            format_value(kind.bar_value(0.5, (lo, hi))),
            font,
            text,
        );
    }
    painter.text(
        egui::pos2(bar.left(), bar.bottom() + 10.0),
        Align2::LEFT_TOP,
        kind.mapping(),
        FontId::proportional(9.0),
        Color32::from_gray(170),
    );
}

/// A short number for a colour bar (3 significant digits).
pub fn format_value(v: f64) -> String {
    if v == 0.0 {
        "0".to_owned()
    } else if (1e-3..1e4).contains(&v.abs()) {
        let digits = (2 - v.abs().log10().floor() as i32).max(0) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.2e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_bar_values_shortly() {
        assert_eq!(format_value(0.0812), "0.0812");
        assert_eq!(format_value(0.5), "0.500");
        assert_eq!(format_value(12.34), "12.3");
        assert_eq!(format_value(2.5e-5), "2.50e-5");
    }
}
