//! The parameter sliders driven as a user does, through egui_kittest (headless, paused):
//! the frequency slider dragged with the pointer, the N slider stepped with the arrow
//! keys, the α_w slider dragged by a finger in the small-screen drawer; each change must
//! reach the running simulation. The places `status()` reports (`sliders`,
//! `drawer_button`) are what the browser test aims at, so they are checked against the
//! accessibility tree here.

use egui::accesskit::Role;
use egui::{Event, Pos2, TouchDeviceId, TouchId, TouchPhase, pos2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;

use super::GrainboxApp;
use super::places::SliderPlace;
use super::tests::{harness, small_paused};

/// The place the last frame recorded for the slider of `key`.
fn place(h: &Harness<'_, GrainboxApp>, key: &str) -> SliderPlace {
    let app = h.state();
    let s = app.session();
    *s.places
        .sliders
        .get(key)
        .unwrap_or_else(|| panic!("no slider {key} in {:?}", s.places.sliders.keys()))
}

/// The value one point of the rail stands for near `value` (one "slider step").
fn step_at(p: &SliderPlace, value: f64) -> f64 {
    let x = p.x_of(value);
    let per_point = |v: f64| (p.x_of(v) - x).abs().max(1e-6);
    let dv = 1e-3 * (p.max - p.min);
    let lo = (value - dv).max(p.min);
    let hi = (value + dv).min(p.max);
    (hi - lo) / f64::from(per_point(hi) + per_point(lo))
}

/// Presses the pointer at `from`, moves it to `to` in a few frames, and lets go.
fn drag(h: &mut Harness<'_, GrainboxApp>, from: Pos2, to: Pos2) {
    h.hover_at(from);
    h.step();
    h.drag_at(from);
    h.step();
    for i in 1..=4 {
        h.hover_at(from.lerp(to, i as f32 / 4.0));
        h.step();
    }
    h.drop_at(to);
    h.run_steps(2);
}

#[test]
fn the_recorded_slider_places_are_the_sliders_rails() {
    let mut h = harness("", small_paused());
    h.run_steps(3);
    for (key, label) in [
        ("tilt", "tilt θ (rad)"),
        ("freq", "frequency f (Hz)"),
        ("n", "disks N"),
        ("alpha_w", "wall restitution α_w"),
    ] {
        let p = place(&h, key);
        let r = h.get_by_role_and_label(Role::Slider, label).rect();
        let want = [r.min.x, r.min.y, r.max.x, r.max.y];
        let off = p.rect.iter().zip(want).map(|(a, b)| (a - b).abs());
        assert!(
            off.fold(0.0, f32::max) < 0.5,
            "{key}: {:?} ≠ {want:?}",
            p.rect
        );
        assert!(p.rect[0] < p.travel[0] && p.travel[0] < p.travel[1]);
        assert!(p.travel[1] < p.rect[2] && p.visible, "{key}: {p:?}");
    }
    let p = place(&h, "n");
    assert_eq!(
        (p.min, p.max, p.log, p.integer),
        (1.0, 10_000.0, true, true)
    );
    assert_eq!(p.value, 200.0);
    // Only what the last frame drew: the folded "More parameters" hold g_eff.
    let app = h.state();
    let s = app.session();
    assert!(!s.places.sliders.contains_key("g_eff"));
    assert_eq!(s.places.drawer_button, None, "a wide screen has no drawer");
    assert_eq!(s.status()["sliders"]["freq"]["min"], 1.0);
}

#[test]
fn dragging_the_frequency_slider_changes_the_running_simulation() {
    let mut h = harness("", small_paused());
    h.run_steps(3);
    let t = h.state().session().a.sim.time();
    let p = place(&h, "freq");
    let before = h.state().session().settings.params.freq;
    let target = 60.0;
    drag(
        &mut h,
        pos2(p.x_of(before), p.y()),
        pos2(p.x_of(target), p.y()),
    );
    let app = h.state();
    let s = app.session();
    let step = step_at(&p, target);
    let f = s.a.sim.params().freq;
    assert!(
        (f - target).abs() <= 1.001 * step,
        "f = {f} Hz after a drag to {target} (from {before}; a step is {step:.3} Hz)"
    );
    assert_eq!(s.settings.params.freq, f);
    assert_eq!(s.a.sim.time(), t, "changed live, not restarted");
    assert!(super::url::query_from_settings(&s.settings).contains(&format!("freq={f}")));
}

/// A refused change shows its error above the sliders; the next drag clears it, which
/// moves the sliders up a line: the drag must go on all the same (egui follows a drag by
/// the widget's id, which must not depend on what is shown above it).
#[test]
fn a_drag_that_clears_an_error_goes_the_whole_way() {
    let mut h = harness("", small_paused());
    h.run_steps(2);
    assert!(
        h.state()
            .session()
            .set(grainbox_core::ParamKey::N, 900_000)
            .is_err()
    );
    h.run_steps(2);
    let p = place(&h, "alpha_w");
    drag(&mut h, pos2(p.x_of(0.7), p.y()), pos2(p.x_of(0.95), p.y()));
    let app = h.state();
    let s = app.session();
    assert!(s.error.is_none(), "the error is cleared");
    let a = s.a.sim.params().alpha_w;
    assert!(
        (a - 0.95).abs() <= step_at(&p, 0.95) * 1.001,
        "α_w = {a} after a drag to 0.95"
    );
}

#[test]
fn arrow_keys_on_the_n_slider_add_disks_to_the_running_simulation() {
    let mut h = harness("", small_paused());
    h.run_steps(3);
    let t = h.state().session().a.sim.time();
    h.get_by_role_and_label(Role::Slider, "disks N").focus();
    // Focus given through accesskit holds from the second frame on.
    h.run_steps(2);
    assert!(
        h.get_by_role_and_label(Role::Slider, "disks N")
            .is_focused()
    );
    for _ in 0..3 {
        h.key_press(egui::Key::ArrowRight);
        h.run_steps(1);
    }
    h.run_steps(1);
    {
        let app = h.state();
        let s = app.session();
        assert_eq!(s.settings.params.n, 203, "three steps of one disk");
        assert_eq!(s.a.sim.len(), 203, "the disks are in the simulation");
        assert_eq!(s.a.sim.time(), t, "changed live, not restarted");
    }
    h.key_press(egui::Key::ArrowLeft);
    h.run_steps(2);
    assert_eq!(h.state().session().a.sim.len(), 202);
}

/// One touch event of the only finger.
fn touch(phase: TouchPhase, pos: Pos2) -> Event {
    Event::Touch {
        device_id: TouchDeviceId(1),
        id: TouchId(1),
        phase,
        pos,
        force: None,
    }
}

/// A finger's touch at `at` and the pointer events eframe's web build makes of it.
fn finger(h: &Harness<'_, GrainboxApp>, phase: TouchPhase, at: Pos2) {
    h.event(touch(phase, at));
    match phase {
        TouchPhase::Start => {
            h.hover_at(at);
            h.drag_at(at);
        }
        TouchPhase::Move => h.hover_at(at),
        TouchPhase::End | TouchPhase::Cancel => h.drop_at(at),
    }
}

/// A tap at `at`: down and up in consecutive frames (a frame of the harness is 0.25 s,
/// and a press longer than 0.8 s is no click).
fn tap(h: &mut Harness<'_, GrainboxApp>, at: Pos2) {
    finger(h, TouchPhase::Start, at);
    h.step();
    finger(h, TouchPhase::End, at);
    h.run_steps(2);
}

/// Touches `from`, slides to `to` and lifts, as eframe's web build reports a finger: the
/// touch events, and the pointer events it makes of them.
fn swipe(h: &mut Harness<'_, GrainboxApp>, from: Pos2, to: Pos2) {
    finger(h, TouchPhase::Start, from);
    h.step();
    for i in 1..=4 {
        finger(h, TouchPhase::Move, from.lerp(to, i as f32 / 4.0));
        h.step();
    }
    finger(h, TouchPhase::End, to);
    h.run_steps(2);
}

#[test]
fn on_a_phone_a_tap_opens_the_drawer_and_a_finger_moves_alpha_w() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(390.0, 844.0))
        .build_eframe(|_cc| GrainboxApp::from_query("", small_paused()));
    h.run_steps(3);
    let button = {
        let app = h.state();
        let s = app.session();
        assert_eq!(s.places.drawer_open, Some(false));
        assert!(
            !s.places.sliders.contains_key("alpha_w"),
            "the drawer is shut"
        );
        s.places
            .drawer_button
            .expect("a phone has the drawer's button")
    };
    let at = pos2(0.5 * (button[0] + button[2]), 0.5 * (button[1] + button[3]));
    tap(&mut h, at);
    assert_eq!(h.state().session().places.drawer_open, Some(true));
    let p = place(&h, "alpha_w");
    assert!(p.visible, "{p:?}");
    swipe(&mut h, pos2(p.x_of(0.7), p.y()), pos2(p.x_of(0.95), p.y()));
    let a = h.state().session().a.sim.params().alpha_w;
    assert!(
        (a - 0.95).abs() <= 1.001 * step_at(&p, 0.95),
        "α_w = {a} after a swipe to 0.95"
    );
}
