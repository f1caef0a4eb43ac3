//! Snapshot tests: the app and its views rendered headless with wgpu (egui_kittest), on
//! both of Mesa's software drivers: lavapipe (Vulkan) and llvmpipe (GL). Each scenario is
//! rendered on both and compared with the one baseline `tests/snapshots/NAME.png`.
//!
//! The pictures are deterministic: real physics from seed 1 to a fixed simulated time,
//! then paused; a fixed number of frames; no wall-clock readouts
//! (`grainbox::snapshot` has the details). A backend that is missing fails the test (it
//! does not skip): `scripts/test` installs both drivers.
//!
//!     UPDATE_SNAPSHOTS=1 cargo test --test snapshots       # rewrite the failing baselines
//!     UPDATE_SNAPSHOTS=force cargo test --test snapshots   # rewrite all of them
//!
//! When updating, only the Vulkan rendering is written and compared; run the tests again
//! without `UPDATE_SNAPSHOTS` to check GL against the new baselines.

mod common;

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use common::{Palette, grainbox, out_dir, read_map_picture};

use egui_kittest::{SnapshotError, SnapshotOptions, try_image_snapshot_options};
use grainbox::snapshot::{Backend, Rendered, Shot, View, render};
use grainbox_core::{ParamKey, Setting};

/// Per-pixel threshold of the comparison (weighted squared YIQ distance, egui_kittest's
/// unit and default; anti-aliased pixels are not counted). Measured
/// (`backend_differences`, Mesa 22.3): GL and Vulkan differ by at most 0.51 in any pixel
/// of any scenario.
const THRESHOLD: f32 = 0.6;
/// Pixels that may exceed [`THRESHOLD`] before a snapshot fails. Measured between the
/// backends: 0 over 0.6, and at most 6 pixels of a scenario that differ at all (the
/// margin). One changed digit (N = 1001, `one_changed_digit_in_the_panel_fails_the_snapshot`)
/// makes 21 pixels fail; α_w = 1 instead of 0.7 ~32 000.
const MAX_FAILED_PIXELS: usize = 6;
/// The backends every scenario is rendered on, the first one writes the baselines.
const BACKENDS: [Backend; 2] = [Backend::Vulkan, Backend::Gl];

/// One renderer at a time: the software drivers use every core anyway, and GL contexts
/// on several threads at once gain nothing.
static GPU: Mutex<()> = Mutex::new(());

fn baselines() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots")
}

fn options(dir: &Path) -> SnapshotOptions {
    SnapshotOptions::new()
        .threshold(THRESHOLD)
        .max_failed_pixels(MAX_FAILED_PIXELS)
        .output_path(dir)
}

/// Whether `UPDATE_SNAPSHOTS` asks to rewrite baselines.
fn updating() -> bool {
    std::env::var("UPDATE_SNAPSHOTS")
        .is_ok_and(|v| !matches!(v.as_str(), "" | "0" | "false" | "no" | "off"))
}

fn render_on(shot: &Shot, backend: Backend, name: &str) -> Rendered {
    render(shot, backend).unwrap_or_else(|e| {
        panic!(
            "{name}: cannot render on {}: {e}\n(the snapshot tests need both Mesa drivers: \
             apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri mesa-vulkan-drivers)",
            backend.name()
        )
    })
}

/// Renders `shot` on every backend and compares each with the baseline `name`.
fn check(name: &str, shot: &Shot) {
    let _gpu = GPU.lock().unwrap_or_else(|e| e.into_inner());
    let mut failures = Vec::new();
    for (i, backend) in BACKENDS.into_iter().enumerate() {
        if i > 0 && updating() {
            break;
        }
        let rendered = render_on(shot, backend, name);
        assert_eq!(rendered.image.dimensions(), (shot.size[0], shot.size[1]));
        if let Err(e) = try_image_snapshot_options(&rendered.image, name, &options(&baselines())) {
            failures.push(format!("on {}: {e}", rendered.adapter));
        }
    }
    assert!(failures.is_empty(), "{name}:\n{}", failures.join("\n"));
}

fn shot(scene: &str, view: View) -> Shot {
    Shot::new(scene, view).expect("a built-in scene")
}

#[test]
fn app_experiment() {
    check("app_experiment", &shot("experiment", View::App));
}

#[test]
fn app_elastic_walls() {
    check("app_elastic_walls", &shot("elastic-walls", View::App));
}

#[test]
fn app_inclined_walls() {
    check("app_inclined_walls", &shot("inclined-walls", View::App));
}

#[test]
fn view_particles() {
    check("view_particles", &shot("experiment", View::Particles));
}

#[test]
fn view_velocity() {
    check("view_velocity", &shot("experiment", View::Velocity));
}

#[test]
fn view_density() {
    check("view_density", &shot("experiment", View::Density));
}

#[test]
fn view_temperature() {
    check("view_temperature", &shot("experiment", View::Temperature));
}

#[test]
fn fig2_three_panels() {
    check("fig2_three_panels", &shot("experiment", View::Fig2));
}

#[test]
fn panel_dark() {
    check("panel_dark", &shot("experiment", View::Panel));
}

#[test]
fn panel_light() {
    let mut s = shot("experiment", View::Panel);
    s.theme = egui::Theme::Light;
    check("panel_light", &s);
}

/// The colour-blind-safe scale: the temperature map and its bar in cividis.
#[test]
fn view_temperature_cividis() {
    let mut s = shot("experiment", View::Temperature);
    s.scale = grainbox::map_scale::MapScale::Cividis;
    check("view_temperature_cividis", &s);
}

/// A phone in portrait (390 × 844): the panel is a closed drawer, the view fills the
/// screen under a slim bar.
#[test]
fn phone_portrait_390x844() {
    let mut s = shot("experiment", View::App);
    s.size = [390, 844];
    check("phone_portrait_390x844", &s);
}

/// A phone in landscape (844 × 390).
#[test]
fn phone_landscape_844x390() {
    let mut s = shot("experiment", View::App);
    s.size = [844, 390];
    check("phone_landscape_844x390", &s);
}

/// Presentation mode on a classroom projector (1024 × 768) during the lesson's second
/// step: the panel folded into its strip, the large readouts, the lesson bar.
#[test]
fn present_lesson_1024x768() {
    let mut s = Shot::lesson_step(1, View::App).expect("a lesson step");
    s.present = true;
    s.size = [1024, 768];
    check("present_lesson_1024x768", &s);
}

/// Presentation mode at full HD (1920 × 1080) on the default scene, no lesson.
#[test]
fn present_1920x1080() {
    let mut s = shot("experiment", View::App);
    s.present = true;
    s.size = [1920, 1080];
    check("present_1920x1080", &s);
}

/// Renders the baseline `name`'s shot of `scene` and `view` with `key` set to `value` on
/// every backend, and requires it to fail the baseline by more than [`MAX_FAILED_PIXELS`]
/// pixels. Compared against a copy of the baseline, so that nothing is written next to
/// the real one.
fn must_fail(name: &str, (scene, view): (&str, View), change: Setting) {
    if updating() {
        eprintln!("UPDATE_SNAPSHOTS is set: skipped (it would rewrite the copy)");
        return;
    }
    let changed = shot(scene, view)
        .with(change.key, change.value)
        .expect("valid");
    let what = change.to_string();
    let baseline = baselines().join(format!("{name}.png"));
    let dir = out_dir(&format!("must-fail-{}", change.key.name()));
    std::fs::copy(&baseline, dir.join(format!("{name}.png")))
        .unwrap_or_else(|e| panic!("no baseline {}: {e}", baseline.display()));
    let _gpu = GPU.lock().unwrap_or_else(|e| e.into_inner());
    for backend in BACKENDS {
        let rendered = render_on(&changed, backend, name);
        match try_image_snapshot_options(&rendered.image, name, &options(&dir)) {
            Err(SnapshotError::Diff {
                diff,
                failing_pixels_by_threshold,
                ..
            }) => {
                eprintln!(
                    "{what} on {}: {diff} pixels over the threshold; by threshold: \
                     {failing_pixels_by_threshold:?}",
                    rendered.adapter
                );
                assert!(
                    diff as usize > MAX_FAILED_PIXELS,
                    "{what}: {diff} failing pixels on {}",
                    rendered.adapter
                );
            }
            Err(e) => panic!("{what}: expected a diff on {}, got: {e}", rendered.adapter),
            Ok(()) => panic!("{what} passed the {name} snapshot on {}", rendered.adapter),
        }
    }
}

/// The snapshots can fail: with elastic side walls (α_w = 1 instead of 0.7) the
/// temperature map differs from its baseline by more than the threshold, on both
/// backends.
#[test]
fn a_changed_alpha_w_fails_the_snapshot() {
    let temperature = ("experiment", View::Temperature);
    must_fail(
        "view_temperature",
        temperature,
        Setting::new(ParamKey::AlphaW, 1.0),
    );
}

/// One changed digit fails: N = 1001 instead of 1000 changes the panel's readout
/// "1000 disks N" by one glyph (and moves the slider's handle by less than a pixel).
#[test]
fn one_changed_digit_in_the_panel_fails_the_snapshot() {
    must_fail(
        "panel_dark",
        ("experiment", View::Panel),
        Setting::new(ParamKey::N, 1001),
    );
}

/// The largest per-pixel difference between `image` and the baseline `dir/name.png`, in
/// [`THRESHOLD`]'s unit (anti-aliased pixels excluded, as in the snapshot comparison),
/// to 0.01: the smallest threshold at which `image` passes with no failing pixel.
fn largest_difference(image: &image::RgbaImage, name: &str, dir: &Path) -> f32 {
    let passes = |threshold: f32| {
        let exact = SnapshotOptions::new()
            .threshold(threshold)
            .max_failed_pixels(0)
            .output_path(dir);
        try_image_snapshot_options(image, name, &exact).is_ok()
    };
    let (mut low, mut high) = (0.0_f32, 35_215.0_f32); // the largest YIQ distance there is
    if passes(low) {
        return 0.0;
    }
    while high - low > 0.01 {
        let mid = 0.5 * (low + high);
        if passes(mid) { high = mid } else { low = mid }
    }
    high
}

/// How far the two backends are apart, scenario by scenario: the number of pixels over
/// each per-pixel threshold and the largest per-pixel difference, GL against Vulkan;
/// and how far one changed digit (N = 1001 on the panel) is from its baseline. A
/// measurement, not a check:
///
///     cargo test --test snapshots backend_differences -- --ignored --nocapture
#[test]
#[ignore = "a measurement: run with --ignored --nocapture"]
fn backend_differences() {
    let dir = out_dir("backend-diff");
    let mut light = shot("experiment", View::Panel);
    light.theme = egui::Theme::Light;
    let scenarios = [
        ("app_experiment", shot("experiment", View::App)),
        ("app_elastic_walls", shot("elastic-walls", View::App)),
        ("app_inclined_walls", shot("inclined-walls", View::App)),
        ("view_particles", shot("experiment", View::Particles)),
        ("view_velocity", shot("experiment", View::Velocity)),
        ("view_density", shot("experiment", View::Density)),
        ("view_temperature", shot("experiment", View::Temperature)),
        ("fig2_three_panels", shot("experiment", View::Fig2)),
        ("panel_dark", shot("experiment", View::Panel)),
        ("panel_light", light),
    ];
    let _gpu = GPU.lock().unwrap_or_else(|e| e.into_inner());
    for (name, s) in &scenarios {
        let vk = render_on(s, Backend::Vulkan, name);
        let gl = render_on(s, Backend::Gl, name);
        vk.image
            .save(dir.join(format!("{name}.png")))
            .expect("saves");
        let exact = SnapshotOptions::new().threshold(0.0).output_path(&dir);
        match try_image_snapshot_options(&gl.image, *name, &exact) {
            Ok(()) => println!("{name}: identical"),
            Err(SnapshotError::Diff {
                failing_pixels_by_threshold,
                ..
            }) => println!(
                "{name}: largest {:.2}; by threshold {failing_pixels_by_threshold:?}",
                largest_difference(&gl.image, name, &dir)
            ),
            Err(e) => println!("{name}: {e}"),
        }
    }
    let digit = shot("experiment", View::Panel)
        .with(ParamKey::N, 1001)
        .expect("valid");
    for backend in BACKENDS {
        let r = render_on(&digit, backend, "panel_dark");
        let exact = SnapshotOptions::new().threshold(0.0).output_path(&dir);
        if let Err(SnapshotError::Diff {
            failing_pixels_by_threshold,
            ..
        }) = try_image_snapshot_options(&r.image, "panel_dark", &exact)
        {
            println!("N = 1001 on {}: {failing_pixels_by_threshold:?}", r.adapter);
        }
    }
}

#[test]
fn the_snapshot_command_writes_the_png_it_is_asked_for() {
    let dir = out_dir("snapshot-cli");
    let out = dir.join("density.png");
    let _gpu = GPU.lock().unwrap_or_else(|e| e.into_inner());
    let run = grainbox(&[
        "snapshot",
        "--scene",
        "experiment",
        "--set",
        "n=400",
        "--view",
        "density",
        "--size",
        "320x240",
        "--out",
        out.to_str().expect("a UTF-8 path"),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let image = image::open(&out).expect("a PNG");
    assert_eq!((image.width(), image.height()), (320, 240));
    // The picture is the one the flags ask for: the library's rendering of that shot.
    let mut asked = shot("experiment", View::Density)
        .with(ParamKey::N, 400)
        .expect("valid");
    asked.size = [320, 240];
    let library = render_on(&asked, Backend::Auto, "density.png");
    try_image_snapshot_options(&library.image, "density", &options(&dir))
        .unwrap_or_else(|e| panic!("grainbox snapshot and snapshot::render differ: {e}"));
    // And it shows a density map, not a blank or all-"no data" one: taken once the
    // picture is ready, cut just above the gas, noisy cells faded towards the "no data"
    // grey. Measured over seeds 1–8: 55–77 % of the map's rectangle on the palette (the
    // rest faded cells and the walls' margins), 187–223 brightness levels, the lower
    // half 2.8–7.6 times as bright as the upper half (the gas settles under gravity;
    // seed 1: 2.77), 2–216 pixels of cells faded all the way to "no data" (≤ 2 % of the
    // map).
    let map = read_map_picture(&out, Palette::Density);
    let (lower, upper) = map.lower_upper;
    let what = map.describe();
    assert_eq!(map.bar_width, 12, "{what}");
    assert!(
        map.map_pixels * 100 >= 45 * map.map_area,
        "less than half of the map on the palette: {what}"
    );
    assert!(map.map_pixels > 5_000, "{what}");
    assert!(map.no_data * 10 <= map.map_area, "{what}");
    assert!(map.levels >= 120, "{what}");
    assert!(lower > 2.0 * upper, "not denser at the bottom: {what}");
}

#[test]
fn the_snapshot_command_refuses_bad_flags_with_exit_code_2() {
    let out = out_dir("snapshot-bad").join("never.png");
    let out = out.to_str().expect("a UTF-8 path");
    for (args, names) in [
        (vec!["--view", "sideways"], "--view"),
        (vec!["--view", "app", "--size", "big"], "--size"),
        (vec!["--view", "app", "--size", "0x10"], "--size"),
        (vec!["--view", "app", "--scene", "nowhere"], "--scene"),
        (vec!["--view", "app", "--set", "alpha_w=7"], "alpha_w"),
        (vec!["--view", "app", "--time=-1"], "--time"),
        (vec!["--view", "app", "--theme", "pink"], "--theme"),
    ] {
        let mut all = vec!["snapshot", "--out", out];
        all.extend(&args);
        let run = grainbox(&all);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(names), "{args:?}: {stderr}");
    }
    let run = grainbox(&["snapshot", "--view", "app", "--out", "picture.jpg"]);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("--out"));
}

#[test]
fn views_and_backends_are_named_as_the_command_line_takes_them() {
    for (view, name) in View::ALL.into_iter().zip(View::NAMES) {
        assert_eq!(view.name(), name);
        assert_eq!(View::from_name(name), Some(view));
    }
    for name in Backend::NAMES {
        assert_eq!(Backend::from_name(name).map(Backend::name), Some(name));
    }
    assert_eq!(View::from_name("sideways"), None);
    let s = shot("experiment", View::Density)
        .with(ParamKey::AlphaW, 0.5)
        .expect("valid");
    assert_eq!(s.params.alpha_w, 0.5);
    assert!(
        shot("experiment", View::App)
            .with(ParamKey::AlphaW, 7.0)
            .is_err()
    );
    assert!(Shot::new("nowhere", View::App).is_err());
}

/// A snapshot of a setting that stalls (both collapse guards off on a dense inelastic
/// pile: an inelastic collapse within 0.1 s) is an error that says the simulation stalled
/// and writes no picture; before, it wrote one labelled with the time asked for
/// (`t = 20 s`, "averaging 0 s") and exited 0.
#[test]
fn a_snapshot_of_a_stalling_run_is_an_error_not_a_picture() {
    let dir = out_dir("snapshot-stall");
    let out = dir.join("stalled.png");
    let _ = std::fs::remove_file(&out);
    let _gpu = GPU.lock().unwrap_or_else(|e| e.into_inner());
    let mut args = vec![
        "snapshot",
        "--scene",
        "experiment",
        "--view",
        "density",
        "--time",
        "20",
    ];
    for set in STALLING {
        args.extend(["--set", set]);
    }
    args.extend([
        "--size",
        "320x240",
        "--out",
        out.to_str().expect("a UTF-8 path"),
    ]);
    let run = grainbox(&args);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success(), "exit 0 for a stalled run: {stderr}");
    assert!(stderr.contains("stalled"), "{stderr}");
    assert!(!out.exists(), "a picture of a stalled run was written");
}

/// A dense inelastic pile with both collapse guards off: it stalls (inelastic collapse).
const STALLING: [&str; 9] = [
    "n=300",
    "lx=20",
    "ly=60",
    "g_eff=9810",
    "alpha=0.6",
    "alpha_w=0.5",
    "base=elastic",
    "tc=0",
    "v_el=0",
];
