//! A figure's plan as a sweep spec ([`spec`]), so the figure's members run through the
//! sweep runner (`run_spec`): each member gets its own directory written atomically
//! (member.json, the done marker), a rerun skips the members already done and redoes
//! broken ones, `--plan`/`--member`/`--chunk` work as for a sweep, and `grainbox merge`
//! reads the members as any sweep's.

use super::members::Plan;
use crate::cli::sweep::Spec;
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
