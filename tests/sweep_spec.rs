//! Sweep spec files, `grainbox sweep --plan/--member/--chunk` and `grainbox merge`: bad
//! specs and selections are refused before anything runs, chunked runs on "two machines"
//! merge to exactly what one machine's sweep writes, a killed member (a sweep killed
//! mid-run, or the leftovers of one killed while writing) is redone on rerun, and merges
//! across specs or builds stop. Tiny members (100 disks, a few simulated seconds at
//! most), so this runs in seconds.

mod common;

use std::path::{Path, PathBuf};

use common::{arg, grainbox, grainbox_ok, out_dir};

/// Three members (alpha_w = 0.5, 0.7, 1), seeds 5, 6, 7.
const TINY: &str = r#"
name = "tiny"
warmup = 0.2
time = 0.5
seed = 5
[set]
n = 100
[grid]
alpha_w = [0.5, 0.7, 1.0]
"#;

const LABELS: [&str; 3] = ["alpha_w=0.5", "alpha_w=0.7", "alpha_w=1"];

fn write_spec(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("writes the spec");
    path
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Runs grainbox with `args` and a plain progress line at every report (stderr is not a
/// terminal here); requires it to succeed and returns its stderr.
fn with_plain_progress(args: &[&str]) -> String {
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_grainbox"))
        .args(args)
        .env("GRAINBOX_PROGRESS_S", "0")
        .output()
        .expect("grainbox runs");
    let err = stderr(&run);
    assert!(run.status.success(), "grainbox {args:?}: {err}");
    err
}

fn read(path: PathBuf) -> String {
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// sweep.csv without its wall_s column: the one column that is a measurement of the
/// machine (the wall time each member took), not of the simulation.
fn without_wall_time(csv: &str) -> String {
    let header: Vec<&str> = csv.lines().next().expect("a header").split(',').collect();
    let wall = header
        .iter()
        .position(|c| *c == "wall_s")
        .expect("a wall_s column");
    csv.lines()
        .map(|l| {
            let mut cells: Vec<&str> = l.split(',').collect();
            cells.remove(wall);
            cells.join(",")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn bad_specs_are_refused_before_anything_runs() {
    let dir = out_dir("spec-refused");
    let out = dir.join("out");
    for (name, text, wants) in [
        (
            "unknown-top.toml",
            "name = \"t\"\nwamrup = 1\n",
            &["wamrup", "warmup", "time"][..],
        ),
        (
            "unknown-key.toml",
            "name = \"t\"\n[set]\nwarp = 1\n",
            &["warp", "unknown key; known keys: n, lx, ly"][..],
        ),
        (
            "out-of-range.toml",
            "name = \"t\"\n[grid]\nalpha_w = [0.5, 7]\n",
            &["alpha_w", "7 is outside", "[0, 1]"][..],
        ),
        (
            "bad-choice.toml",
            "name = \"t\"\n[[sets]]\nbase = \"wood\"\n",
            &["base", "thermal, piston, elastic"][..],
        ),
        (
            "bad-time.toml",
            "name = \"t\"\ntime = -1\n",
            &["time", "> 0"][..],
        ),
    ] {
        let spec = write_spec(&dir, name, text);
        let run = grainbox(&["sweep", "--spec", arg(&spec), "--out", arg(&out)]);
        let err = stderr(&run);
        assert_eq!(run.status.code(), Some(2), "{name}: {err}");
        for want in wants {
            assert!(err.contains(want), "{name}: no '{want}' in: {err}");
        }
        assert!(
            !out.exists(),
            "{name}: a refused sweep wrote {}",
            out.display()
        );
    }
}

#[test]
fn plan_lists_members_and_bad_selections_are_refused() {
    let dir = out_dir("spec-plan");
    let spec = write_spec(&dir, "tiny.toml", TINY);
    let plan = grainbox_ok(&["sweep", "--spec", arg(&spec), "--plan"]);
    let text = String::from_utf8_lossy(&plan.stdout);
    let lines: Vec<&str> = text.lines().collect();
    assert!(
        lines[0].contains("spec tiny") && lines[0].contains("3 members"),
        "{text}"
    );
    assert!(
        lines[1].contains("alpha_w"),
        "the varying key heads a column: {text}"
    );
    for (k, label) in LABELS.iter().enumerate() {
        let cells: Vec<&str> = lines[2 + k].split_whitespace().collect();
        assert_eq!(
            cells[..3],
            [k.to_string().as_str(), label, &(5 + k).to_string()]
        );
    }
    let chunk = grainbox_ok(&["sweep", "--spec", arg(&spec), "--plan", "--chunk", "2/2"]);
    let text = String::from_utf8_lossy(&chunk.stdout);
    assert_eq!(
        text.lines().count(),
        3,
        "chunk 2/2 of 3 is member 1: {text}"
    );
    assert!(text.contains(LABELS[1]));

    let out = dir.join("out");
    for (bad, wants) in [
        (vec!["--member", "3"], "0..2"),
        (vec!["--member", "alpha_w=0.9"], "no such member"),
        (vec!["--chunk", "3/2"], "--chunk"),
        (vec!["--chunk", "0/2"], "--chunk"),
        (vec!["--chunk", "1/4"], "1 ≤ k ≤ n ≤ 3"),
        (vec!["--chunk", "two"], "--chunk"),
    ] {
        let mut args = vec!["sweep", "--spec", arg(&spec), "--out", arg(&out)];
        args.extend(&bad);
        let run = grainbox(&args);
        let err = stderr(&run);
        assert_eq!(run.status.code(), Some(2), "{bad:?}: {err}");
        assert!(err.contains(wants), "{bad:?}: no '{wants}' in: {err}");
        assert!(!out.exists(), "{bad:?}: a refused sweep wrote output");
    }
    let run = grainbox(&[
        "run",
        "--spec",
        arg(&spec),
        "--member",
        "3",
        "--out",
        arg(&out),
    ]);
    assert_eq!(run.status.code(), Some(2), "{}", stderr(&run));
}

/// Chunks 1/2 and 2/2 into two directories, merged, give one machine's sweep.csv (but
/// for the wall times), the same fields.json per member, and `grainbox run --spec
/// --member` repeats a member exactly.
#[test]
fn chunked_runs_merge_to_one_machines_sweep() {
    let dir = out_dir("spec-chunks");
    let spec = write_spec(&dir, "tiny.toml", TINY);
    let one = dir.join("one");
    let (a, b, merged) = (dir.join("a"), dir.join("b"), dir.join("merged"));
    let err = with_plain_progress(&[
        "sweep",
        "--spec",
        arg(&spec),
        "--jobs",
        "2",
        "--out",
        arg(&one),
    ]);
    // Not a terminal: plain progress lines.
    assert!(
        err.contains("grainbox sweep: ")
            && err.contains("simulated s, ")
            && err.contains("members"),
        "no progress lines in: {err}"
    );
    grainbox_ok(&[
        "sweep",
        "--spec",
        arg(&spec),
        "--chunk",
        "1/2",
        "--out",
        arg(&a),
    ]);
    grainbox_ok(&[
        "sweep",
        "--spec",
        arg(&spec),
        "--chunk",
        "2/2",
        "--out",
        arg(&b),
    ]);
    assert!(a.join(LABELS[0]).is_dir() && a.join(LABELS[2]).is_dir());
    assert!(!a.join(LABELS[1]).exists() && b.join(LABELS[1]).is_dir());
    assert!(!a.join("sweep.csv").exists(), "a part writes no sweep.csv");
    let m = grainbox_ok(&["merge", arg(&a), arg(&b), "--out", arg(&merged)]);
    assert!(!stderr(&m).contains("missing"), "{}", stderr(&m));
    let csv_one = read(one.join("sweep.csv"));
    let csv_merged = read(merged.join("sweep.csv"));
    assert_eq!(csv_one.lines().count(), 4, "{csv_one}");
    assert_eq!(without_wall_time(&csv_one), without_wall_time(&csv_merged));
    assert!(merged.join("width_vs_v0sq.png").is_file());
    for (k, label) in LABELS.iter().enumerate() {
        let part = if k == 1 { &b } else { &a };
        assert_eq!(
            read(one.join(label).join("fields.json")),
            read(part.join(label).join("fields.json")),
            "{label}"
        );
        for file in ["member.json", "summary.json", "done", "velocity.png"] {
            assert!(part.join(label).join(file).is_file(), "{label}/{file}");
        }
    }
    let info: serde_json::Value =
        serde_json::from_str(&read(a.join(LABELS[2]).join("member.json"))).expect("json");
    assert_eq!(info["seed"], 7);
    assert_eq!(info["index"], 2);
    assert_eq!(info["varies"]["alpha_w"], "1");
    assert_eq!(info["params"]["n"], "100");
    assert_eq!(info["version"], env!("CARGO_PKG_VERSION"));
    assert!(info["commit"].as_str().is_some_and(|c| !c.is_empty()));
    // One member again with `grainbox run`: the same fields, and plain progress lines.
    let single = dir.join("single");
    let err = with_plain_progress(&[
        "run",
        "--spec",
        arg(&spec),
        "--member",
        LABELS[1],
        "--out",
        arg(&single),
    ]);
    assert!(
        err.lines()
            .any(|l| l.starts_with("grainbox run: ") && l.contains("/0.7 simulated s")),
        "no progress lines in: {err}"
    );
    assert_eq!(
        read(single.join("fields.json")),
        read(one.join(LABELS[1]).join("fields.json"))
    );
    // Only a part: merge names what is missing, and --require-all fails.
    let part = grainbox_ok(&["merge", arg(&a), "--out", arg(&dir.join("part"))]);
    assert!(
        stderr(&part).contains("missing members: 1"),
        "{}",
        stderr(&part)
    );
    let strict = grainbox(&[
        "merge",
        arg(&a),
        "--out",
        arg(&dir.join("part")),
        "--require-all",
    ]);
    assert_eq!(strict.status.code(), Some(1), "{}", stderr(&strict));
}

/// A member killed while it ran leaves a temporary directory (or, written by hand, a
/// directory without `done`): a rerun redoes it, and skips the finished ones.
#[test]
fn a_killed_member_is_redone_on_rerun() {
    let dir = out_dir("spec-killed");
    let spec = write_spec(&dir, "tiny.toml", TINY);
    let out = dir.join("out");
    let sweep = || grainbox_ok(&["sweep", "--spec", arg(&spec), "--out", arg(&out)]);
    sweep();
    let fields = |k: usize| read(out.join(LABELS[k]).join("fields.json"));
    let before: Vec<String> = (0..3).map(fields).collect();
    let csv = read(out.join("sweep.csv"));
    // Member 0: finished but for its marker. Member 1: killed before its rename (only
    // the temporary directory is left). Member 2: finished (a file of ours marks it).
    std::fs::remove_file(out.join(LABELS[0]).join("done")).expect("removes done");
    let tmp = out.join(format!(".{}.tmp-4242", LABELS[1]));
    std::fs::rename(out.join(LABELS[1]), &tmp).expect("renames");
    std::fs::remove_file(tmp.join("done")).expect("removes done");
    std::fs::write(out.join(LABELS[2]).join("kept"), "").expect("marks member 2");
    let plan = grainbox_ok(&["sweep", "--spec", arg(&spec), "--plan", "--out", arg(&out)]);
    let text = String::from_utf8_lossy(&plan.stdout);
    assert!(
        text.lines().nth(2).is_some_and(|l| l.ends_with("broken")),
        "{text}"
    );
    assert!(
        text.lines().nth(3).is_some_and(|l| l.ends_with('-')),
        "{text}"
    );
    assert!(
        text.lines().nth(4).is_some_and(|l| l.ends_with("done")),
        "{text}"
    );
    let rerun = sweep();
    let err = stderr(&rerun);
    assert!(err.contains("1 of 3 members already done"), "{err}");
    assert!(err.contains(&format!("{} done", LABELS[0])), "{err}");
    assert!(err.contains(&format!("{} done", LABELS[1])), "{err}");
    assert!(!err.contains(&format!("{} done", LABELS[2])), "{err}");
    assert!(!tmp.exists(), "the stale temporary directory is left");
    assert!(
        out.join(LABELS[2]).join("kept").exists(),
        "member 2 was redone"
    );
    for k in 0..3 {
        assert!(out.join(LABELS[k]).join("done").is_file());
        assert_eq!(fields(k), before[k], "{}", LABELS[k]);
    }
    assert_eq!(
        without_wall_time(&read(out.join("sweep.csv"))),
        without_wall_time(&csv)
    );
}

#[test]
fn merge_refuses_other_specs_and_builds() {
    let dir = out_dir("spec-merge-refused");
    let spec = write_spec(&dir, "tiny.toml", TINY);
    let longer = write_spec(
        &dir,
        "longer.toml",
        &TINY.replace("time = 0.5", "time = 0.6"),
    );
    let (a, b) = (dir.join("a"), dir.join("b"));
    grainbox_ok(&[
        "sweep",
        "--spec",
        arg(&spec),
        "--member",
        "0",
        "--out",
        arg(&a),
    ]);
    grainbox_ok(&[
        "sweep",
        "--spec",
        arg(&longer),
        "--member",
        "1",
        "--out",
        arg(&b),
    ]);
    let m = grainbox(&["merge", arg(&a), arg(&b), "--out", arg(&dir.join("m"))]);
    let err = stderr(&m);
    assert_eq!(m.status.code(), Some(2), "{err}");
    assert!(err.contains("different specs"), "{err}");
    assert!(!dir.join("m").exists(), "a refused merge wrote output");
    // The same spec from another build.
    let c = dir.join("c");
    grainbox_ok(&[
        "sweep",
        "--spec",
        arg(&spec),
        "--member",
        "1",
        "--out",
        arg(&c),
    ]);
    let info = c.join(LABELS[1]).join("member.json");
    let text = read(info.clone()).replace(
        &format!("\"version\": \"{}\"", env!("CARGO_PKG_VERSION")),
        "\"version\": \"0.0.1\"",
    );
    std::fs::write(&info, text).expect("rewrites member.json");
    let m = grainbox(&["merge", arg(&a), arg(&c), "--out", arg(&dir.join("m"))]);
    let err = stderr(&m);
    assert_eq!(m.status.code(), Some(2), "{err}");
    assert!(
        err.contains("different grainbox builds") && err.contains("0.0.1"),
        "{err}"
    );
    // A directory of the other spec under a member's name: refused before running.
    let mixed = grainbox(&[
        "sweep",
        "--spec",
        arg(&longer),
        "--member",
        "0",
        "--out",
        arg(&a),
    ]);
    assert_eq!(mixed.status.code(), Some(2), "{}", stderr(&mixed));
    assert!(
        stderr(&mixed).contains("of spec tiny with other settings"),
        "{}",
        stderr(&mixed)
    );
    let nothing = dir.join("nothing");
    std::fs::create_dir_all(&nothing).expect("an empty directory");
    let empty = grainbox(&["merge", arg(&nothing), "--out", arg(&dir.join("m"))]);
    assert_eq!(empty.status.code(), Some(2), "{}", stderr(&empty));
}

/// A sweep killed (SIGKILL) in the middle of its second member leaves the first one whole
/// (with its `done`) and nothing of the second; a rerun skips the first, runs the second,
/// and ends with the fields and sweep.csv of a run never killed.
#[test]
fn a_sweep_killed_mid_run_is_finished_by_a_rerun() {
    use std::io::BufRead as _;
    let dir = out_dir("spec-sigkill");
    let spec = write_spec(
        &dir,
        "two.toml",
        "name = \"two\"\nwarmup = 0.5\ntime = 40\n[set]\nn = 1000\n[grid]\nalpha_w = [0.5, 1.0]\n",
    );
    let labels = ["alpha_w=0.5", "alpha_w=1"];
    let (clean, out) = (dir.join("clean"), dir.join("out"));
    grainbox_ok(&["sweep", "--spec", arg(&spec), "--out", arg(&clean)]);
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_grainbox"))
        .args([
            "sweep",
            "--spec",
            arg(&spec),
            "--jobs",
            "1",
            "--out",
            arg(&out),
        ])
        .env("GRAINBOX_PROGRESS_S", "0")
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("grainbox starts");
    // Killed when one member is done and the other 1.5 simulated s into its 40.5 (about a
    // second of wall time each; a progress line every simulated second).
    let pipe = child.stderr.take().expect("its stderr");
    let mut lines = std::io::BufReader::new(pipe).lines();
    let done = |l: &str| -> Option<f64> {
        let (_, rest) = l.split_once("%, ")?;
        rest.split_once("/81.0 simulated s, 1/2 members")?
            .0
            .parse()
            .ok()
    };
    let line = lines
        .by_ref()
        .map_while(Result::ok)
        .find(|l| done(l).is_some_and(|d| d >= 42.0))
        .expect("a progress line 1.5 simulated s into the second member");
    child.kill().expect("kills grainbox");
    let status = child.wait().expect("grainbox ends");
    assert!(
        !status.success(),
        "grainbox finished before the kill ({line})"
    );
    assert!(
        !out.join("sweep.csv").exists(),
        "a killed sweep wrote sweep.csv"
    );
    let whole: Vec<&str> = labels
        .iter()
        .copied()
        .filter(|l| out.join(l).exists())
        .collect();
    for l in &whole {
        assert!(
            out.join(l).join("done").is_file(),
            "{l} is there without done"
        );
    }
    assert_eq!(whole.len(), 1, "not one member done at the kill ({line})");
    let rerun = grainbox_ok(&["sweep", "--spec", arg(&spec), "--out", arg(&out)]);
    let err = stderr(&rerun);
    assert!(err.contains("1 of 2 members already done"), "{err}");
    for l in labels {
        let redone = err.contains(&format!("{l} done"));
        assert_eq!(redone, l != whole[0], "{l}: {err}");
    }
    for l in labels {
        assert_eq!(
            read(out.join(l).join("fields.json")),
            read(clean.join(l).join("fields.json")),
            "{l}"
        );
    }
    assert_eq!(
        without_wall_time(&read(out.join("sweep.csv"))),
        without_wall_time(&read(clean.join("sweep.csv")))
    );
}
