//! The lesson's bar under the view: the step's title, its caption, what to look at, and
//! previous / next (also the left and right arrows and Page Up / Page Down, as a
//! presenter's clicker sends them). The steps themselves are data ([`super::lesson`]).

use egui::{RichText, Ui};

use super::lesson::{STEPS, TITLE};
use super::present::{BODY, SCALE};
use super::session::Session;

/// The bar for the step being shown (nothing without a lesson); `big` in presentation
/// mode.
pub fn show(ui: &mut Ui, session: &mut Session, big: bool) {
    let Some(k) = session.settings.lesson else {
        return;
    };
    let Some(step) = STEPS.get(k) else {
        return;
    };
    let size = if big { SCALE * BODY } else { 1.15 * BODY };
    let mut go = None;
    ui.add_space(4.0);
    ui.horizontal_wrapped(|ui| {
        if ui
            .add_enabled(
                k > 0,
                egui::Button::new(RichText::new("‹ previous").size(size)),
            )
            .on_hover_text("key: left arrow or Page Up")
            .clicked()
        {
            go = Some(k - 1);
        }
        let last = k + 1 == STEPS.len();
        let next = if last { "end" } else { "next ›" };
        if ui
            .button(RichText::new(next).size(size))
            .on_hover_text("key: right arrow or Page Down")
            .clicked()
        {
            go = Some(k + 1);
        }
        ui.label(
            RichText::new(format!(
                "{TITLE}  ·  step {} of {}: {}",
                k + 1,
                STEPS.len(),
                step.title
            ))
            .size(size)
            .strong(),
        );
    });
    ui.label(RichText::new(step.caption).size(size));
    ui.label(
        RichText::new(format!("Look at: {}", step.look))
            .size(0.85 * size)
            .italics(),
    );
    ui.add_space(4.0);
    if let Some(k) = go {
        session.lesson_step(k);
    }
}
