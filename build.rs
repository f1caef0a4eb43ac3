//! Embeds the git commit the binary is built from, as the compile-time variable
//! `GRAINBOX_COMMIT` (read by `grainbox sweep` into each member's `member.json`):
//! `GRAINBOX_COMMIT` from the build's environment if set (a build outside a checkout),
//! else `git rev-parse HEAD`, else "unknown". Uncommitted changes are not marked.

use std::process::Command;

/// What `git ARGS` prints, trimmed; None without git, outside a checkout, or on failure.
fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    if !out.status.success() {
        return None;
    }
    let text = String::from_utf8(out.stdout).ok()?;
    let text = text.trim();
    (!text.is_empty()).then(|| text.to_owned())
}

fn main() {
    println!("cargo:rerun-if-env-changed=GRAINBOX_COMMIT");
    let commit = std::env::var("GRAINBOX_COMMIT")
        .ok()
        .filter(|c| !c.trim().is_empty())
        .or_else(|| git(&["rev-parse", "HEAD"]))
        .unwrap_or_else(|| "unknown".to_owned());
    println!("cargo:rustc-env=GRAINBOX_COMMIT={commit}");
    // A commit or checkout moves HEAD (a detached one) or appends to its log (on a branch).
    if let Some(dir) = git(&["rev-parse", "--absolute-git-dir"]) {
        println!("cargo:rerun-if-changed={dir}/HEAD");
        println!("cargo:rerun-if-changed={dir}/logs/HEAD");
    } else {
        println!("cargo:rerun-if-changed=build.rs");
    }
}
