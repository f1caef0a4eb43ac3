//! Keyboard shortcuts: space = play/pause, r = reset, s = step. Ignored while a text
//! field has focus (typing a value must not pause the run).

use egui::Key;

use super::session::Session;

/// Applies the shortcuts pressed this frame.
pub fn handle(ctx: &egui::Context, session: &mut Session) {
    if ctx.text_edit_focused() {
        return;
    }
    let (space, r, s) = ctx.input(|i| {
        let plain = i.modifiers.is_none();
        (
            plain && i.key_pressed(Key::Space),
            plain && i.key_pressed(Key::R),
            plain && i.key_pressed(Key::S),
        )
    });
    if space {
        session.settings.running = !session.settings.running;
    }
    if r {
        session.restart();
    }
    if s {
        session.settings.running = false;
        session.step_once();
    }
}
