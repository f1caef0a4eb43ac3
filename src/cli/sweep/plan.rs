//! Which members to run ([`Selection`]: all, one, or a chunk; the flags that say so,
//! [`PartFlags`], shared by `sweep` and `figure`) and `--plan`, the list of them.

use std::path::Path;

use clap::Args;

use super::member_dir::{self, State};
use super::spec::{Member, Spec};
use crate::cli::CliError;

/// A part of a spec's members.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Selection {
    /// Every member.
    All,
    /// Member k (0-based index).
    Member(usize),
    /// Chunk k of n (1-based k ≤ n): the members whose index i has i mod n = k − 1, so
    /// each chunk gets a share of every part of a grid.
    Chunk(usize, usize),
}

impl Selection {
    /// The members of `spec` this selects, in index order; a member past the end, or a
    /// chunk of more parts than the spec has members, is refused.
    pub fn pick(self, spec: &Spec) -> Result<Vec<Member>, CliError> {
        let members = spec.members();
        let n_members = members.len();
        match self {
            Selection::All => Ok(members),
            Selection::Member(k) => members.get(k).cloned().map(|m| vec![m]).ok_or_else(|| {
                CliError::BadInput(format!(
                    "--member {k}: spec {} has {n_members} members, 0..{}",
                    spec.name,
                    n_members.saturating_sub(1)
                ))
            }),
            Selection::Chunk(k, n) => {
                if k == 0 || k > n || n > n_members {
                    return Err(CliError::BadInput(format!(
                        "--chunk {k}/{n}: must be k/n with 1 ≤ k ≤ n ≤ {n_members} (the \
                         members of spec {})",
                        spec.name
                    )));
                }
                Ok(members
                    .into_iter()
                    .filter(|m| m.index % n == k - 1)
                    .collect())
            }
        }
    }
}

/// The flags of `sweep` and `figure` that list the members or pick a part of them.
#[derive(Args, Clone, Debug, Default)]
pub struct PartFlags {
    /// List the members (index, label, seed, the parameters that vary; with --out,
    /// whether each is done there) and run nothing.
    #[arg(long)]
    pub plan: bool,
    /// With --plan: print the plan as JSON (for workflow tools).
    #[arg(long, requires = "plan")]
    pub json: bool,
    /// Run only this member (its 0-based index or its label).
    #[arg(long, value_name = "INDEX_OR_LABEL", conflicts_with = "chunk")]
    pub member: Option<String>,
    /// Run only chunk k of n (1 ≤ k ≤ n): the members whose index i has i mod n = k − 1.
    #[arg(long, value_name = "K/N", value_parser = chunk)]
    pub chunk: Option<(usize, usize)>,
}

impl PartFlags {
    /// The members of `spec` these flags pick (a member or chunk that is not there is
    /// refused).
    pub fn selection(&self, spec: &Spec) -> Result<Selection, CliError> {
        let select = match (&self.member, self.chunk) {
            (Some(which), _) => Selection::Member(spec.member(which)?.index),
            (None, Some((k, n))) => Selection::Chunk(k, n),
            (None, None) => Selection::All,
        };
        select.pick(spec)?;
        Ok(select)
    }

    /// With `--plan`: prints the plan of the selected members of `spec` (a table, with
    /// each member's state in `out` if given, or with `--json` the JSON) and returns
    /// true; without it, prints nothing and returns false.
    pub fn show_plan(&self, spec: &Spec, out: Option<&Path>) -> Result<bool, CliError> {
        if !self.plan {
            return Ok(false);
        }
        let members = self.selection(spec)?.pick(spec)?;
        if self.json {
            println!("{}", json(spec, &members));
        } else {
            print(spec, &members, out);
        }
        Ok(true)
    }
}

/// Parses `--chunk k/n` (clap value parser; whether n fits the spec is checked by
/// [`Selection::pick`]).
pub fn chunk(text: &str) -> Result<(usize, usize), String> {
    let bad = || "must be k/n with whole numbers 1 ≤ k ≤ n, e.g. 2/4".to_owned();
    let (k, n) = text.trim().split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if k == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// Prints the plan: the spec's summary, then one line per selected member (index, label,
/// seed, the values of the keys that vary, and with `out` whether its directory there is
/// done).
pub fn print(spec: &Spec, members: &[Member], out: Option<&Path>) {
    let varying = spec.varying();
    println!(
        "spec {} (hash {}): {} members ({} parameter sets × {} seeds), warm-up {} s, \
         averaging {} s, fields {} mm every {} s; listed: {}",
        spec.name,
        spec.hash(),
        spec.len(),
        spec.sets.len(),
        spec.seeds_per_set,
        spec.warmup,
        spec.time,
        spec.fields.cell,
        spec.fields.dt,
        members.len()
    );
    let width = members
        .iter()
        .map(|m| m.label.len())
        .max()
        .unwrap_or(5)
        .max(5);
    let mut header = format!("{:>6}  {:<width$}  {:>6}", "index", "label", "seed");
    for k in &varying {
        header.push_str(&format!("  {:>10}", k.name()));
    }
    if out.is_some() {
        header.push_str("  state");
    }
    println!("{header}");
    let hash = spec.hash();
    for m in members {
        let mut line = format!("{:>6}  {:<width$}  {:>6}", m.index, m.label, m.seed);
        for &k in &varying {
            line.push_str(&format!("  {:>10}", m.params.value(k).to_string()));
        }
        if let Some(out) = out {
            let state = match member_dir::state(out, &m.label, &hash) {
                State::Done(_) => "done",
                State::Foreign(_) => "other spec",
                State::Broken => "broken",
                State::Absent => "-",
            };
            line.push_str(&format!("  {state}"));
        }
        println!("{line}");
    }
}

/// The plan as JSON (`--plan --json`, read by workflow/Snakefile): `spec`, `hash`,
/// `count` (the spec's members), and `members` (the selected ones): per member `index`, `label`, `seed`
/// and `varies` (the keys that vary, with their values as `--set` reads them).
pub fn json(spec: &Spec, members: &[Member]) -> serde_json::Value {
    let varying = spec.varying();
    serde_json::json!({
        "spec": spec.name,
        "hash": spec.hash(),
        "count": spec.len(),
        "members": members.iter().map(|m| serde_json::json!({
            "index": m.index,
            "label": m.label,
            "seed": m.seed,
            "varies": varying
                .iter()
                .map(|&k| (k.name().to_owned(), serde_json::json!(m.params.value(k).to_string())))
                .collect::<serde_json::Map<_, _>>(),
        })).collect::<Vec<_>>(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_split_the_members_and_refuse_what_does_not_fit() {
        let spec = super::super::builtin::find("v0-scan").expect("v0-scan");
        let mut seen = Vec::new();
        for k in 1..=4 {
            seen.extend(
                Selection::Chunk(k, 4)
                    .pick(&spec)
                    .expect("a chunk")
                    .into_iter()
                    .map(|m| m.index),
            );
        }
        seen.sort_unstable();
        assert_eq!(seen, (0..15).collect::<Vec<_>>());
        assert!(Selection::Chunk(1, 16).pick(&spec).is_err());
        assert!(Selection::Member(15).pick(&spec).is_err());
        assert_eq!(chunk("2/3"), Ok((2, 3)));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0"] {
            assert!(chunk(bad).is_err(), "{bad}");
        }
    }
}
