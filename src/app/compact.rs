//! Small screens and touch (phones, tablets): below [`COMPACT_WIDTH`] × [`COMPACT_HEIGHT`]
//! the side panel becomes a drawer, closed at first and opened from a slim bar over the
//! view that also carries the few readouts that matter; the plots are left out; every
//! control is at least [`TOUCH_HEIGHT`] tall, for a finger. The view then takes the
//! whole screen but for that bar.

use egui::{RichText, Style, Ui, Vec2};

use super::places::css_rect;
use super::present::class_readouts;
use super::session::Session;

/// Screens narrower than this are compact, points (a tablet in portrait, 768, is).
pub const COMPACT_WIDTH: f32 = 900.0;
/// Screens lower than this are compact too, points (a phone in landscape, 390, is).
pub const COMPACT_HEIGHT: f32 = 500.0;
/// Least height of a control on a compact screen, points (a fingertip).
pub const TOUCH_HEIGHT: f32 = 32.0;
/// Width of the open drawer, points.
pub const DRAWER_W: f32 = 320.0;

/// Whether a screen of `size` points is compact.
pub fn is_compact(size: Vec2) -> bool {
    size.x < COMPACT_WIDTH || size.y < COMPACT_HEIGHT
}

/// Makes every control of `style` at least [`TOUCH_HEIGHT`] tall, with room between.
pub fn touch_style(style: &mut Style) {
    let s = &mut style.spacing;
    s.interact_size.y = s.interact_size.y.max(TOUCH_HEIGHT);
    s.button_padding.y = s.button_padding.y.max(8.0);
    s.item_spacing.y = s.item_spacing.y.max(6.0);
    s.icon_width = s.icon_width.max(20.0);
    s.icon_width_inner = s.icon_width_inner.max(12.0);
}

/// The slim bar: the drawer's button, play/pause, and the readouts that matter.
pub fn bar(ui: &mut Ui, session: &mut Session, open: &mut bool) {
    ui.horizontal_wrapped(|ui| {
        let label = if *open { "close" } else { "controls" };
        let button = ui
            .button(label)
            .on_hover_text("the side panel with every control");
        if button.clicked() {
            *open = !*open;
        }
        let places = &mut session.places;
        places.drawer_button = Some(css_rect(button.rect, ui.ctx().zoom_factor()));
        places.drawer_open = Some(*open);
        let running = session.settings.running;
        if ui.button(if running { "pause" } else { "play" }).clicked() {
            session.settings.running = !running;
        }
        for text in class_readouts(&session.a) {
            ui.label(RichText::new(text));
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phones_and_tablets_are_compact_and_a_projector_is_not() {
        for (w, h) in [(390.0, 844.0), (844.0, 390.0), (768.0, 1024.0)] {
            assert!(is_compact(Vec2::new(w, h)), "{w}×{h}");
        }
        for (w, h) in [(1024.0, 768.0), (1920.0, 1080.0), (1400.0, 900.0)] {
            assert!(!is_compact(Vec2::new(w, h)), "{w}×{h}");
        }
    }
}
