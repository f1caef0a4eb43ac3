//! Presentation mode (for a projector): the side panel folds into a strip of a few
//! buttons (it can be opened again), the plots are hidden, and the readouts that matter
//! to a class (phase, rolls, intensity, the parameter changed last) sit above the view
//! in text [`SCALE`] times the usual size; the view's own labels grow with them.

use egui::{FontId, RichText, Ui};

use super::measure::Phase;
use super::session::Session;
use super::world::World;
use grainbox_measure::analysis::SideFlow;

/// How much larger the text is than usual.
pub const SCALE: f32 = 2.0;
/// The usual size of the readouts' text, points (egui's body text).
pub const BODY: f32 = 14.0;
/// Width of the folded panel, points.
pub const STRIP_W: f32 = 96.0;
/// Size of the folded panel's words, points.
pub const STRIP_TEXT: f32 = 20.0;

/// The readouts of one simulation in words, for a class: "converged", "2 rolls, sinking
/// at both walls", "intensity 27.1 ± 0.4 mm/s".
pub fn class_readouts(w: &World) -> Vec<String> {
    let phase = match w.phase() {
        Phase::Converged => "converged".to_owned(),
        p => format!("{}…", p.as_str()),
    };
    let mut out = vec![phase];
    if let Some(s) = w.measure.snapshot() {
        let c = &s.convection;
        let rolls = match c.cells {
            0 => "no rolls".to_owned(),
            1 => "1 roll".to_owned(),
            n => format!("{n} rolls"),
        };
        let sides = match (c.cells, c.side_flow) {
            (0, _) => "",
            (_, SideFlow::Down) => ", sinking at the walls",
            (_, SideFlow::Up) => ", rising at the walls",
            _ => "",
        };
        out.push(format!("{rolls}{sides}"));
        if c.intensity.is_finite() {
            let e = if c.intensity_err.is_finite() {
                format!(" ± {:.1}", c.intensity_err)
            } else {
                String::new()
            };
            out.push(format!("intensity {:.1}{e} mm/s", c.intensity.max(0.0)));
        }
    }
    out
}

/// The parameter changed last, as "wall restitution α_w = 0.75".
pub fn last_change(session: &Session) -> Option<String> {
    param_text(&session.settings.params, session.last_change?)
}

/// `key`'s value in `params` with its label and unit: "frequency f = 45 Hz".
pub fn param_text(
    params: &grainbox_core::SimParams,
    key: grainbox_core::ParamKey,
) -> Option<String> {
    let spec = key.spec();
    let v = params.resolved(key)?;
    let unit = if spec.unit.is_empty() {
        String::new()
    } else {
        format!(" {}", spec.unit)
    };
    Some(format!("{} = {}{unit}", spec.label, trim(v)))
}

/// `v` with at most 3 decimals and no trailing zeros.
fn trim(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_owned()
}

/// The large readouts bar.
pub fn readouts(ui: &mut Ui, session: &Session) {
    let size = SCALE * BODY;
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 0.6 * size;
        let worlds = std::iter::once(("A", &session.a)).chain(session.b.as_ref().map(|b| ("B", b)));
        for (name, w) in worlds {
            if session.b.is_some() {
                ui.label(RichText::new(name).size(size).strong());
            }
            for text in class_readouts(w) {
                ui.label(RichText::new(text).size(size));
            }
        }
        if let Some(change) = last_change(session) {
            ui.label(
                RichText::new(change)
                    .size(size)
                    .strong()
                    .color(ui.visuals().warn_fg_color),
            );
        }
        if !session.settings.running {
            ui.label(RichText::new("paused").size(size).strong());
        }
    });
}

/// The folded panel: open it, play/pause, reset, the keys (on hover), leave
/// presentation mode. (Words, not symbols: the app's one font has no ▶ or ✕.)
pub fn strip(ui: &mut Ui, session: &mut Session, open: &mut bool) {
    let big = |text: &str| RichText::new(text).font(FontId::proportional(STRIP_TEXT));
    ui.vertical_centered_justified(|ui| {
        let (label, hover) = if *open {
            ("«", "fold the panel")
        } else {
            ("»", "open the panel")
        };
        if ui.button(big(label)).on_hover_text(hover).clicked() {
            *open = !*open;
        }
        let running = session.settings.running;
        let play = if running { "pause" } else { "play" };
        if ui
            .button(big(play))
            .on_hover_text("space: pause or play")
            .clicked()
        {
            session.settings.running = !running;
        }
        if ui
            .button(big("reset"))
            .on_hover_text("r: start again from t = 0")
            .clicked()
        {
            session.restart();
        }
        ui.label(big("keys")).on_hover_text(super::keys::summary());
        if ui
            .button(big("exit"))
            .on_hover_text("p: leave presentation mode")
            .clicked()
        {
            session.settings.present = false;
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::state::Settings;
    use grainbox_core::ParamKey;

    #[test]
    fn the_class_readouts_say_what_the_view_shows() {
        let mut small = Settings::default();
        small.params.n = 300;
        let mut other = Session::new(small);
        other.set(ParamKey::Freq, 40.0).expect("valid");
        assert_eq!(last_change(&other).as_deref(), Some("frequency f = 40 Hz"));
        let mut session = Session::new(Settings::default());
        assert_eq!(class_readouts(&session.a), vec!["settling…".to_owned()]);
        assert_eq!(last_change(&session), None);
        session.set(ParamKey::AlphaW, 0.75).expect("valid");
        assert_eq!(
            last_change(&session).as_deref(),
            Some("wall restitution α_w = 0.75")
        );
        session.run_until_picture(200.0).expect("no stall");
        let r = class_readouts(&session.a);
        assert_eq!(r[0], "converged");
        assert_eq!(r[1], "2 rolls, sinking at the walls", "{r:?}");
        assert!(
            r[2].starts_with("intensity ") && r[2].ends_with(" mm/s"),
            "{r:?}"
        );
    }
}
