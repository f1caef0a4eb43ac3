//! Runs a figure's members through the sweep runner ([`run_spec`]): the figure's plan as
//! a sweep spec of one parameter set per member, so each member gets its own directory
//! written atomically (member.json, the done marker), a rerun skips the members already
//! done and redoes broken ones, and `grainbox merge` reads the members as any sweep's.

use std::path::Path;

use super::members::Plan;
use crate::cli::CliError;
use crate::cli::sweep::{Selection, Spec, run_spec};
use grainbox_measure::fields::FieldConfig;

/// The sweep spec of `plan`, named `figure`: one parameter set per member (labelled as
/// the member, seed `base + index`), so its members are the plan's, with their labels
/// and seeds.
pub fn spec(figure: &str, plan: &Plan, config: FieldConfig) -> Spec {
    let base_seed = plan.members.first().map_or(1, |m| m.seed);
    Spec::from_sets(
        figure,
        plan.members
            .iter()
            .map(|m| (m.label.clone(), m.params))
            .collect(),
        1,
        base_seed,
        plan.warmup,
        plan.time,
        config,
    )
}

/// Runs every member of `plan` that is not done yet into `dir/LABEL`, on `jobs` threads
/// (default: one per core), with a progress report (members done, simulated time, ETA).
pub fn run(
    figure: &str,
    plan: &Plan,
    dir: &Path,
    config: FieldConfig,
    jobs: Option<usize>,
) -> Result<(), CliError> {
    let spec = spec(figure, plan, config);
    run_spec(
        &format!("grainbox figure {figure}"),
        &spec,
        dir,
        Selection::All,
        jobs,
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use grainbox_core::SimParams;

    #[test]
    fn the_spec_has_the_plans_members_labels_and_seeds() {
        let p = SimParams::default();
        let q = SimParams { lx: 180.0, ..p };
        let plan = Plan::new(
            &[("lx=360".into(), p), ("lx=180".into(), q)],
            2,
            7,
            1.0,
            2.0,
        );
        let members = spec("fig3", &plan, FieldConfig::default()).members();
        assert_eq!(members.len(), plan.members.len());
        for (s, m) in members.iter().zip(&plan.members) {
            assert_eq!((&s.label, s.seed, s.params), (&m.label, m.seed, m.params));
        }
    }
}
