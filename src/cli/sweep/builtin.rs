//! The built-in sweeps (`grainbox sweep --scene NAME`), as [`Spec`]s built from the scenes:
//! `v0-scan` (the members of that scene, Fig. 4) and `width-series` (the `width-*` scenes,
//! Fig. 3). They run through the same code as a spec file.

use grainbox_measure::fields::FieldConfig;

use super::spec::Spec;
use super::spec_file::{DEFAULT_TIME, DEFAULT_WARMUP};

/// The names of the built-in sweeps.
pub const NAMES: [&str; 2] = ["v0-scan", "width-series"];

/// The scenes of `width-series`, in member order.
const WIDTH_SCENES: [&str; 4] = ["width-180", "width-360", "width-720", "width-1440"];

/// The built-in sweep `name` with base seed 1, the default warm-up and time and default
/// fields; None if there is none of that name.
pub fn find(name: &str) -> Option<Spec> {
    let sets = match name.trim() {
        "width-series" => WIDTH_SCENES
            .iter()
            .map(|&s| grainbox_core::scenes::find(s).map(|scene| (s.to_owned(), scene.params)))
            .collect::<Option<Vec<_>>>()?,
        other => {
            let scene = grainbox_core::scenes::find(other)?;
            if scene.members.is_empty() {
                return None;
            }
            scene.members
        }
    };
    Some(Spec::from_sets(
        name.trim(),
        sets,
        1,
        1,
        DEFAULT_WARMUP,
        DEFAULT_TIME,
        FieldConfig::default(),
    ))
}

/// A built-in sweep by name, for clap (`--scene`): refused with the names of the sweeps.
pub fn parse(name: &str) -> Result<Spec, String> {
    find(name).ok_or_else(|| {
        let what = if grainbox_core::scenes::find(name.trim()).is_some() {
            "not a sweep (no members)"
        } else {
            "unknown sweep"
        };
        format!("{what}; sweep scenes: {}", NAMES.join(", "))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_sweep_is_a_valid_spec() {
        for name in NAMES {
            let spec = find(name).expect("a built-in sweep");
            spec.check().expect("valid");
            assert_eq!(spec.name, name);
        }
        let scan = find("v0-scan").expect("v0-scan");
        assert_eq!(scan.len(), 15);
        let m = scan.member("g=350_v0sq=100000").expect("a member");
        assert_eq!((m.index, m.seed), (7, 8));
        assert_eq!(
            find("width-series").expect("widths").members()[3].params.lx,
            1440.0
        );
        assert!(parse("experiment").is_err_and(|e| e.contains("not a sweep")));
        assert!(parse("nowhere").is_err_and(|e| e.contains("v0-scan, width-series")));
    }
}
