//! What the root package's integration tests share: running the `grainbox` binary and a
//! fresh output directory for it. Each test binary uses a part of it.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the `grainbox` binary with `args`, whatever its exit code.
pub fn grainbox(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_grainbox"))
        .args(args)
        .output()
        .expect("grainbox runs")
}

/// Runs the `grainbox` binary with `args` and requires it to succeed.
pub fn grainbox_ok(args: &[&str]) -> Output {
    let out = grainbox(args);
    assert!(
        out.status.success(),
        "grainbox {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// An empty directory `name` under the tests' temporary directory (`CARGO_TARGET_TMPDIR`),
/// removed first if a previous run left it.
pub fn out_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("creates the output directory");
    dir
}

/// `path` as UTF-8, for an argument.
pub fn arg(path: &std::path::Path) -> &str {
    path.to_str().expect("a UTF-8 path")
}
