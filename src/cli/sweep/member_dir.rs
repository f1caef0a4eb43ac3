//! A member's directory, `OUT/LABEL/`: written whole under a temporary name
//! (`OUT/.LABEL.tmp-PID`), `done` last, then renamed, so a directory that has its name is
//! complete. It holds `member.json` ([`MemberInfo`]: what ran, on which build), the
//! member's `summary.json`, `fields.json` and maps, and the `done` marker.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use grainbox_core::{ParamKey, Setting, SimParams};
use serde::{Deserialize, Serialize};

use super::spec::{Member, Spec};
use crate::cli::CliError;

/// The marker written last: a member directory without it is broken and is redone.
pub const DONE: &str = "done";
/// The member's description.
pub const MEMBER_JSON: &str = "member.json";

/// The grainbox package version of this binary.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
/// The git commit this binary was built from (build.rs), or "unknown".
pub const COMMIT: &str = match option_env!("GRAINBOX_COMMIT") {
    Some(c) => c,
    None => "unknown",
};

/// `member.json`: which member of which spec ran, with what, on which build.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MemberInfo {
    /// The spec's name.
    pub spec: String,
    /// The spec's hash ([`Spec::hash`]).
    pub spec_hash: String,
    /// How many members the spec has.
    pub members: usize,
    /// This member's index, 0-based.
    pub index: usize,
    /// Its label (its directory's name).
    pub label: String,
    /// Its parameter set's index and label.
    pub set: usize,
    /// The label of its parameter set.
    pub set_label: String,
    /// Which of its set's seeds it is, 0-based.
    pub replica: usize,
    /// Its seed (the spec's base seed + index).
    pub seed: u64,
    /// Simulated warm-up, s.
    pub warmup: f64,
    /// Simulated averaging time, s.
    pub time: f64,
    /// Field cell size, mm.
    pub cell: f64,
    /// Field sampling interval, simulated s.
    pub fields_dt: f64,
    /// Every key's value as set (`auto` where derived), as `--set` reads it.
    pub params: BTreeMap<String, String>,
    /// The keys that vary across the spec, with this member's value.
    pub varies: BTreeMap<String, String>,
    /// Every key resolved, plus `v0` (mm/s) and `gamma`, as in summary.json.
    pub resolved: serde_json::Value,
    /// The grainbox package version that ran it.
    pub version: String,
    /// The git commit of that build ("unknown" without git).
    pub commit: String,
    /// The machine's host name ("unknown" if it cannot be read).
    pub host: String,
}

impl MemberInfo {
    /// The description of member `m` of `spec`, run by this build on this machine.
    pub fn new(spec: &Spec, m: &Member) -> Self {
        let text = |k: ParamKey| m.params.value(k).to_string();
        Self {
            spec: spec.name.clone(),
            spec_hash: spec.hash(),
            members: spec.len(),
            index: m.index,
            label: m.label.clone(),
            set: m.set,
            set_label: spec.sets[m.set].0.clone(),
            replica: m.replica,
            seed: m.seed,
            warmup: spec.warmup,
            time: spec.time,
            cell: spec.fields.cell,
            fields_dt: spec.fields.dt,
            params: ParamKey::ALL
                .into_iter()
                .map(|k| (k.name().to_owned(), text(k)))
                .collect(),
            varies: spec
                .varying()
                .into_iter()
                .map(|k| (k.name().to_owned(), text(k)))
                .collect(),
            resolved: m.params.resolved_json(),
            version: VERSION.to_owned(),
            commit: COMMIT.to_owned(),
            host: std::fs::read_to_string("/proc/sys/kernel/hostname")
                .map(|h| h.trim().to_owned())
                .unwrap_or_else(|_| "unknown".to_owned()),
        }
    }

    /// The member's parameters, read back through the parameter table (exactly those
    /// that ran: numbers are written as they round-trip).
    pub fn sim_params(&self) -> Result<SimParams, CliError> {
        let mut p = SimParams::default();
        for k in ParamKey::ALL {
            let Some(text) = self.params.get(k.name()) else {
                continue;
            };
            Setting::parse(k.name(), text)
                .and_then(|s| p.apply(s))
                .map_err(|e| CliError::BadInput(format!("member {}: {e}", self.label)))?;
        }
        Ok(p)
    }

    /// "version 0.1.0, commit abc…": what a merge requires to agree.
    pub fn build(&self) -> String {
        format!("version {}, commit {}", self.version, self.commit)
    }
}

/// What `OUT/LABEL` holds.
#[derive(Debug)]
pub enum State {
    /// A finished member of this spec.
    Done(Box<MemberInfo>),
    /// A finished member of another spec (its member.json).
    Foreign(Box<MemberInfo>),
    /// A directory that is not a finished member (no `done`, or no readable member.json).
    Broken,
    /// Nothing.
    Absent,
}

/// Reads `dir/member.json`.
pub fn read_info(dir: &Path) -> Result<MemberInfo, CliError> {
    let path = dir.join(MEMBER_JSON);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| CliError::Io(format!("cannot read {}: {e}", path.display())))?;
    serde_json::from_str(&text)
        .map_err(|e| CliError::BadInput(format!("{}: not a member.json: {e}", path.display())))
}

/// Whether `dir` is a finished member directory (it has `done`).
pub fn is_done(dir: &Path) -> bool {
    dir.join(DONE).is_file()
}

/// The state of member `label` in `out`, for a spec of hash `hash`.
pub fn state(out: &Path, label: &str, hash: &str) -> State {
    let dir = out.join(label);
    if !dir.exists() {
        return State::Absent;
    }
    if !is_done(&dir) {
        return State::Broken;
    }
    match read_info(&dir) {
        Ok(info) if info.spec_hash == hash && info.label == label => State::Done(Box::new(info)),
        Ok(info) => State::Foreign(Box::new(info)),
        Err(_) => State::Broken,
    }
}

/// Removes what a killed run of member `label` left in `out`: its temporary directories
/// and a final directory without `done`.
pub fn clear_leftovers(out: &Path, label: &str) -> Result<(), CliError> {
    let prefix = format!(".{label}.tmp-");
    if let Ok(entries) = std::fs::read_dir(out) {
        for e in entries.flatten() {
            if e.file_name().to_string_lossy().starts_with(&prefix) {
                remove(&e.path())?;
            }
        }
    }
    let dir = out.join(label);
    if dir.exists() && !is_done(&dir) {
        remove(&dir)?;
    }
    Ok(())
}

fn remove(path: &Path) -> Result<(), CliError> {
    std::fs::remove_dir_all(path)
        .map_err(|e| CliError::Io(format!("cannot remove {}: {e}", path.display())))
}

/// Writes member `info.label` into `out` atomically: `write` fills a temporary
/// directory, then member.json and `done` are added and the directory is renamed to
/// `out/LABEL`. Returns the final directory.
pub fn write_atomically(
    out: &Path,
    info: &MemberInfo,
    write: impl FnOnce(&Path) -> Result<(), CliError>,
) -> Result<PathBuf, CliError> {
    let tmp = out.join(format!(".{}.tmp-{}", info.label, std::process::id()));
    if tmp.exists() {
        remove(&tmp)?;
    }
    std::fs::create_dir_all(&tmp)
        .map_err(|e| CliError::Io(format!("cannot create {}: {e}", tmp.display())))?;
    write(&tmp)?;
    let text = serde_json::to_string_pretty(info).map_err(|e| CliError::Io(e.to_string()))?;
    std::fs::write(tmp.join(MEMBER_JSON), text + "\n")?;
    std::fs::write(tmp.join(DONE), "done\n")?;
    let dir = out.join(&info.label);
    if let Err(e) = std::fs::rename(&tmp, &dir) {
        // Another run finished the same member meanwhile: keep its directory.
        if is_done(&dir) {
            remove(&tmp)?;
        } else {
            return Err(CliError::Io(format!(
                "cannot rename {} to {}: {e}",
                tmp.display(),
                dir.display()
            )));
        }
    }
    Ok(dir)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn member_json_gives_back_the_parameters_that_ran() {
        for name in super::super::builtin::NAMES {
            let spec = super::super::builtin::find(name).expect("a sweep");
            for m in spec.members() {
                let info = MemberInfo::new(&spec, &m);
                let text = serde_json::to_string(&info).expect("json");
                let back: MemberInfo = serde_json::from_str(&text).expect("member.json");
                assert_eq!(back.sim_params().expect("params"), m.params, "{}", m.label);
            }
        }
    }
}
