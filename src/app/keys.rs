//! Keyboard shortcuts (docs/app.md lists them): space = play/pause, r = reset, s = step;
//! t, f, n, w raise the tilt, the frequency, N and α_w by one step ([`STEPS`]), with
//! Shift they lower it; 1–9 open the built-in scenes in the panel's order; p toggles
//! presentation mode; → or Page Down and ← or Page Up step through the lesson. Ignored
//! while a text field has focus (typing a value must not pause the run).

use egui::{Key, Modifiers};

use super::session::Session;
use grainbox_core::{ParamKey, ParamValue, scenes};

/// The parameters with a key of their own: (key, parameter, step).
pub const STEPS: [(Key, ParamKey, f64); 4] = [
    (Key::T, ParamKey::Tilt, 0.01),
    (Key::F, ParamKey::Freq, 5.0),
    (Key::N, ParamKey::N, 100.0),
    (Key::W, ParamKey::AlphaW, 0.05),
];

/// The hover text of a parameter with a key ("keys: t raises, Shift+T lowers (by 0.01)").
pub fn hint(param: ParamKey) -> Option<String> {
    let (key, _, step) = STEPS.iter().find(|s| s.1 == param)?;
    let name = key.name();
    Some(format!(
        "keys: {} raises, Shift+{name} lowers (by {step})",
        name.to_lowercase()
    ))
}

/// The hover text of the scene list: which number key opens which scene.
pub fn scene_keys() -> String {
    let names: Vec<String> = scenes::all()
        .iter()
        .take(9)
        .enumerate()
        .map(|(i, s)| format!("{} {}", i + 1, s.name))
        .collect();
    format!("keys: {}", names.join(", "))
}

/// Every key in one text, a line each (the hover text of presentation mode's strip).
pub fn summary() -> String {
    let mut lines = vec![
        "space: pause or play · r: start again · s: one step".to_owned(),
        "p: presentation mode on or off".to_owned(),
    ];
    for (key, param, step) in STEPS {
        let name = key.name();
        lines.push(format!(
            "{} / Shift+{name}: {} up / down by {step}",
            name.to_lowercase(),
            param.spec().label
        ));
    }
    lines.push(scene_keys());
    lines.push(
        "right arrow or Page Down, left arrow or Page Up: the lesson's next or previous step"
            .to_owned(),
    );
    lines.join("\n")
}

/// `param` one step up (`sign` = 1) or down (−1) from `now`, within its slider's range
/// (N: whole disks, at least 1).
pub fn stepped(param: ParamKey, now: f64, step: f64, sign: f64) -> ParamValue {
    let (lo, hi) = param
        .spec()
        .slider
        .map_or((f64::NEG_INFINITY, f64::INFINITY), |s| s.range);
    // Round to the step, so that repeated presses land on round values.
    let v = ((now + sign * step) / step).round() * step;
    let v = v.clamp(lo, hi);
    if param == ParamKey::N {
        ParamValue::Count(v.max(1.0) as usize)
    } else {
        ParamValue::Number((v * 1e9).round() / 1e9)
    }
}

const DIGITS: [Key; 9] = [
    Key::Num1,
    Key::Num2,
    Key::Num3,
    Key::Num4,
    Key::Num5,
    Key::Num6,
    Key::Num7,
    Key::Num8,
    Key::Num9,
];

/// Applies the shortcuts pressed this frame.
pub fn handle(ctx: &egui::Context, session: &mut Session) {
    if ctx.text_edit_focused() {
        return;
    }
    let pressed = |key: Key, mods: Modifiers| {
        ctx.input(|i| i.modifiers.matches_exact(mods) && i.key_pressed(key))
    };
    let plain = Modifiers::NONE;
    if pressed(Key::Space, plain) {
        session.settings.running = !session.settings.running;
    }
    if pressed(Key::R, plain) {
        session.restart();
    }
    if pressed(Key::S, plain) {
        session.settings.running = false;
        session.step_once();
    }
    if pressed(Key::P, plain) {
        session.settings.present = !session.settings.present;
    }
    for (key, param, step) in STEPS {
        for (mods, sign) in [(plain, 1.0), (Modifiers::SHIFT, -1.0)] {
            if pressed(key, mods)
                && let Some(now) = session.settings.params.resolved(param)
            {
                session.set(param, stepped(param, now, step, sign)).ok();
            }
        }
    }
    let all = scenes::all();
    for (key, scene) in DIGITS.iter().zip(&all) {
        if pressed(*key, plain) {
            session.select_scene(scene.name);
        }
    }
    if let Some(k) = session.settings.lesson {
        let next = pressed(Key::ArrowRight, plain) || pressed(Key::PageDown, plain);
        let back = pressed(Key::ArrowLeft, plain) || pressed(Key::PageUp, plain);
        if next {
            session.lesson_step(k + 1);
        } else if back && k > 0 {
            session.lesson_step(k - 1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_land_on_round_values_within_the_slider() {
        assert_eq!(
            stepped(ParamKey::AlphaW, 0.7, 0.05, 1.0),
            ParamValue::Number(0.75)
        );
        assert_eq!(
            stepped(ParamKey::AlphaW, 0.98, 0.05, 1.0),
            ParamValue::Number(1.0)
        );
        assert_eq!(
            stepped(ParamKey::Tilt, 0.05, 0.01, -1.0),
            ParamValue::Number(0.04)
        );
        assert_eq!(
            stepped(ParamKey::N, 1000.0, 100.0, 1.0),
            ParamValue::Count(1100)
        );
        assert_eq!(
            stepped(ParamKey::N, 50.0, 100.0, -1.0),
            ParamValue::Count(1)
        );
        assert!(hint(ParamKey::Freq).is_some_and(|h| h.contains("Shift+F")));
        assert!(hint(ParamKey::Alpha).is_none());
        assert!(scene_keys().starts_with("keys: 1 experiment, 2 "));
        assert!(summary().contains("w / Shift+W: wall restitution α_w up / down by 0.05"));
    }
}
