//! Whole-app tests with egui_kittest: headless, no GPU (nothing is rendered), the
//! simulation paused or tiny so that each test takes well under a second.

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use super::GrainboxApp;
use super::maps::MapKind;
use super::state::Settings;
use crate::palette::NO_DATA;
use grainbox_core::{Gravity, ParamKey};
use grainbox_measure::fields::Fields;

/// Settings of a small paused app (N = 200), for tests.
pub(super) fn small_paused() -> Settings {
    let mut s = Settings::default();
    s.params.n = 200;
    s.running = false;
    s
}

/// A headless app (no GPU) for `query` over `saved` settings, 1400 × 900 points.
pub(super) fn harness(query: &str, saved: Settings) -> Harness<'static, GrainboxApp> {
    let query = query.to_owned();
    Harness::builder()
        .with_size(egui::vec2(1400.0, 900.0))
        .build_eframe(move |_cc| GrainboxApp::from_query(&query, saved))
}

#[test]
fn the_panel_shows_scene_controls_and_readouts() {
    let mut h = harness("", small_paused());
    h.run_steps(3);
    for label in [
        "Scene",
        "Parameters",
        "View",
        "Fields",
        "Reset to scene",
        "Step",
    ] {
        h.get_by_label(label);
    }
    for slider in [
        "tilt θ (rad)",
        "frequency f (Hz)",
        "disks N",
        "wall restitution α_w",
    ] {
        h.get_by_role_and_label(Role::Slider, slider);
    }
    h.get_by_label_contains("events/s");
    // The scene's description is shown.
    h.get_by_label_contains("Dissipative side walls");
}

#[test]
fn alpha_w_set_through_the_app_reaches_the_simulation() {
    let mut h = harness("", small_paused());
    h.run_steps(2);
    let t = h.state().session().a.sim.time();
    h.state()
        .session()
        .set(ParamKey::AlphaW, 0.45)
        .expect("valid");
    h.run_steps(2);
    let app = h.state();
    let s = app.session();
    assert_eq!(s.a.sim.params().alpha_w, 0.45);
    assert_eq!(s.a.sim.time(), t, "changed live, not restarted");
    assert!(super::url::query_from_settings(&s.settings).contains("alpha_w=0.45"));
}

#[test]
fn the_alpha_w_slider_changes_the_simulation() {
    let mut h = harness("", small_paused());
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "wall restitution α_w")
        .set_value_accesskit(0.3);
    h.run_steps(2);
    let alpha_w = h.state().session().a.sim.params().alpha_w;
    assert!((alpha_w - 0.3).abs() < 1e-9, "α_w = {alpha_w}");
}

/// Sliders show values they cannot reach (the tilt of a fixed g_eff beyond the tilt
/// slider, more disks than the N slider's end) without changing them; moving the tilt
/// slider selects the tilt, explicitly.
#[test]
fn sliders_change_only_what_the_user_moves() {
    let mut saved = small_paused();
    saved.params.gravity = Gravity::Fixed(5000.0);
    saved.params.n = 12_000;
    let mut h = harness("", saved);
    h.run_steps(3);
    let p = h.state().session().settings.params;
    assert_eq!((p.gravity, p.n), (Gravity::Fixed(5000.0), 12_000));
    h.get_by_role_and_label(Role::Slider, "tilt θ (rad)")
        .set_value_accesskit(0.1);
    h.run_steps(2);
    let p = h.state().session().settings.params;
    assert_eq!((p.gravity, p.n), (Gravity::Tilt(0.1), 12_000));
}

#[test]
fn a_refused_change_is_shown_and_the_slider_keeps_the_last_good_value() {
    let mut h = harness("", small_paused());
    h.run_steps(2);
    assert!(h.state().session().set(ParamKey::N, 900_000).is_err());
    h.run_steps(2);
    h.get_by_label_contains("! n:");
    assert_eq!(h.state().session().settings.params.n, 200);
}

#[test]
fn bad_url_values_are_shown_and_ignored() {
    let mut h = harness(
        "?scene=experiment&n=banana&alpha_w=7&tilt=0.08",
        small_paused(),
    );
    h.run_steps(2);
    h.get_by_label_contains("n=banana");
    h.get_by_label_contains("alpha_w=7");
    let app = h.state();
    let s = app.session();
    assert_eq!(s.a.sim.params().gravity, Gravity::Tilt(0.08));
    assert_eq!(s.a.sim.params().alpha_w, 0.7);
}

#[test]
fn space_toggles_play_and_s_steps() {
    let mut h = harness("", small_paused());
    h.run_steps(2);
    h.key_press(egui::Key::Space);
    h.run_steps(1);
    assert!(h.state().session().settings.running);
    h.key_press(egui::Key::Space);
    h.run_steps(1);
    assert!(!h.state().session().settings.running);
    let t = h.state().session().a.sim.time();
    h.key_press(egui::Key::S);
    h.run_steps(1);
    assert!(h.state().session().a.sim.time() > t);
}

/// A renderer that renders nothing but keeps the last full image given to each texture.
#[derive(Clone, Default)]
struct TextureRecorder(Arc<Mutex<HashMap<egui::TextureId, egui::ColorImage>>>);

impl egui_kittest::TestRenderer for TextureRecorder {
    fn handle_delta(&mut self, delta: &mut egui::TexturesDelta) {
        let mut images = self.0.lock().unwrap_or_else(|e| e.into_inner());
        for (id, deltas) in delta.set.drain() {
            for d in deltas {
                let egui::ImageData::Color(image) = d.image;
                if d.pos.is_none() {
                    images.insert(id, (*image).clone());
                }
            }
        }
    }

    fn render(
        &mut self,
        _ctx: &egui::Context,
        _output: &egui::FullOutput,
    ) -> Result<image::RgbaImage, String> {
        Err("TextureRecorder renders nothing".into())
    }
}

/// Running frames advance the simulation, refresh its fields and draw them: the last
/// frame paints one textured mesh per map, and each texture holds the map of the latest
/// fields (one texel per cell, hardly any "no data" grey). Nothing is rendered (no GPU):
/// what is checked is what egui is told to paint.
#[test]
fn running_frames_advance_the_simulation_and_draw_the_maps() {
    const WARM: f64 = 10.0;
    let mut s = small_paused();
    s.overlays.density = true;
    s.overlays.temperature = true;
    let recorder = TextureRecorder::default();
    let mut h = Harness::builder()
        .with_size(egui::vec2(1400.0, 900.0))
        .renderer(recorder.clone())
        .build_eframe(move |_cc| GrainboxApp::from_query("", s));
    // Paused, A is taken to t = WARM s by hand (deterministic) and its maps are drawn;
    // then it runs, and the maps must follow.
    h.run_steps(2);
    {
        let app = h.state();
        let mut s = app.session();
        s.a.advance_to(WARM);
        s.refresh_measurements(true);
    }
    h.run_steps(2);
    let warm_span = {
        let app = h.state();
        let mut s = app.session();
        s.settings.running = true;
        s.a.measure
            .snapshot()
            .expect("fields at t = WARM")
            .fields
            .span
    };
    // Each frame as if a refresh interval of wall time had passed since the last (the app
    // spaces them by wall time): the frames take the fields and analyse them by
    // themselves, every other frame, whatever the wall clock.
    for _ in 0..30 {
        h.state().session().a.measure.make_refresh_due();
        h.step();
    }
    let painted: Vec<egui::TextureId> = h
        .output()
        .shapes
        .iter()
        .filter_map(|c| match &c.shape {
            egui::Shape::Mesh(m) if m.texture_id != egui::TextureId::default() => {
                Some(m.texture_id)
            }
            _ => None,
        })
        .collect();
    let names: Vec<String> = {
        let textures = h.ctx.tex_manager();
        let textures = textures.read();
        painted
            .iter()
            .map(|id| {
                textures
                    .meta(*id)
                    .map(|m| m.name.clone())
                    .unwrap_or_default()
            })
            .collect()
    };
    assert_eq!(names, ["map-0-Density", "map-0-Temperature"], "{painted:?}");
    let app = h.state();
    let s = app.session();
    assert!(
        s.a.sim.time() > WARM,
        "t = {} s after running",
        s.a.sim.time()
    );
    let f =
        &s.a.measure
            .snapshot()
            .expect("fields were refreshed")
            .fields;
    assert!(
        f.span > warm_span,
        "fields averaged over {} s, as before running",
        f.span
    );
    let inside = (0..f.nx * f.ny).filter(|&k| f.open_area[k] > 0.0).count();
    let images = recorder.0.lock().unwrap_or_else(|e| e.into_inner());
    // Cells without data, allowed: for ν 1 % (measured: none on a quiet machine, 3 of
    // 1080 near the top when a parallel build slowed the frames, whose steps follow the
    // wall clock); for T (which needs a few samples and batches) 13 of 1080 after 10.4 s,
    // all near the top.
    let [r, g, b] = NO_DATA;
    for ((id, kind), allowed) in painted
        .iter()
        .zip([MapKind::Density, MapKind::Temperature])
        .zip([inside / 100, inside / 20])
    {
        let image = images.get(id).expect("the texture was uploaded");
        let checked = texture_is_the_paper_scale_of(image, f, kind);
        assert!(
            checked > inside / 2,
            "{kind:?}: only {checked} of {inside} cells are data"
        );
        let grey = image
            .pixels
            .iter()
            .filter(|&&c| c == egui::Color32::from_rgb(r, g, b))
            .count();
        assert!(
            grey <= allowed,
            "{kind:?}: {grey} of {inside} cells without data"
        );
    }
}

/// Checks `image`, the texture of map `kind`, against the latest fields `f` by the
/// rules of the paper's scale written out here (not the app's `map_image`, which draws
/// it): one texel per cell, the top row first; cells outside the box transparent; a cell
/// is data where its relative standard error is at most 25 % (ν: SE(ν)/ν; T: SE(T)/T, on
/// valid cells), the colour range runs from the 2nd to the 98th percentile of the data
/// cells' values (the value at index round(p·(n − 1)) of the sorted n), and a data cell
/// of value v has s = (v − lo)/(hi − lo) clamped to [0, 1] and byte b = round(255·s):
/// ν black → yellow (b, b, 0), T/v0² black → red (b, 0, 0), opaque. Noisier cells fade
/// towards grey and are not checked here. Returns how many cells were checked; there
/// must be a black one and a full yellow (red) one among them.
fn texture_is_the_paper_scale_of(image: &egui::ColorImage, f: &Fields, kind: MapKind) -> usize {
    assert_eq!(image.size, [f.nx, f.ny], "{kind:?}: one texel per cell");
    let value_and_error = |k: usize| -> (f64, f64) {
        let rel = |v: f64, e: f64| {
            if v > 0.0 && e.is_finite() {
                e / v
            } else {
                f64::INFINITY
            }
        };
        match kind {
            MapKind::Density => (f.nu[k], rel(f.nu[k], f.stderr_nu[k])),
            MapKind::Temperature if f.valid[k] => (
                f.temperature[k] / f.v0_sq,
                rel(f.temperature[k], f.stderr_t[k]),
            ),
            MapKind::Temperature => (f64::NAN, f64::INFINITY),
            _ => panic!("{kind:?} is not a value map"),
        }
    };
    let cells = f.nx * f.ny;
    let data: Vec<usize> = (0..cells)
        .filter(|&k| {
            let (v, e) = value_and_error(k);
            f.open_area[k] > 0.0 && e <= 0.25 && v.is_finite()
        })
        .collect();
    let mut sorted: Vec<f64> = data.iter().map(|&k| value_and_error(k).0).collect();
    sorted.sort_by(f64::total_cmp);
    assert!(sorted.len() > 10, "{kind:?}: {} data cells", sorted.len());
    let at = |p: f64| sorted[(p * (sorted.len() - 1) as f64).round() as usize];
    let (lo, hi) = (at(0.02), at(0.98));
    assert!(hi > lo, "{kind:?}: range {lo}..{hi}");
    let texel = |k: usize| image.pixels[(f.ny - 1 - k / f.nx) * f.nx + k % f.nx];
    for k in (0..cells).filter(|&k| f.open_area[k] <= 0.0) {
        assert_eq!(texel(k), egui::Color32::TRANSPARENT, "{kind:?}: cell {k}");
    }
    let (mut black, mut full) = (0, 0);
    for &k in &data {
        let v = value_and_error(k).0;
        let b = (255.0 * ((v - lo) / (hi - lo)).clamp(0.0, 1.0)).round() as u8;
        let want = match kind {
            MapKind::Density => egui::Color32::from_rgb(b, b, 0),
            _ => egui::Color32::from_rgb(b, 0, 0),
        };
        assert_eq!(
            texel(k),
            want,
            "{kind:?}: cell {k} (value {v}, range {lo}..{hi}): not the latest fields on the paper's scale"
        );
        black += usize::from(b == 0);
        full += usize::from(b == 255);
    }
    assert!(
        black > 0 && full > 0,
        "{kind:?}: {black} black and {full} full cells"
    );
    data.len()
}

#[test]
fn ab_and_three_panel_layouts_draw() {
    let mut h = harness(
        "?layout=three&ab=alpha_w:1&paused=1&n=200",
        Settings::default(),
    );
    h.run_steps(3);
    h.state().session().step_once();
    h.run_steps(2);
    h.get_by_label("A/B comparison");
    let app = h.state();
    let s = app.session();
    let b = s.b.as_ref().expect("B runs");
    assert_eq!(b.sim.params().alpha_w, 1.0);
    assert_eq!(s.a.sim.params().alpha_w, 0.7);
}

#[test]
fn a_paused_picture_does_not_change_with_the_frame_rate() {
    // A paused session whose maps are up: however many frames pass, and however long
    // they take, the maps and the intensity history stay as they are (the snapshot of a
    // paused picture must not depend on the machine's load).
    let mut session = super::session::Session::new(small_paused());
    session.a.advance_to(20.0);
    session.refresh_measurements(true);
    let before = session.a.measure.history.clone();
    assert!(!before.is_empty(), "the settled gas has an intensity");
    let version = session.a.measure.snapshot().map(|s| s.version);
    for _ in 0..50 {
        session.refresh_measurements(true);
        session.refresh_measurements(false);
    }
    assert_eq!(session.a.measure.history, before);
    assert_eq!(session.a.measure.snapshot().map(|s| s.version), version);
}
