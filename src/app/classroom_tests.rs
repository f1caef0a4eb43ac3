//! Whole-app tests of the classroom features with egui_kittest (headless, no GPU, paused):
//! the keys, presentation mode's strip, the lesson's buttons and keys, the tracers toggle.

use egui::{Key, Modifiers};
use egui_kittest::kittest::Queryable as _;

use super::lesson::STEPS;
use super::tests::{harness, small_paused};
use grainbox_core::{Gravity, scenes};

#[test]
fn the_parameter_keys_step_tilt_f_n_and_alpha_w_and_digits_open_scenes() {
    let mut h = harness("", small_paused());
    h.run_steps(2);
    let t0 = h.state().session().a.sim.time();
    for key in [Key::T, Key::F, Key::N, Key::W] {
        h.key_press(key);
        h.run_steps(1);
    }
    {
        let app = h.state();
        let s = app.session();
        let p = s.a.sim.params();
        assert_eq!(p.gravity, Gravity::Tilt(0.06));
        assert_eq!((p.freq, p.n, p.alpha_w), (50.0, 300, 0.75));
        assert_eq!(s.a.sim.time(), t0, "changed live, not restarted");
    }
    h.key_press_modifiers(Modifiers::SHIFT, Key::W);
    h.key_press_modifiers(Modifiers::SHIFT, Key::W);
    h.run_steps(1);
    assert_eq!(h.state().session().a.sim.params().alpha_w, 0.65);
    h.key_press(Key::Num2);
    h.run_steps(1);
    let second = scenes::all()[1].name;
    assert_eq!(h.state().session().settings.scene, second);
    // The hover texts say so.
    assert!(super::keys::scene_keys().contains(&format!("2 {second}")));
}

#[test]
fn presentation_mode_folds_the_panel_into_a_strip_that_opens_it_again() {
    let mut h = harness("present=1&paused=1&n=200", small_paused());
    h.run_steps(2);
    assert!(
        h.query_by_label("Parameters").is_none(),
        "the panel is folded"
    );
    h.get_by_label_contains("settling");
    h.get_by_label("»").click();
    h.run_steps(2);
    h.get_by_label("Parameters");
    h.get_by_label("«").click();
    h.run_steps(2);
    assert!(h.query_by_label("Parameters").is_none());
    // p leaves it, and the full panel is back.
    h.key_press(Key::P);
    h.run_steps(2);
    assert!(!h.state().session().settings.present);
    h.get_by_label("Parameters");
    assert!(h.query_by_label("»").is_none());
}

#[test]
fn the_lesson_steps_forward_and_back_by_buttons_and_keys() {
    let mut h = harness("lesson=1&paused=1", small_paused());
    h.run_steps(2);
    h.get_by_label_contains(STEPS[0].caption);
    h.get_by_label("next ›").click();
    h.run_steps(2);
    {
        let app = h.state();
        let s = app.session();
        assert_eq!(s.settings.lesson, Some(1));
        assert_eq!(s.settings.scene, STEPS[1].scene);
        assert_eq!(s.a.sim.params().alpha_w, 0.7);
    }
    h.get_by_label_contains(STEPS[1].caption);
    h.key_press(Key::ArrowRight);
    h.run_steps(2);
    assert_eq!(h.state().session().settings.lesson, Some(2));
    assert!(h.state().session().settings.overlays.temperature);
    h.key_press(Key::PageUp);
    h.run_steps(2);
    h.get_by_label("‹ previous").click();
    h.run_steps(2);
    assert_eq!(h.state().session().settings.lesson, Some(0));
    assert_eq!(h.state().session().a.sim.params().alpha_w, 1.0);
    h.key_press(Key::ArrowLeft);
    h.run_steps(2);
    assert_eq!(
        h.state().session().settings.lesson,
        Some(0),
        "no step before 1"
    );
    assert!(super::url::query_from_settings(&h.state().session().settings).contains("lesson=1"));
}

#[test]
fn the_tracers_checkbox_turns_them_off_and_on_again() {
    let mut h = harness("", small_paused());
    h.run_steps(2);
    h.state().session().step_once();
    h.run_steps(1);
    assert_eq!(h.state().session().a.tracers.count(), 8);
    h.get_by_label("tracers").click();
    h.run_steps(2);
    assert_eq!(h.state().session().settings.tracers, 0);
    assert_eq!(h.state().session().a.tracers.count(), 0);
    h.get_by_label("tracers").click();
    h.run_steps(2);
    assert_eq!(h.state().session().a.tracers.count(), 8);
}

/// A small paused app with its picture ready, and a screen point low in the middle of
/// its view (inside the gas).
fn with_picture() -> (
    egui_kittest::Harness<'static, super::GrainboxApp>,
    egui::Pos2,
) {
    let mut h = harness("", small_paused());
    h.state()
        .session()
        .run_until_picture(100.0)
        .expect("no stall");
    h.run_steps(2);
    let view = h.state().view.rect;
    (h, egui::pos2(view.center().x, view.bottom() - 20.0))
}

/// A click (or tap) at `at`, then the pointer leaves, as a finger does.
fn tap(h: &mut egui_kittest::Harness<'static, super::GrainboxApp>, at: egui::Pos2) {
    h.hover_at(at);
    h.run_steps(1);
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: Modifiers::NONE,
        });
    }
    h.event(egui::Event::PointerGone);
    h.run_steps(3);
}

#[test]
fn hovering_a_cell_of_the_view_shows_its_values_with_their_errors() {
    let (mut h, cell) = with_picture();
    assert!(h.query_by_label_contains("density ν = ").is_none());
    h.hover_at(cell);
    h.run_steps(2);
    h.get_by_label_contains("density ν = 0.");
    h.get_by_label_contains("temperature T = ");
    h.get_by_label_contains("disk-samples over");
}

/// Every text the classroom features show (captions, buttons, hover texts) has its
/// glyphs in the app's one font: egui panics on a missing glyph (a ▶ or ← would).
#[test]
fn every_classroom_text_can_be_drawn_with_the_apps_font() {
    let mut texts: Vec<String> = vec![super::keys::summary(), super::keys::scene_keys()];
    for (_, param, _) in super::keys::STEPS {
        texts.extend(super::keys::hint(param));
    }
    texts.extend(crate::map_scale::MapScale::ALL.map(|s| s.label().to_owned()));
    for step in &STEPS {
        texts.extend([step.title, step.caption, step.look].map(str::to_owned));
    }
    let ctx = egui::Context::default();
    ctx.set_missing_glyph_policy(egui::MissingGlyphPolicy::Panic);
    // Two passes: the fonts are ready from the second.
    for _ in 0..2 {
        let mut out = ctx.run_ui(egui::RawInput::default(), |ui| {
            for text in &texts {
                ui.label(text.as_str());
            }
        });
        out.textures_delta.clear();
    }
}

#[test]
fn a_tap_pins_the_probe_where_no_pointer_hovers() {
    let (mut h, cell) = with_picture();
    tap(&mut h, cell);
    h.get_by_label_contains("density ν = 0.");
    // A second tap on the same spot unpins it.
    tap(&mut h, cell);
    assert!(h.query_by_label_contains("density ν = ").is_none());
}
