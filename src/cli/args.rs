//! What the subcommands share: the value parsers of their flags (clap refuses a bad value
//! with exit code 2 and a message that names the flag), the field flags of `run` and
//! `sweep`, and the resolution of a scene, its `--set`s and a sweep member.

use clap::Args;

use super::CliError;
pub use grainbox_core::Setting;
use grainbox_core::params::PARAM_KEYS;
use grainbox_core::{Scene, SimParams};
use grainbox_measure::fields::{DEFAULT_CELL, DEFAULT_DT, FieldConfig};

/// A finite number > 0.
pub fn positive(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err("must be a number > 0".to_owned()),
    }
}

/// A finite number ≥ 0.
pub fn non_negative(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err("must be a number ≥ 0".to_owned()),
    }
}

/// A whole number ≥ 1.
pub fn at_least_one(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(v) if v >= 1 => Ok(v),
        _ => Err("must be a whole number ≥ 1".to_owned()),
    }
}

/// A built-in scene by name (see `grainbox scenes`).
pub fn scene(name: &str) -> Result<Scene, String> {
    grainbox_core::scenes::find(name.trim()).ok_or_else(|| {
        format!(
            "unknown scene; known scenes: {}",
            grainbox_core::scenes::names()
        )
    })
}

/// A built-in scene with sweep members (e.g. `v0-scan`).
pub fn sweep_scene(name: &str) -> Result<Scene, String> {
    let s = scene(name)?;
    if s.members.is_empty() {
        return Err(format!(
            "not a sweep (no members); sweep scenes: {}",
            sweep_scenes()
        ));
    }
    Ok(s)
}

/// Names of the scenes with sweep members, comma-separated.
pub fn sweep_scenes() -> String {
    grainbox_core::scenes::all()
        .iter()
        .filter(|s| !s.members.is_empty())
        .map(|s| s.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// Parses one `--set KEY=VALUE` through the parameter table (the command line is an
/// edge: text becomes a typed [`Setting`] here, once). An unknown key, or a value the key
/// cannot take, is refused by clap with exit code 2 and a message that lists the known
/// keys or the values the key takes. Whether the whole set of parameters is possible is
/// checked once all are applied ([`apply`]).
pub fn setting(text: &str) -> Result<Setting, String> {
    let Some((key, value)) = text.split_once('=') else {
        return Err(format!(
            "expected KEY=VALUE (e.g. --set alpha_w=0.5); known keys: {}",
            PARAM_KEYS.join(", ")
        ));
    };
    let key = key.trim();
    if key == "grid" {
        // `--set grid=W` was the field cell size before it became a flag.
        return Err(format!(
            "the field cell size is a flag now: use --grid {}",
            value.trim()
        ));
    }
    Setting::parse(key, value).map_err(|e| e.to_string())
}

/// Applies `sets` to `params`, in order, and validates the result.
pub fn apply(mut params: SimParams, sets: &[Setting]) -> Result<SimParams, CliError> {
    for s in sets {
        params
            .apply(*s)
            .map_err(|e| CliError::BadInput(format!("--set {s}: {e}")))?;
    }
    params
        .validate()
        .map_err(|e| CliError::BadInput(e.to_string()))?;
    Ok(params)
}

/// Member `which` (a label, or a 0-based index) of `scene`: (index, label, params).
pub fn member(scene: &Scene, which: &str) -> Result<(usize, String, SimParams), CliError> {
    if scene.members.is_empty() {
        return Err(CliError::BadInput(format!(
            "--member {which}: scene {} has no members (sweep scenes: {})",
            scene.name,
            sweep_scenes()
        )));
    }
    let which = which.trim();
    let found = match which.parse::<usize>() {
        Ok(k) => scene.members.get(k).map(|m| (k, m)),
        Err(_) => scene.members.iter().enumerate().find(|(_, m)| m.0 == which),
    };
    let (k, (label, p)) = found.ok_or_else(|| {
        let labels: Vec<&str> = scene.members.iter().map(|m| m.0.as_str()).collect();
        CliError::BadInput(format!(
            "--member {which}: no such member of {}; use 0..{} or one of {}",
            scene.name,
            scene.members.len() - 1,
            labels.join(", ")
        ))
    })?;
    Ok((k, label.clone(), *p))
}

/// The field flags of `run` and `sweep`.
#[derive(Args, Clone, Copy, Debug)]
pub struct FieldFlags {
    /// Size of the field cells, mm.
    #[arg(long, value_name = "MM", default_value_t = DEFAULT_CELL, value_parser = positive)]
    pub grid: f64,
    /// Interval of the field snapshots, simulated s.
    #[arg(long, value_name = "S", default_value_t = DEFAULT_DT, value_parser = positive)]
    pub fields_dt: f64,
}

impl FieldFlags {
    /// The field sampler's configuration for these flags.
    pub fn config(&self) -> FieldConfig {
        FieldConfig {
            cell: self.grid,
            dt: self.fields_dt,
            ..FieldConfig::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parsers_refuse_what_the_flags_cannot_take() {
        assert_eq!(positive("2.5"), Ok(2.5));
        for bad in ["0", "-1", "abc", "inf", "NaN"] {
            assert!(positive(bad).is_err(), "{bad}");
        }
        assert_eq!(non_negative("0"), Ok(0.0));
        assert!(non_negative("-0.1").is_err());
        assert_eq!(at_least_one("3"), Ok(3));
        assert!(at_least_one("0").is_err());
        assert!(scene("experiment").is_ok());
        assert!(scene("nowhere").is_err_and(|e| e.contains("experiment")));
        assert!(sweep_scene("experiment").is_err_and(|e| e.contains("v0-scan")));
        assert_eq!(
            setting("alpha_w=0.5"),
            Ok(Setting::new(grainbox_core::ParamKey::AlphaW, 0.5))
        );
        assert!(setting("alpha_w").is_err());
        assert!(setting("warp=1").is_err_and(|e| e.contains("alpha_w, alpha_b")));
        assert!(setting("alpha_w=abc").is_err_and(|e| e.contains("not a number")));
        assert!(setting("base=wood").is_err_and(|e| e.contains("thermal, piston, elastic")));
        assert!(setting("grid=20").is_err_and(|e| e.contains("--grid 20")));
    }

    #[test]
    fn members_by_label_or_index() {
        let scan = scene("v0-scan").expect("a scene");
        let (k, label, _) = member(&scan, "g=350_v0sq=100000").expect("a member");
        assert_eq!((k, label.as_str()), (7, "g=350_v0sq=100000"));
        assert_eq!(member(&scan, "7").expect("a member").1, label);
        assert!(member(&scan, "99").is_err());
        assert!(member(&scene("experiment").expect("a scene"), "0").is_err());
    }
}
