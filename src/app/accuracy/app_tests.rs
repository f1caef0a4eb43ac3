//! Whole-app tests of the accuracy controls (standard-error maps, the convergence readout,
//! the estimate, the presets and their URL keys), with egui_kittest: headless, no GPU,
//! N = 200 and the simulation paused (advanced by hand), so that each takes well under a
//! second.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;

use super::{Convergence, Estimate, Preset, estimate};
use crate::app::GrainboxApp;
use crate::app::maps::MapKind;
use crate::app::readouts::world_readouts;
use crate::app::state::Settings;
use crate::app::tests::{harness, small_paused};
use grainbox_measure::fields::Averaging;

/// Advances A (and B) until `t` simulated seconds have been averaged since the gas
/// settled, and refreshes the maps, as running would.
fn advance(h: &mut Harness<'static, GrainboxApp>, t: f64) {
    {
        let app = h.state();
        let mut s = app.session();
        let s = &mut *s;
        for w in std::iter::once(&mut s.a).chain(s.b.as_mut()) {
            let since = w.settle(120.0).expect("the gas settles");
            w.advance_to(since + t);
        }
        s.refresh_measurements(true);
    }
    h.run_steps(2);
}

/// The "maps converged to" value the readouts bar shows for A, after checking that it
/// is on screen: a fraction.
fn shown_convergence(h: &Harness<'static, GrainboxApp>) -> f64 {
    let text = {
        let app = h.state();
        let s = app.session();
        world_readouts(&s.a)
            .into_iter()
            .find(|(label, _)| *label == "maps converged to")
            .map(|(_, value)| value)
            .expect("a convergence readout")
    };
    h.get_by_label("maps converged to");
    h.get_by_label(&text);
    let number = text.trim_start_matches('±').trim_end_matches('%').trim();
    number.parse::<f64>().expect("a number") / 100.0
}

#[test]
fn the_stderr_toggle_switches_what_the_maps_show() {
    let mut s = small_paused();
    s.overlays.density = true;
    s.overlays.temperature = true;
    let mut h = harness("", s);
    h.run_steps(2);
    advance(&mut h, 3.0);
    let drawn = h.state().view.drawn.clone();
    assert_eq!(
        drawn,
        vec![(0, MapKind::Density), (0, MapKind::Temperature)]
    );

    h.get_by_label("maps show standard error").click_accesskit();
    h.run_steps(2);
    let app = h.state();
    assert!(app.session().settings.accuracy.stderr);
    assert_eq!(
        app.view.drawn,
        vec![(0, MapKind::DensityError), (0, MapKind::TemperatureError)]
    );
    // The error maps have data: some valid cells are coloured, not grey.
    let s = app.session();
    let f = &s.a.measure.snapshot().expect("maps").fields;
    for kind in [MapKind::DensityError, MapKind::TemperatureError] {
        let shown = (0..f.valid.len())
            .filter(|&k| kind.value(f, k).is_finite())
            .count();
        assert!(shown > 10, "{kind:?}: {shown} cells with an error");
        let image = crate::app::maps::map_image(f, kind, crate::map_scale::MapScale::Paper);
        assert_ne!(
            image,
            crate::app::maps::map_image(
                f,
                kind.with_error(false),
                crate::map_scale::MapScale::Paper
            )
        );
    }
    assert!(crate::app::url::query_from_settings(&s.settings).contains("stderr=1"));
}

#[test]
fn the_converged_readout_falls_as_the_averages_grow() {
    let mut h = harness("", small_paused());
    h.run_steps(2);
    advance(&mut h, 3.0);
    let early = shown_convergence(&h);
    // Paused: the estimate names no wall time.
    h.get_by_label_contains("simulated, wall time unknown (paused)");
    advance(&mut h, 12.0);
    let late = shown_convergence(&h);
    assert!(
        early.is_finite() && late < 0.8 * early,
        "error {early} after 3 s, {late} after 12 s"
    );
    // And it is what the maps' errors say.
    let app = h.state();
    let s = app.session();
    let x = Convergence::of(&s.a.measure.snapshot().expect("maps").fields).overall();
    // The readout rounds to 0.1 % below 10 %, to 1 % above.
    assert!((x - late).abs() <= 0.005 + 1e-9, "{x} vs {late}");
}

#[test]
fn picking_a_preset_reaches_the_sampler() {
    let mut h = harness("", small_paused());
    h.run_steps(2);
    h.get_by_label("quick look").click_accesskit();
    h.run_steps(2);
    {
        let app = h.state();
        let s = app.session();
        let k = Preset::QuickLook.knobs();
        assert_eq!(s.settings.fields.cell, k.cell);
        assert_eq!(s.settings.accuracy.target, k.target);
        let c = s.a.measure.sampler_config();
        assert_eq!(c.dt, k.dt);
        assert_eq!(c.cell, k.cell);
        assert_eq!(c.averaging, Averaging::Window { seconds: k.window });
        assert!(crate::app::url::query_from_settings(&s.settings).contains("preset=quick"));
    }
    // Its price is shown next to it.
    let price = Preset::QuickLook.price_text();
    assert!(h.query_all_by_label(&price).count() >= 1, "no '{price}'");
    h.get_by_label("measurement").click_accesskit();
    h.run_steps(2);
    let app = h.state();
    let s = app.session();
    let c = s.a.measure.sampler_config();
    assert_eq!(c.dt, Preset::Measurement.knobs().dt);
    assert_eq!(c.averaging, Averaging::Cumulative);
}

#[test]
fn accuracy_url_keys_apply_and_bad_ones_are_shown() {
    let mut h = harness(
        "?preset=classroom&stderr=1&target=banana&fields_dt=-1&n=200&paused=1",
        Settings::default(),
    );
    h.run_steps(2);
    h.get_by_label_contains("target=banana");
    h.get_by_label_contains("fields_dt=-1");
    let app = h.state();
    let s = app.session();
    assert!(s.settings.accuracy.stderr);
    assert_eq!(
        Preset::matching(&s.settings.fields, &s.settings.accuracy),
        Some(Preset::Classroom)
    );
    assert_eq!(
        s.a.measure.sampler_config().dt,
        Preset::Classroom.knobs().dt
    );
    let q = crate::app::url::query_from_settings(&s.settings);
    assert!(q.contains("preset=classroom&stderr=1"), "{q}");
}

/// A and B each show the estimate of their own maps' error (B with 50 disks instead of
/// 200 converges more slowly), not just the target.
#[test]
fn ab_mode_shows_both_estimates() {
    let mut h = harness("?ab=n:50&paused=1&n=200", Settings::default());
    h.run_steps(2);
    advance(&mut h, 3.0);
    let shown: Vec<(f64, String)> = {
        let app = h.state();
        let s = app.session();
        let (target, window) = (s.settings.accuracy.target, s.settings.fields.window);
        let b = s.b.as_ref().expect("B runs");
        [("A", &s.a), ("B", b)]
            .into_iter()
            .map(|(name, w)| {
                let fields = &w.measure.snapshot().expect("maps").fields;
                let x = Convergence::of(fields).overall();
                let e = estimate(fields.span, x, target, window, 0.0, false);
                assert!(
                    matches!(e, Estimate::Needs { more, paused: true, .. } if more > 0.0),
                    "{name}: error {x} after {} s: {e:?}",
                    fields.span
                );
                (x, format!("{name}: {}", e.text(target)))
            })
            .collect()
    };
    for (_, label) in &shown {
        h.get_by_label(label);
    }
    // A quarter of the disks: B's error is larger, 1.60–2.00 times A's over seeds 1–8
    // after 3 s of averaging from the settled gas (√4 = 2 for independent samples).
    let ratio = shown[1].0 / shown[0].0;
    assert!((1.5..2.1).contains(&ratio), "B/A error {ratio}: {shown:?}");
    assert_eq!(h.get_all_by_label("maps converged to").count(), 2);
}
