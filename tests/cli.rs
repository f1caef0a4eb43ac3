//! `grainbox bench core` prints its event mix, and `grainbox bench effects` and
//! `grainbox bench accuracy` write their files with the documented headers and numbers
//! that hold together (tiny settings, so this runs in seconds in the dev profile).

mod common;

use std::path::PathBuf;

use common::{MapPicture, Palette, arg, grainbox, grainbox_ok, out_dir, read_map_picture};

#[test]
fn bench_effects_writes_effects_csv() {
    let dir = out_dir("bench-effects");
    let d = arg(&dir);
    grainbox_ok(&[
        "bench",
        "effects",
        "--out",
        d,
        "--time",
        "0.05",
        "--repeats",
        "1",
        "--warmup",
        "0.05",
        "--n",
        "100",
    ]);
    let csv = std::fs::read_to_string(dir.join("effects.csv")).expect("effects.csv");
    let mut lines = csv.lines();
    let header = lines.next().expect("header");
    assert!(
        header.starts_with("effect,state,sim_s_per_wall_s"),
        "{header}"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(&rows[0][..2], &["none", "bare"]);
    // Every measurement runs a clone of its configuration's warmed state for the same
    // simulated time, so its events per simulated second are exact, not timed. An effect
    // that is off is the bare engine with its key set to the off value (and its other
    // knob, if any, at a costly one): it must do exactly the bare engine's events. So
    // must field sampling, which adds no event (gravity off is another gas).
    let events_per_sim_s = |r: &[&str]| -> f64 { r[5].parse().expect("a number") };
    let bare = events_per_sim_s(&rows[0]);
    assert!(bare > 0.0, "{csv}");
    for effect in [
        "gravity",
        "disk-disk-inelasticity",
        "side-wall-inelasticity",
        "tilted-walls",
        "piston-base",
        "collapse-guards",
        "friction",
        "friction-stepped",
        "field-sampling",
    ] {
        for state in ["off", "on"] {
            let row = rows
                .iter()
                .find(|r| r[0] == effect && r[1] == state)
                .unwrap_or_else(|| panic!("no {effect},{state} row in\n{csv}"));
            let speed: f64 = row[2].parse().expect("a number");
            assert!(speed > 0.0, "{row:?}");
            if effect != "gravity" && (state == "off" || effect == "field-sampling") {
                assert_eq!(
                    events_per_sim_s(row),
                    bare,
                    "{effect},{state} does other events than the bare engine: {row:?}"
                );
            }
        }
    }
}

#[test]
fn bench_accuracy_writes_csv_png_and_md() {
    let dir = out_dir("bench-accuracy");
    let d = dir.to_str().expect("utf-8 path");
    // Scale 0.1 on the experiment, 3 seeds: averaging runs of 0.5–16 simulated s.
    grainbox_ok(&[
        "bench",
        "accuracy",
        "--out",
        d,
        "--scale",
        "0.1",
        "--seeds",
        "3",
        "--references",
        "3",
    ]);
    let csv = std::fs::read_to_string(dir.join("accuracy.csv")).expect("accuracy.csv");
    let mut lines = csv.lines();
    let header = lines.next().expect("header");
    assert!(
        header.starts_with(
            "knob,value,wall_time_s,error,bias,bias_err,noise,noise_err,error_density,\
             error_temperature,error_velocity,bias_density,bias_temperature,bias_velocity"
        ),
        "{header}"
    );
    let columns: Vec<&str> = header.split(',').collect();
    let col = |name: &str| {
        columns
            .iter()
            .position(|c| *c == name)
            .unwrap_or_else(|| panic!("no {name} in {header}"))
    };
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    for knob in [
        "averaging_time_s",
        "sample_dt_s",
        "grid_mm",
        "tc_s",
        "v_el_mm_s",
        "friction_dt_s",
    ] {
        let n = rows.iter().filter(|r| r[0] == knob).count();
        assert!(n >= 3, "{n} rows for {knob}");
        assert!(
            rows.iter()
                .filter(|r| r[0] == knob)
                .all(|r| r[col("group")] == "knob")
        );
    }
    // The base model is no knob: one model comparison, labelled as such.
    assert_eq!(rows.iter().filter(|r| r[0] == "base").count(), 0);
    let model: Vec<&Vec<&str>> = rows.iter().filter(|r| r[col("group")] == "model").collect();
    assert_eq!(model.len(), 1, "{csv}");
    assert_eq!(model[0][col("reference")], "default");
    assert_eq!(rows.iter().filter(|r| r[0] == "preset").count(), 3);
    let number = |r: &[&str], name: &str| -> f64 { r[col(name)].parse().expect("a number") };
    for r in &rows {
        let (wall, coverage) = (number(r, "wall_time_s"), number(r, "coverage"));
        assert!(wall > 0.0, "{r:?}");
        assert!((0.0..=1.0).contains(&coverage), "{r:?}");
        assert_eq!(number(r, "seeds"), 3.0, "{r:?}");
        if coverage > 0.5 {
            let (error, bias, noise) = (number(r, "error"), number(r, "bias"), number(r, "noise"));
            assert!(error > 0.0 && noise > 0.0 && bias >= 0.0, "{r:?}");
            assert!(number(r, "bias_err") >= 0.0, "{r:?}");
            assert!(number(r, "noise_err") > 0.0, "{r:?}");
            // error² = bias² + noise², to the columns' five decimals (±5e-6 each); where
            // bias² is negative (a bias below its error) the bias column is clipped at
            // zero and error² = bias² + noise² ≤ noise².
            let rounding = 1e-5 * (error + bias + noise) + 1e-10;
            let excess = error * error - (bias * bias + noise * noise);
            if bias > 0.0 {
                assert!(
                    excess.abs() <= rounding,
                    "error² − bias² − noise² = {excess:e}: {r:?}"
                );
            } else {
                assert!(
                    excess <= rounding,
                    "error² − noise² = {excess:e} with no bias: {r:?}"
                );
            }
        }
    }
    // Longer averaging, less noise: about 1/√t over 0.5–8 s (a factor 4 down over 16×
    // the time, give or take the seeds' scatter).
    let averaging: Vec<&Vec<&str>> = rows.iter().filter(|r| r[0] == "averaging_time_s").collect();
    for r in &averaging {
        assert_eq!(
            number(r, "value"),
            number(r, "sim_time_s"),
            "simulated time: {r:?}"
        );
    }
    let (first, last) = (averaging[0], averaging[averaging.len() - 1]);
    // The averaging rows are one setting at several times: each row's wall time is that
    // setting's cost per simulated second times its simulated time (to the column's four
    // decimals).
    let per_sim_s = number(last, "wall_time_s") / number(last, "sim_time_s");
    for r in &averaging {
        let want = per_sim_s * number(r, "sim_time_s");
        assert!(
            (number(r, "wall_time_s") - want).abs()
                <= 5e-5 * (1.0 + want / number(last, "wall_time_s")) + 1e-9,
            "wall time {} s, {want:.5} s at the longest row's {per_sim_s:.5} s per simulated s: {r:?}",
            number(r, "wall_time_s")
        );
    }
    let slope = (number(last, "noise") / number(first, "noise")).ln()
        / (number(last, "sim_time_s") / number(first, "sim_time_s")).ln();
    assert!((-0.8..-0.3).contains(&slope), "noise slope {slope}");
    let png = std::fs::read(dir.join("accuracy.png")).expect("accuracy.png");
    assert_eq!(&png[1..4], b"PNG");
    let md = std::fs::read_to_string(dir.join("accuracy.md")).expect("accuracy.md");
    assert!(
        md.contains("| knob | value | wall s | error | bias | noise |"),
        "{md}"
    );
    assert!(md.contains("| target error |"), "{md}");
    let table = std::fs::read_to_string(dir.join("prices_table.rs")).expect("prices_table.rs");
    assert!(table.contains("pub const PRICES: Prices"), "{table}");
}

#[test]
fn bad_bench_flags_exit_with_code_2() {
    let dir = out_dir("bench-bad");
    let d = arg(&dir);
    for (args, flag) in [
        (["bench", "effects", "--out", d, "--time", "0"], "--time"),
        (
            ["bench", "effects", "--out", d, "--repeats", "0"],
            "--repeats",
        ),
        (["bench", "accuracy", "--out", d, "--scale", "0"], "--scale"),
        (
            ["bench", "accuracy", "--out", d, "--scene", "nowhere"],
            "--scene",
        ),
        (
            ["bench", "core", "--only", "warp", "--seconds", "1"],
            "--only",
        ),
    ] {
        let out = grainbox(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(flag), "{args:?}: {stderr}");
    }
}

/// `bench core` prints each scene's event mix, and for the paper scene the event rate that
/// 500 simulated s per wall s would take: its events per simulated second × 500.
#[test]
fn bench_core_prints_the_event_mix_and_what_the_target_takes() {
    let out = grainbox_ok(&["bench", "core", "--only", "paper", "--events", "20000"]);
    let text = String::from_utf8_lossy(&out.stdout);
    let mut lines = text.lines();
    let header = lines.next().expect("a header");
    for column in [
        "Mev/s",
        "Mcoll/s",
        "sim s/wall s",
        "ev/sim s",
        "cell%",
        "stale%",
    ] {
        assert!(header.contains(column), "{header}");
    }
    let row = lines.next().expect("the paper row");
    assert!(row.starts_with("paper scene"), "{row}");
    let numbers: Vec<f64> = row
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    let [.., per_sim_s, cell, stale] = numbers[..] else {
        panic!("{row}");
    };
    // The dilute paper scene is dominated by cell crossings, and its events per
    // simulated second are set by the physics and the cell grid, not the machine:
    // measured over windows of 2e4 to 1e6 events, 90 400–91 800 events per simulated
    // second, 88.9–89.4 % cell crossings, 1.2 % stale (here 91 849, 88.9 %, 1.2 %).
    // A change to the cells (issue 17) moves them on purpose: measure again.
    assert!((87.0..91.5).contains(&cell), "{row}");
    assert!((0.8..1.8).contains(&stale), "{row}");
    assert!((86_000.0..96_000.0).contains(&per_sim_s), "{row}");
    let need = lines.next().expect("the target line");
    let m: Vec<f64> = need
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    assert_eq!(m.len(), 3, "{need}");
    assert_eq!(m[0], 500.0, "{need}");
    assert!(
        (m[1] - per_sim_s * 500.0 / 1e6).abs() < 0.1 + 0.01 * m[1],
        "{need}"
    );
    // Without the cell crossings: the share of events that are not (each number to its
    // printed digits: 0.05 M events/s, 0.05 %).
    let without_cells = m[1] * (1.0 - cell / 100.0);
    assert!(
        (m[2] - without_cells).abs() < 0.1 + 1e-3 * m[1],
        "{need}: {without_cells:.2} M without the {cell} % cell crossings"
    );
}

/// `grainbox run` writes fields.json, the maps and the convection summary; bad `--grid`
/// values, scenes, settings and members are refused with exit code 2; `grainbox sweep`
/// writes sweep.csv and its plot.
#[test]
fn command_line_writes_fields_maps_and_sweeps() {
    let dir = out_dir("fields");
    let out = dir.join("run");
    grainbox_ok(&[
        "run",
        "--scene",
        "equilibrium",
        "--time",
        "3",
        "--grid",
        "20",
        "--out",
        arg(&out),
    ]);
    for file in [
        "fields.json",
        "density.png",
        "temperature.png",
        "velocity.png",
    ] {
        assert!(out.join(file).exists(), "{file} missing");
    }
    // The maps are pictures with the box, its axes and a colour bar or legend beside it
    // (wider than the box alone), and they show the equilibrium gas: read from their
    // pixels as the snapshot command's are (tests/snapshots.rs).
    for file in ["density.png", "temperature.png", "velocity.png"] {
        let img = image::open(out.join(file)).expect("a PNG").to_rgb8();
        assert!(
            img.width() > 300 && img.height() > 300,
            "{file}: {:?}",
            img.dimensions()
        );
    }
    maps_show_an_equilibrium_gas(&out);
    let read = |p: PathBuf| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p).expect("read")).expect("json")
    };
    let fields = read(out.join("fields.json"));
    assert_eq!(fields["cell"], 20.0);
    let ny = fields["ny"].as_u64().expect("ny") as usize;
    let nx = fields["nx"].as_u64().expect("nx") as usize;
    for key in [
        "nu", "ux", "uy", "T", "samples", "stderr_T", "stderr_u", "psi",
    ] {
        let rows = fields[key].as_array().expect(key);
        assert_eq!(rows.len(), ny, "{key}");
        assert!(
            rows.iter()
                .all(|r| r.as_array().is_some_and(|r| r.len() == nx))
        );
    }
    let summary = read(out.join("summary.json"));
    let conv = &summary["convection"];
    for key in ["cells", "side_flow", "cell_width", "intensity", "symmetry"] {
        assert!(conv.get(key).is_some(), "convection.{key} missing");
    }

    let bad_dir = dir.join("bad");
    for (bad, names) in [
        (vec!["--grid", "0"], "--grid"),
        (vec!["--grid", "abc"], "--grid"),
        (vec!["--set", "grid=20"], "use --grid 20"),
        (vec!["--set", "alpha_w=abc"], "alpha_w"),
        (vec!["--set", "alpha_w=7"], "alpha_w"),
        // An unknown key: the message lists the table's keys.
        (
            vec!["--set", "warp=1"],
            "unknown key; known keys: n, lx, ly, tilt, g_eff",
        ),
        (
            vec!["--set", "base=wood"],
            "not one of thermal, piston, elastic",
        ),
        (vec!["--set", "alpha_w"], "expected KEY=VALUE"),
        (vec!["--scene", "nowhere"], "--scene"),
        (vec!["--warmup=-1"], "--warmup"),
        (vec!["--scene", "v0-scan", "--member", "99"], "--member"),
        (vec!["--scene", "experiment", "--member", "0"], "--member"),
    ] {
        let mut args = vec!["run", "--time", "0.1", "--out", arg(&bad_dir)];
        args.extend(&bad);
        let run = grainbox(&args);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{bad:?}: {stderr}");
        assert!(stderr.contains(names), "{bad:?}: {stderr}");
        assert!(
            !bad_dir.join("summary.json").exists(),
            "{bad:?}: a refused run wrote output"
        );
    }
    let run = grainbox(&["sweep", "--scene", "experiment", "--out", arg(&bad_dir)]);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("not a sweep"));

    // One member by label, then the whole sweep, very short.
    let member = dir.join("member");
    grainbox_ok(&[
        "run",
        "--scene",
        "v0-scan",
        "--member",
        "g=350_v0sq=100000",
        "--time",
        "0.2",
        "--out",
        arg(&member),
    ]);
    let summary = read(member.join("summary.json"));
    assert_eq!(summary["member"], "g=350_v0sq=100000");
    assert_eq!(summary["seed"], 1 + 7);
    let sweep = dir.join("sweep");
    grainbox_ok(&[
        "sweep",
        "--scene",
        "v0-scan",
        "--time",
        "0.2",
        "--warmup",
        "0",
        "--jobs",
        "2",
        "--out",
        arg(&sweep),
    ]);
    let csv = std::fs::read_to_string(sweep.join("sweep.csv")).expect("sweep.csv");
    assert_eq!(csv.lines().count(), 16, "{csv}");
    assert!(sweep.join("width_vs_v0sq.png").exists());
}

/// The app's benchmarks run and print what they measure (one frame, one round: a check
/// that they still work, not a measurement).
#[test]
fn app_benches_print_frame_times_and_preset_prices() {
    let out = grainbox_ok(&["bench", "frame", "--frames", "1"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(text.matches("frame CPU mean").count(), 5, "{text}");
    for piece in [
        "sampler.fields()",
        "map image (both)",
        "ψ contours",
        "grid ",
    ] {
        assert!(text.contains(piece), "{piece} missing: {text}");
    }
    let out = grainbox_ok(&["bench", "presets", "--seeds", "1", "--rounds", "1"]);
    let text = String::from_utf8_lossy(&out.stdout);
    for preset in ["quick", "classroom", "measurement"] {
        assert!(
            text.lines().any(|l| l
                .trim_start()
                .starts_with(&format!("{preset}: overhead median"))),
            "{preset} missing: {text}"
        );
    }
}

/// docs/cli.md's table of `--set` keys describes every row of the parameter table.
#[test]
fn the_cli_doc_describes_every_parameter_key() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/cli.md");
    let doc = std::fs::read_to_string(path).expect("docs/cli.md");
    for key in grainbox_core::ParamKey::ALL {
        let name = format!("`{}`", key.name());
        assert!(
            doc.lines()
                .any(|l| l.starts_with("| `") && l.contains(&name)),
            "docs/cli.md's key table does not describe {name}"
        );
    }
}

/// `--window S` writes one row of windows.csv per S simulated seconds, contiguous, the
/// last one closed at the end of the run; `--window 0` is refused.
#[test]
fn run_writes_one_row_per_window() {
    let dir = out_dir("windows");
    let out = dir.join("run");
    grainbox_ok(&[
        "run",
        "--scene",
        "equilibrium",
        "--time",
        "3",
        "--window",
        "1",
        "--grid",
        "20",
        "--out",
        arg(&out),
    ]);
    let csv = std::fs::read_to_string(out.join("windows.csv")).expect("windows.csv");
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some(
            "t_start,t_end,cells,symmetry,side_flow_left,side_flow_right,intensity,intensity_err,turn"
        )
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .enumerate()
                .filter(|(k, _)| *k != 4 && *k != 5)
                .map(|(_, v)| v.parse().expect("a number"))
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 3, "{csv}");
    for (k, r) in rows.iter().enumerate() {
        assert!(
            (r[0] - k as f64).abs() < 1e-9 && (r[1] - (k + 1) as f64).abs() < 1e-9,
            "{r:?}"
        );
        let turn = r[6];
        assert!(turn.is_nan() || (-1.0..=1.0).contains(&turn), "{r:?}");
    }
    let bad = grainbox(&[
        "run",
        "--time",
        "1",
        "--window",
        "0",
        "--out",
        arg(&dir.join("bad")),
    ]);
    assert_eq!(bad.status.code(), Some(2), "{bad:?}");
}

/// `grainbox run`'s maps of the equilibrium scene (3 s on 20 mm cells) in `dir`, read
/// from their pixels: the density and temperature maps are maps beside their colour bar,
/// most of the map's rectangle on the palette and little "no data"; the density falls
/// with height (barometric) and the temperature does not (isothermal); the velocity map
/// has its arrows and, the gas having no flow, no ψ contour.
fn maps_show_an_equilibrium_gas(dir: &std::path::Path) {
    // Measured (seed 1): 98–99 % of the map's 160 × 557 pixels on the palette, 146–148
    // levels, no "no data" pixel; the density's lower half 2.7 times as bright as its
    // upper half, the temperature's 1.2 times; 1171 arrow pixels.
    let is_a_map = |map: &MapPicture, file: &str| {
        let what = format!("{file}: {}", map.describe());
        assert_eq!(map.bar_width, 13, "{what}");
        assert!(
            map.map_pixels * 100 >= 80 * map.map_area,
            "less than 80 % of the map on the palette: {what}"
        );
        assert!(map.map_pixels > 50_000, "{what}");
        assert!(map.no_data * 20 <= map.map_area, "{what}");
        assert!(map.levels >= 100, "{what}");
        what
    };
    let density = read_map_picture(&dir.join("density.png"), Palette::Density);
    let what = is_a_map(&density, "density.png");
    let (lower, upper) = density.lower_upper;
    assert!(lower > 2.0 * upper, "not denser at the bottom: {what}");
    let temperature = read_map_picture(&dir.join("temperature.png"), Palette::Temperature);
    let what = is_a_map(&temperature, "temperature.png");
    let (lower, upper) = temperature.lower_upper;
    assert!(
        (0.5..2.0).contains(&(lower / upper)),
        "not the same temperature below and above: {what}"
    );
    // The velocity map: arrow pixels (the arrow colour over the map's dark pane, at
    // their opacity) and no contour pixel.
    let img = image::open(dir.join("velocity.png"))
        .expect("a PNG")
        .to_rgb8();
    let near = |p: &image::Rgb<u8>, c: egui::Color32| {
        p.0.iter()
            .zip([c.r(), c.g(), c.b()])
            .all(|(a, b)| a.abs_diff(b) <= 8)
    };
    let arrow = grainbox::app::flow::ARROW_COLOUR;
    let pane = [14.0, 14.0, 14.0];
    let on_arrow = |p: &image::Rgb<u8>| {
        let target = [arrow.r(), arrow.g(), arrow.b()].map(f64::from);
        let a: Vec<f64> = (0..3)
            .map(|k| (f64::from(p.0[k]) - pane[k]) / (target[k] - pane[k]))
            .collect();
        a[1] > 0.1 && (a[0] - a[1]).abs() < 0.05 && (a[2] - a[1]).abs() < 0.05
    };
    // Within the map's columns (the velocity map has the density map's frame): the
    // legend's text is in the arrow colour too.
    let (x0, x1) = density.map_columns;
    let arrows = img
        .enumerate_pixels()
        .filter(|(x, _, p)| (x0..=x1).contains(x) && on_arrow(p))
        .count();
    let psi = img
        .pixels()
        .filter(|p| near(p, grainbox::app::flow::PSI_POS) || near(p, grainbox::app::flow::PSI_NEG))
        .count();
    assert!(arrows > 500, "velocity.png: {arrows} arrow pixels");
    assert_eq!(psi, 0, "velocity.png: ψ contours of a gas without flow");
}
