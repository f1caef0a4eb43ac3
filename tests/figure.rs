//! `grainbox figure fig2|fig3|fig4` on tiny settings: each writes the numbers it draws
//! (its CSV with the documented columns), `claims.csv` with a verdict per claim, and a
//! picture whose panels are where `figure.json` says, framed and not blank; a rerun
//! does not run finished members again; keys a figure varies itself are refused.

mod common;

use std::path::Path;

use common::{arg, grainbox, grainbox_ok, out_dir};

/// The tiles' frame colour (src/cli/figure/layout.rs) and the figures' background.
const FRAME: [u8; 3] = [55, 55, 62];
const BG: [u8; 3] = [20, 20, 24];

fn csv(path: &Path) -> (String, Vec<String>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines().map(str::to_owned);
    (lines.next().expect("a header"), lines.collect())
}

/// Checks every panel figure.json lists for `picture`: framed in FRAME, with a picture
/// inside (many colours, not only background), on a background outside; returns how
/// many there are.
fn panels(dir: &Path, picture: &str) -> usize {
    let meta: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("figure.json")).expect("figure.json"),
    )
    .expect("JSON");
    let entry = meta["pictures"]
        .as_array()
        .expect("pictures")
        .iter()
        .find(|p| p["picture"] == picture)
        .unwrap_or_else(|| panic!("{picture} in {meta}"));
    let img = image::open(dir.join(picture)).expect("a PNG").to_rgb8();
    let list = entry["panels"].as_array().expect("panels");
    for p in list {
        let at = |k: &str| p[k].as_u64().expect("a number") as u32;
        let (x, y, w, h) = (at("x"), at("y"), at("w"), at("h"));
        assert!(
            x + w <= img.width() && y + h <= img.height(),
            "{p} outside {}×{}",
            img.width(),
            img.height()
        );
        for (px, py) in [
            (x, y + h / 2),
            (x + w - 1, y + h / 2),
            (x + w / 2, y),
            (x + w / 2, y + h - 1),
        ] {
            assert_eq!(
                img.get_pixel(px, py).0,
                FRAME,
                "{picture}: no frame at ({px}, {py}) of {p}"
            );
        }
        assert_eq!(
            img.get_pixel(x.saturating_sub(3), y + h / 2).0,
            BG,
            "{picture}: gutter left of {p}"
        );
        let mut colours = std::collections::HashSet::new();
        let mut not_bg = 0usize;
        for py in (y + 1..y + h - 1).step_by(2) {
            for px in (x + 1..x + w - 1).step_by(2) {
                let c = img.get_pixel(px, py).0;
                colours.insert(c);
                not_bg += usize::from(c != BG);
            }
        }
        assert!(
            colours.len() > 20 && not_bg > 500,
            "{picture}: panel {p} looks blank ({} colours)",
            colours.len()
        );
    }
    list.len()
}

fn claims(dir: &Path) -> Vec<Vec<String>> {
    let (header, rows) = csv(&dir.join("claims.csv"));
    assert_eq!(header, "figure,claim,quantity,value,stderr,holds,basis");
    let mut out = Vec::new();
    for r in rows {
        // Split on commas outside quotes.
        let (mut cells, mut cur, mut quoted) = (Vec::new(), String::new(), false);
        for ch in r.chars() {
            match ch {
                '"' => quoted = !quoted,
                ',' if !quoted => cells.push(std::mem::take(&mut cur)),
                c => cur.push(c),
            }
        }
        cells.push(cur);
        assert_eq!(cells.len(), 7, "{r}");
        assert!(
            ["yes", "no", "undecided", "measured"].contains(&cells[5].as_str()),
            "{r}"
        );
        out.push(cells);
    }
    out
}

/// A fig3 of two boxes in a few seconds.
const TINY_FIG3: [&str; 12] = [
    "figure",
    "fig3",
    "--lx",
    "90,180",
    "--seeds",
    "1",
    "--warmup",
    "5",
    "--time",
    "20",
    "--set",
    "g_eff=3000",
];

#[test]
fn fig3_draws_one_framed_panel_per_box_and_decides_its_claims() {
    let dir = out_dir("figure-fig3");
    let run: Vec<&str> = TINY_FIG3
        .iter()
        .copied()
        .chain(["--out", arg(&dir)])
        .collect();
    grainbox_ok(&run);
    let (header, rows) = csv(&dir.join("fig3.csv"));
    assert_eq!(
        header,
        "lx,n,layers,g_eff,v0_sq,alpha,alpha_w,runs,runs_with_two_rolls,width,width_se,intensity,intensity_se"
    );
    assert_eq!(rows.len(), 2);
    assert!(
        rows[0].starts_with("90,250,") && rows[1].starts_with("180,500,"),
        "{rows:?}"
    );
    assert_eq!(panels(&dir, "fig3.png"), 2);
    let c = claims(&dir);
    let constant = c
        .iter()
        .find(|r| r[1] == "the roll width does not depend on Lx")
        .expect("the claim");
    assert_ne!(constant[5], "measured");
    assert_eq!(
        c.iter().filter(|r| r[5] == "measured").count(),
        2,
        "a width row per box: {c:?}"
    );
    // A rerun finds every member done and runs none again.
    let stamp = |p: &str| {
        std::fs::metadata(dir.join("members").join(p).join("summary.json"))
            .and_then(|m| m.modified())
            .expect("a member")
    };
    let before = stamp("lx=90_s1");
    let again = grainbox_ok(&run);
    assert!(String::from_utf8_lossy(&again.stderr).contains("2 of 2 members already done"));
    assert_eq!(stamp("lx=90_s1"), before);
}

#[test]
fn fig4_has_a_line_per_g_eff_and_a_claim_per_line() {
    let dir = out_dir("figure-fig4");
    grainbox_ok(&[
        "figure",
        "fig4",
        "--g",
        "3000,9810",
        "--v0sq",
        "5e4,1e5",
        "--seeds",
        "1",
        "--warmup",
        "5",
        "--time",
        "10",
        "--set",
        "lx=180",
        "--set",
        "n=500",
        "--out",
        arg(&dir),
    ]);
    let (header, rows) = csv(&dir.join("fig4.csv"));
    assert_eq!(
        header,
        "g_eff,v0_sq,runs,runs_with_two_rolls,width,width_se,centre_width,centre_width_se"
    );
    assert_eq!(rows.len(), 4);
    assert!(
        rows[0].starts_with("3000,50000,") && rows[3].starts_with("9810,100000,"),
        "{rows:?}"
    );
    // Where every run has two rolls, the roll centres lie near the walls (the rolls are
    // ~20–40 mm wide here, in a 90 mm half box), within half the other width of it.
    for row in &rows {
        let f: Vec<&str> = row.split(',').collect();
        if f[2] == f[3] {
            let width: f64 = f[4].parse().expect("a width");
            let centre: f64 = f[6].parse().expect("a centre width");
            assert!(
                centre > 0.0 && centre < 60.0 && (centre - width).abs() < 0.5 * width,
                "{row}"
            );
        }
    }
    let c = claims(&dir);
    assert_eq!(
        c.iter()
            .filter(|r| r[1].contains("the width grows with v0²"))
            .count(),
        2
    );
    assert_eq!(
        c.iter()
            .filter(|r| r[1].contains("falls monotonically"))
            .count(),
        1
    );
    // Two g_eff are too few to be non-monotonic: no such claim is decided.
    assert!(!c.iter().any(|r| r[1].contains("non-monotonic")), "{c:?}");
    let img = image::open(dir.join("fig4.png")).expect("a PNG").to_rgb8();
    // The first two series colours of src/cli/plot.rs, one line per g_eff.
    for colour in [[230, 80, 60], [60, 150, 230]] {
        let n = img.pixels().filter(|p| p.0 == colour).count();
        assert!(n > 30, "fig4.png: {n} pixels of the line colour {colour:?}");
    }
}

#[test]
fn fig2_shows_velocity_temperature_and_density_of_both_experiments() {
    let dir = out_dir("figure-fig2");
    grainbox_ok(&[
        "figure",
        "fig2",
        "--seeds",
        "1",
        "--warmup",
        "5",
        "--time",
        "10",
        "--set",
        "n=300",
        "--out",
        arg(&dir),
    ]);
    assert_eq!(panels(&dir, "fig2.png"), 6);
    let (header, rows) = csv(&dir.join("fig2.csv"));
    assert!(header.starts_with("panel,scene,runs,"), "{header}");
    assert!(
        rows[0].starts_with("A,experiment,1,") && rows[1].starts_with("B,inclined-walls,1,"),
        "{rows:?}"
    );
    let c = claims(&dir);
    let t = c
        .iter()
        .find(|r| r[1] == "A: T_max/(m v0²) = 0.08")
        .expect("the claim");
    let v: f64 = t[3].parse().expect("a measured T_max");
    assert!(v > 0.0 && v < 10.0, "{t:?}");
}

#[test]
fn keys_a_figure_varies_itself_are_refused_before_anything_runs() {
    let dir = out_dir("figure-refused");
    for (args, says) in [
        (vec!["figure", "fig3", "--set", "lx=100"], "--lx"),
        (vec!["figure", "fig3", "--set", "n=100"], "--layers"),
        (vec!["figure", "fig4", "--set", "g_eff=100"], "--g"),
        (vec!["figure", "fig4", "--set", "freq=20"], "--v0sq"),
        (vec!["figure", "fig3", "--lx", "180,-5"], "--lx"),
        (vec!["figure", "fig2", "--set", "alpha=2"], "alpha"),
        (vec!["figure", "fig5"], "fig5"),
    ] {
        let mut a = args.clone();
        a.extend(["--out", arg(&dir)]);
        let out = grainbox(&a);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    assert!(!dir.join("members").exists(), "nothing ran");
}

/// A figure's members in two chunks (as two batch jobs would run them), then the same
/// command without --chunk: it runs none and draws the numbers of one machine's run;
/// --plan lists the members, and a member past the end is refused before anything runs.
#[test]
fn a_figure_in_chunks_draws_what_one_run_draws() {
    let dir = out_dir("figure-chunks");
    let (one, parts) = (dir.join("one"), dir.join("parts"));
    let with = |extra: &[&str]| -> Vec<String> {
        TINY_FIG3
            .iter()
            .chain(extra)
            .map(|s| s.to_string())
            .collect()
    };
    let run = |args: Vec<String>| {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        grainbox_ok(&a)
    };
    run(with(&["--out", arg(&one)]));
    let plan = run(with(&["--plan"]));
    let text = String::from_utf8_lossy(&plan.stdout).into_owned();
    assert!(
        text.contains("spec fig3") && text.contains("lx=90_s1") && text.contains("lx=180_s1"),
        "{text}"
    );
    let bad = with(&["--member", "2", "--out", arg(&parts)]);
    let refused = grainbox(&bad.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("0..1"));
    assert!(!parts.exists(), "a refused part wrote {}", parts.display());
    for chunk in ["1/2", "2/2"] {
        run(with(&["--chunk", chunk, "--out", arg(&parts)]));
        assert!(!parts.join("fig3.csv").exists(), "a part drew the figure");
    }
    let draw = run(with(&["--out", arg(&parts)]));
    assert!(String::from_utf8_lossy(&draw.stderr).contains("2 of 2 members already done"));
    for file in ["fig3.csv", "claims.csv"] {
        assert_eq!(
            std::fs::read_to_string(parts.join(file)).expect("the parts' file"),
            std::fs::read_to_string(one.join(file)).expect("one run's file"),
            "{file}"
        );
    }
}
