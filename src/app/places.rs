//! [`Places`]: where some controls and the box were drawn in the last frame, so that a
//! test can aim real pointer and touch events at them (`window.grainbox.status()` reports
//! them as `sliders`, `drawer_button`, `drawer_open` and `box`; see
//! [`super::session::Session::status`]).
//!
//! Rectangles are `[x0, y0, x1, y1]` in CSS pixels: egui points times the zoom factor
//! (eframe's web build makes a point one CSS pixel at zoom 1; natively and in the
//! kittest harness they are points).

use std::collections::BTreeMap;

use egui::style::HandleShape;
use egui::{Rect, Response, Ui};
use serde::Serialize;

use grainbox_core::ParamKey;

/// Where a parameter's slider was drawn, and what its rail stands for.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SliderPlace {
    /// The rail, handles included: `[x0, y0, x1, y1]`, CSS px. A press anywhere on it
    /// moves the handle there; the handle's centre travels along the middle row.
    pub rect: [f32; 4],
    /// The x of the handle's centre at `min` and at `max`, CSS px (the rail inset by half
    /// a handle at each end, as egui 0.37 places it).
    pub travel: [f32; 2],
    /// The value at the left end of the rail.
    pub min: f64,
    /// The value at the right end of the rail.
    pub max: f64,
    /// Whether the values are spread logarithmically along the rail (else linearly).
    pub log: bool,
    /// Whether the slider takes whole numbers only (counts, such as N).
    pub integer: bool,
    /// The value the slider showed.
    pub value: f64,
    /// Whether the whole rail lay inside the visible part of its panel (not scrolled
    /// away or cut off).
    pub visible: bool,
}

impl SliderPlace {
    /// The x of the handle's centre for `value` (clamped to the rail), CSS px: the
    /// inverse of how egui maps a position to a value (linear, or log10 for `log`, whose
    /// ends are both positive here).
    pub fn x_of(&self, value: f64) -> f32 {
        let t = if self.log {
            (value.max(self.min).ln() - self.min.ln()) / (self.max.ln() - self.min.ln())
        } else {
            (value - self.min) / (self.max - self.min)
        };
        let [a, b] = self.travel;
        a + (b - a) * t.clamp(0.0, 1.0) as f32
    }

    /// The middle row of the rail, CSS px: where a pointer presses it.
    pub fn y(&self) -> f32 {
        0.5 * (self.rect[1] + self.rect[3])
    }
}

/// What a slider's row of the parameter table says, as [`Places::record_slider`] needs it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SliderRow {
    /// The parameter.
    pub key: ParamKey,
    /// The rail's ends.
    pub range: (f64, f64),
    /// Logarithmic rail.
    pub log: bool,
    /// Whole numbers only.
    pub integer: bool,
    /// The value shown.
    pub value: f64,
}

/// Where things were drawn in the last frame; cleared at the start of each frame
/// ([`Places::clear`]), so that only what that frame drew is listed.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Places {
    /// The parameter sliders drawn, by parameter key (`tilt`, `freq`, `n`, `alpha_w`, …).
    pub sliders: BTreeMap<&'static str, SliderPlace>,
    /// The button that opens and closes the small-screen drawer, CSS px; `None` unless
    /// the screen is compact (the slim bar is shown).
    pub drawer_button: Option<[f32; 4]>,
    /// Whether the small-screen drawer is open; `None` unless the screen is compact.
    pub drawer_open: Option<bool>,
    /// A's box as the view shows it (walls, base and the cut), CSS px: the first pane's.
    #[serde(rename = "box")]
    pub sim_box: Option<[f32; 4]>,
}

/// `rect` as `[x0, y0, x1, y1]` in CSS px, for a context zoomed by `zoom`.
pub fn css_rect(rect: Rect, zoom: f32) -> [f32; 4] {
    [
        rect.min.x * zoom,
        rect.min.y * zoom,
        rect.max.x * zoom,
        rect.max.y * zoom,
    ]
}

impl Places {
    /// Forgets what the previous frame drew.
    pub fn clear(&mut self) {
        self.sliders.clear();
        self.drawer_button = None;
        self.drawer_open = None;
        self.sim_box = None;
    }

    /// Records the slider of `spec` that `response` (of `ui.add(Slider)`) answered for.
    /// The response covers the rail, the number and the caption; the rail is the widget
    /// that the response's id names (the slider's own allocation, read back from egui),
    /// else the start of the response as wide as `slider_width`.
    pub fn record_slider(&mut self, ui: &Ui, response: &Response, spec: SliderRow) {
        let rail = ui
            .ctx()
            .read_response(response.id)
            .map(|r| r.rect)
            .filter(|r| r.width() <= response.rect.width() + 0.5)
            .unwrap_or_else(|| {
                let mut r = response.rect;
                r.max.x = r.min.x + ui.spacing().slider_width;
                r
            });
        // egui 0.37's SliderGeometry::position_range: the rail inset by the handle's half
        // width, height / 2.5 (times the aspect ratio of a rectangular handle).
        let radius = rail.height() / 2.5;
        let inset = match ui.visuals().handle_shape {
            HandleShape::Circle => radius,
            HandleShape::Rect { aspect_ratio } => radius * aspect_ratio,
        };
        let zoom = ui.ctx().zoom_factor();
        let place = SliderPlace {
            rect: css_rect(rail, zoom),
            travel: [(rail.min.x + inset) * zoom, (rail.max.x - inset) * zoom],
            min: spec.range.0,
            max: spec.range.1,
            log: spec.log,
            integer: spec.integer,
            value: spec.value,
            visible: ui.clip_rect().contains_rect(rail),
        };
        self.sliders.insert(spec.key.name(), place);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn place(log: bool, (min, max): (f64, f64)) -> SliderPlace {
        SliderPlace {
            rect: [100.0, 10.0, 300.0, 30.0],
            travel: [106.0, 294.0],
            min,
            max,
            log,
            integer: false,
            value: min,
            visible: true,
        }
    }

    #[test]
    fn x_of_spans_the_travel_linearly_or_by_decades() {
        let lin = place(false, (0.0, 1.0));
        assert_eq!(lin.x_of(0.0), 106.0);
        assert_eq!(lin.x_of(1.0), 294.0);
        assert_eq!(lin.x_of(0.5), 200.0);
        assert_eq!(lin.x_of(7.0), 294.0, "clamped");
        let log = place(true, (1.0, 10_000.0));
        assert_eq!(log.x_of(1.0), 106.0);
        assert!(
            (log.x_of(100.0) - 200.0).abs() < 1e-3,
            "{}",
            log.x_of(100.0)
        );
        assert_eq!(log.y(), 20.0);
    }
}
