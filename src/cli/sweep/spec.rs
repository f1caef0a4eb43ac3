//! A sweep spec ([`Spec`]): parameter sets, seeds per set, warm-up, averaging time and the
//! fields' sampling; and its members ([`Member`]). Built in code ([`Spec::from_sets`]: the
//! built-in sweeps) or read from a TOML file ([`super::spec_file`]), which builds it the
//! same way. [`Spec::check`] refuses what cannot run, before anything runs.

use grainbox_core::{ParamKey, SimParams};
use grainbox_measure::fields::FieldConfig;

use crate::cli::CliError;

/// Most members a spec may have (a typo in a grid should not plan a billion runs).
pub const MAX_MEMBERS: usize = 1_000_000;

/// A sweep: every parameter set, run `seeds_per_set` times with its own seed each.
#[derive(Clone, Debug, PartialEq)]
pub struct Spec {
    /// Its name (in every member.json and the plan), e.g. `v0-scan`.
    pub name: String,
    /// The parameter sets, each with its label (a directory name: letters, digits and
    /// `._=+-`), in member order.
    pub sets: Vec<(String, SimParams)>,
    /// Members per parameter set, each with its own seed (≥ 1).
    pub seeds_per_set: usize,
    /// Member k runs with seed `base_seed + k` (wrapping).
    pub base_seed: u64,
    /// Simulated warm-up of each member before averaging, s (≥ 0).
    pub warmup: f64,
    /// Simulated averaging time of each member, s (> 0).
    pub time: f64,
    /// The fields' cells (mm) and sampling interval (simulated s).
    pub fields: FieldConfig,
}

/// One run of a spec.
#[derive(Clone, Debug, PartialEq)]
pub struct Member {
    /// Its index, 0-based: set × seeds_per_set + replica.
    pub index: usize,
    /// Its label and directory name: the set's label, plus `_s1`, `_s2`, … (the replica,
    /// counted from 1) when a set has several seeds.
    pub label: String,
    /// Index of its parameter set in [`Spec::sets`].
    pub set: usize,
    /// Which of its set's seeds it is, 0-based.
    pub replica: usize,
    /// Its seed: [`Spec::base_seed`] + index.
    pub seed: u64,
    /// Its parameters.
    pub params: SimParams,
}

impl Spec {
    /// A spec from its parts (not yet checked: [`Spec::check`]).
    pub fn from_sets(
        name: &str,
        sets: Vec<(String, SimParams)>,
        seeds_per_set: usize,
        base_seed: u64,
        warmup: f64,
        time: f64,
        fields: FieldConfig,
    ) -> Spec {
        Spec {
            name: name.to_owned(),
            sets,
            seeds_per_set,
            base_seed,
            warmup,
            time,
            fields,
        }
    }

    /// Number of members.
    pub fn len(&self) -> usize {
        self.sets.len().saturating_mul(self.seeds_per_set)
    }

    /// Whether it has no member.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Every member, in index order.
    pub fn members(&self) -> Vec<Member> {
        let mut out = Vec::with_capacity(self.len());
        for (set, (label, params)) in self.sets.iter().enumerate() {
            for replica in 0..self.seeds_per_set {
                let index = out.len();
                let label = if self.seeds_per_set == 1 {
                    label.clone()
                } else {
                    format!("{label}_s{}", replica + 1)
                };
                out.push(Member {
                    index,
                    label,
                    set,
                    replica,
                    seed: self.base_seed.wrapping_add(index as u64),
                    params: *params,
                });
            }
        }
        out
    }

    /// Member `which`: its 0-based index or its label. Refused (naming the range and, for
    /// a short spec, the labels) when there is none.
    pub fn member(&self, which: &str) -> Result<Member, CliError> {
        let members = self.members();
        let which = which.trim();
        let found = match which.parse::<usize>() {
            Ok(k) => members.get(k),
            Err(_) => members.iter().find(|m| m.label == which),
        };
        found.cloned().ok_or_else(|| {
            let labels = if members.len() <= 30 {
                let l: Vec<&str> = members.iter().map(|m| m.label.as_str()).collect();
                format!(" or one of {}", l.join(", "))
            } else {
                " or a label of `grainbox sweep --plan`".to_owned()
            };
            CliError::BadInput(format!(
                "--member {which}: spec {} has no such member; use 0..{}{labels}",
                self.name,
                self.len().saturating_sub(1)
            ))
        })
    }

    /// The keys whose value differs between the parameter sets, in table order.
    pub fn varying(&self) -> Vec<ParamKey> {
        ParamKey::ALL
            .into_iter()
            .filter(|&k| {
                let first = self.sets.first().map(|(_, p)| p.value(k));
                self.sets.iter().any(|(_, p)| Some(p.value(k)) != first)
            })
            .collect()
    }

    /// Refuses a spec that cannot run, naming what is wrong: no member, too many, bad
    /// times or field flags, a label that is not a directory name or used twice, or a
    /// parameter set that is not possible (the key and its range, from the table).
    pub fn check(&self) -> Result<(), CliError> {
        let bad = |msg: String| Err(CliError::BadInput(format!("spec {}: {msg}", self.name)));
        if !label_ok(&self.name) {
            return bad(format!(
                "name '{}' must be letters, digits and ._=+- (not starting with '.')",
                self.name
            ));
        }
        if self.seeds_per_set == 0 {
            return bad("seeds must be at least 1".into());
        }
        if self.sets.is_empty() {
            return bad("no parameter set".into());
        }
        if self.len() > MAX_MEMBERS {
            return bad(format!(
                "{} members; at most {MAX_MEMBERS}",
                self.sets.len() as u128 * self.seeds_per_set as u128
            ));
        }
        if !(self.warmup.is_finite() && self.warmup >= 0.0) {
            return bad(format!("warmup {} must be a number ≥ 0 (s)", self.warmup));
        }
        if !(self.time.is_finite() && self.time > 0.0) {
            return bad(format!("time {} must be a number > 0 (s)", self.time));
        }
        for (what, v) in [
            ("fields.cell", self.fields.cell),
            ("fields.dt", self.fields.dt),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(format!("{what} {v} must be a number > 0"));
            }
        }
        let mut seen = std::collections::HashSet::new();
        for (k, (label, params)) in self.sets.iter().enumerate() {
            if !label_ok(label) {
                return bad(format!(
                    "set {k}: label '{label}' must be letters, digits and ._=+- (not \
                     starting with '.'): it names the member's directory"
                ));
            }
            if !seen.insert(label.as_str()) {
                return bad(format!("set {k}: label '{label}' is used twice"));
            }
            params.validate().map_err(|e| {
                CliError::BadInput(format!("spec {}: set {k} ({label}): {e}", self.name))
            })?;
        }
        Ok(())
    }

    /// A hash of everything that decides the members' results (name, sets, seeds, times,
    /// fields): 16 hex digits (FNV-1a, 64 bits). Two specs with the same hash give the
    /// same members; merge refuses to mix hashes.
    pub fn hash(&self) -> String {
        let mut text = format!(
            "grainbox sweep spec 1\nname={}\nseeds_per_set={}\nbase_seed={}\nwarmup={:?}\n\
             time={:?}\nfields={:?}\n",
            self.name, self.seeds_per_set, self.base_seed, self.warmup, self.time, self.fields
        );
        for (label, p) in &self.sets {
            text.push_str(&format!("set {label}:"));
            for k in ParamKey::ALL {
                text.push_str(&format!(" {}={}", k.name(), p.value(k)));
            }
            text.push('\n');
        }
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in text.bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        format!("{h:016x}")
    }
}

/// Whether `label` can name a directory: non-empty ASCII letters, digits and `._=+-`, not
/// starting with `.` (hidden names are the temporary directories).
pub fn label_ok(label: &str) -> bool {
    !label.is_empty()
        && !label.starts_with('.')
        && label
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "._=+-".contains(c))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(seeds: usize) -> Spec {
        let p = SimParams::default();
        let q = SimParams { alpha_w: 1.0, ..p };
        Spec::from_sets(
            "t",
            vec![("a".into(), p), ("b".into(), q)],
            seeds,
            10,
            1.0,
            2.0,
            FieldConfig::default(),
        )
    }

    #[test]
    fn members_are_sets_times_seeds_with_seed_base_plus_index() {
        let s = spec(3);
        let m = s.members();
        assert_eq!(m.len(), 6);
        assert_eq!(m[4].label, "b_s2");
        assert_eq!((m[4].set, m[4].replica, m[4].seed), (1, 1, 14));
        assert_eq!(spec(1).members()[1].label, "b");
        assert_eq!(s.varying(), vec![ParamKey::AlphaW]);
        assert_eq!(s.member("b_s2").expect("a member").index, 4);
        assert!(
            s.member("6")
                .is_err_and(|e| format!("{e:?}").contains("0..5"))
        );
    }

    #[test]
    fn the_hash_follows_what_decides_the_results() {
        let s = spec(1);
        assert_eq!(s.hash(), spec(1).hash());
        let mut longer = spec(1);
        longer.time = 3.0;
        assert_ne!(s.hash(), longer.hash());
        let mut other = spec(1);
        other.sets[1].1.alpha = 0.8;
        assert_ne!(s.hash(), other.hash());
    }

    #[test]
    fn check_refuses_what_cannot_run() {
        assert!(spec(1).check().is_ok());
        let mut s = spec(1);
        s.sets[1].1.alpha_w = 7.0;
        assert!(
            s.check()
                .is_err_and(|e| format!("{e:?}").contains("alpha_w"))
        );
        let mut s = spec(1);
        s.sets[1].0 = "a".into();
        assert!(
            s.check()
                .is_err_and(|e| format!("{e:?}").contains("used twice"))
        );
        let mut s = spec(1);
        s.sets[1].0 = "../x".into();
        assert!(s.check().is_err());
        assert!(spec(0).check().is_err());
    }
}
