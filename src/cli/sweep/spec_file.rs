//! Sweep spec files (TOML), read into a [`Spec`]: every parameter goes through the
//! parameter table (`SPECS`: an unknown key or a value the key cannot take is refused with
//! the known keys or the values it takes), and the whole spec through [`Spec::check`]
//! (each set's values within their ranges), before anything runs. docs/cli.md lists
//! every key; `assets/sweeps/` has examples.
//!
//! The members are: every entry of `[[sets]]` (or one empty set) × every combination of
//! `[grid]` (the first key outermost) × `seeds`, each starting from `scene` with `[set]`
//! applied first.

use std::path::Path;

use grainbox_core::{ParamKey, Setting, SimParams};
use grainbox_measure::fields::FieldConfig;
use serde::Deserialize;

use super::spec::Spec;
use crate::cli::CliError;
use crate::cli::args;

/// The file's top level (unknown keys refused by serde, with the known ones listed).
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct SpecFile {
    name: String,
    #[serde(default = "default_scene")]
    scene: String,
    #[serde(default)]
    warmup: Option<toml::Value>,
    #[serde(default)]
    time: Option<toml::Value>,
    #[serde(default = "one")]
    seeds: usize,
    #[serde(default = "one_u64")]
    seed: u64,
    #[serde(default)]
    fields: FieldsTable,
    #[serde(default)]
    set: toml::Table,
    #[serde(default)]
    grid: toml::Table,
    #[serde(default)]
    sets: Vec<toml::Table>,
}

/// `[fields]`.
#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
struct FieldsTable {
    cell: Option<toml::Value>,
    dt: Option<toml::Value>,
}

fn default_scene() -> String {
    "experiment".to_owned()
}
fn one() -> usize {
    1
}
fn one_u64() -> u64 {
    1
}

/// Default simulated warm-up of a spec's members, s.
pub const DEFAULT_WARMUP: f64 = 50.0;
/// Default simulated averaging time of a spec's members, s.
pub const DEFAULT_TIME: f64 = 200.0;

/// Reads and checks the spec file at `path`.
pub fn read(path: &Path) -> Result<Spec, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::BadInput(format!("--spec {}: cannot read: {e}", path.display())))?;
    parse(&text).map_err(|e| match e {
        CliError::BadInput(m) => CliError::BadInput(format!("--spec {}: {m}", path.display())),
        other => other,
    })
}

/// Parses and checks a spec from TOML text.
pub fn parse(text: &str) -> Result<Spec, CliError> {
    let bad = |m: String| CliError::BadInput(m);
    let file: SpecFile = toml::from_str(text).map_err(|e| bad(e.to_string().trim().to_owned()))?;
    let base =
        args::scene(&file.scene).map_err(|e| bad(format!("scene = '{}': {e}", file.scene)))?;
    let number = |what: &str, v: &Option<toml::Value>, default: f64| -> Result<f64, CliError> {
        match v {
            None => Ok(default),
            Some(toml::Value::Integer(i)) => Ok(*i as f64),
            Some(toml::Value::Float(f)) => Ok(*f),
            Some(other) => Err(bad(format!("{what} = {other}: must be a number"))),
        }
    };
    let fields = FieldConfig {
        cell: number(
            "fields.cell",
            &file.fields.cell,
            FieldConfig::default().cell,
        )?,
        dt: number("fields.dt", &file.fields.dt, FieldConfig::default().dt)?,
        ..FieldConfig::default()
    };
    let common = settings("set", &file.set)?;
    // Each entry of [[sets]]: its label (given or made of its values) and settings.
    let mut listed = Vec::new();
    for (k, table) in file.sets.iter().enumerate() {
        let mut table = table.clone();
        let label = match table.remove("label") {
            None => None,
            Some(toml::Value::String(s)) => Some(s),
            Some(other) => return Err(bad(format!("sets[{k}].label = {other}: must be a string"))),
        };
        let s = settings(&format!("sets[{k}]"), &table)?;
        let label = label.unwrap_or_else(|| label_of(&s));
        listed.push((label, s));
    }
    if listed.is_empty() {
        listed.push((String::new(), Vec::new()));
    }
    let mut axes: Vec<Vec<Setting>> = Vec::new();
    for (key, value) in &file.grid {
        let toml::Value::Array(values) = value else {
            return Err(bad(format!(
                "grid.{key} = {value}: must be a list of values, e.g. [0.7, 1.0] (one value \
                 for every member goes in [set])"
            )));
        };
        if values.is_empty() {
            return Err(bad(format!("grid.{key}: the list is empty")));
        }
        let axis = values
            .iter()
            .map(|v| setting(&format!("grid.{key}"), key, v))
            .collect::<Result<Vec<_>, _>>()?;
        axes.push(axis);
    }
    let combos = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.len()))
        .filter(|&n| {
            n.saturating_mul(listed.len()).saturating_mul(file.seeds) <= super::spec::MAX_MEMBERS
        })
        .ok_or_else(|| bad(format!("more than {} members", super::spec::MAX_MEMBERS)))?;
    let mut sets = Vec::with_capacity(listed.len() * combos);
    for (set_label, set_settings) in &listed {
        for c in 0..combos {
            // Combination c: the first axis outermost.
            let mut rest = c;
            let mut picks = vec![Setting::new(ParamKey::N, 0usize); axes.len()];
            for (a, axis) in axes.iter().enumerate().rev() {
                picks[a] = axis[rest % axis.len()];
                rest /= axis.len();
            }
            let mut params = base.params;
            for s in common.iter().chain(set_settings).chain(&picks) {
                apply(&mut params, *s)?;
            }
            let label = [set_label.clone(), label_of(&picks)]
                .into_iter()
                .filter(|l| !l.is_empty())
                .collect::<Vec<_>>()
                .join("_");
            let label = if label.is_empty() {
                file.name.clone()
            } else {
                label
            };
            sets.push((label, params));
        }
    }
    let spec = Spec::from_sets(
        &file.name,
        sets,
        file.seeds,
        file.seed,
        number("warmup", &file.warmup, DEFAULT_WARMUP)?,
        number("time", &file.time, DEFAULT_TIME)?,
        fields,
    );
    spec.check()?;
    Ok(spec)
}

/// Applies one setting (a value of the wrong kind for the key is refused, naming it).
fn apply(params: &mut SimParams, s: Setting) -> Result<(), CliError> {
    params
        .apply(s)
        .map_err(|e| CliError::BadInput(format!("{s}: {e}")))
}

/// The settings of a table, in its order, through the parameter table.
fn settings(what: &str, table: &toml::Table) -> Result<Vec<Setting>, CliError> {
    table
        .iter()
        .map(|(key, value)| setting(&format!("{what}.{key}"), key, value))
        .collect()
}

/// One value of a TOML table as a [`Setting`]: numbers, words (`auto`, `piston`, `on`)
/// and booleans (`on`/`off`) become text and are parsed by the key's row of the table.
fn setting(what: &str, key: &str, value: &toml::Value) -> Result<Setting, CliError> {
    let text = match value {
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => f.to_string(),
        toml::Value::String(s) => s.clone(),
        toml::Value::Boolean(true) => "on".to_owned(),
        toml::Value::Boolean(false) => "off".to_owned(),
        other => {
            return Err(CliError::BadInput(format!(
                "{what} = {other}: must be a number or a word"
            )));
        }
    };
    Setting::parse(key, &text).map_err(|e| CliError::BadInput(format!("{what}: {e}")))
}

/// `key=value_key=value` of some settings (empty for none).
fn label_of(settings: &[Setting]) -> String {
    settings
        .iter()
        .map(|s| s.to_string())
        .collect::<Vec<_>>()
        .join("_")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refused(text: &str) -> String {
        match parse(text) {
            Err(CliError::BadInput(m)) => m,
            other => panic!("not refused: {other:?}"),
        }
    }

    #[test]
    fn a_grid_of_sets_and_seeds() {
        let spec = parse(
            r#"
            name = "t"
            scene = "equilibrium"
            warmup = 1
            time = 2.5
            seeds = 2
            seed = 7
            [fields]
            cell = 20
            [set]
            n = 200
            [grid]
            alpha_w = [0.7, 1]
            g_eff = [350, 1000]
            [[sets]]
            label = "lo"
            alpha = 0.8
            [[sets]]
            base = "piston"
            "#,
        )
        .expect("a spec");
        assert_eq!(spec.len(), 2 * 4 * 2);
        let m = spec.members();
        assert_eq!(m[0].label, "lo_alpha_w=0.7_g_eff=350_s1");
        assert_eq!(m[3].label, "lo_alpha_w=0.7_g_eff=1000_s2");
        assert_eq!(m[8].label, "base=piston_alpha_w=0.7_g_eff=350_s1");
        assert_eq!(
            (m[3].seed, m[3].params.n, m[3].params.g_eff()),
            (10, 200, 1000.0)
        );
        assert_eq!((spec.warmup, spec.time, spec.fields.cell), (1.0, 2.5, 20.0));
        let eq = grainbox_core::scenes::find("equilibrium")
            .expect("a scene")
            .params;
        assert_eq!(m[0].params.ly, eq.ly);
    }

    #[test]
    fn refusals_name_the_key_and_what_it_takes() {
        let m = refused("name = \"t\"\nwamrup = 3\n");
        assert!(m.contains("wamrup") && m.contains("warmup"), "{m}");
        let m = refused("name = \"t\"\n[set]\nwarp = 1\n");
        assert!(m.contains("warp") && m.contains("known keys: n, lx"), "{m}");
        let m = refused("name = \"t\"\n[grid]\nalpha_w = [0.5, 7]\n");
        assert!(m.contains("alpha_w") && m.contains("[0, 1]"), "{m}");
        let m = refused("name = \"t\"\n[set]\nbase = \"wood\"\n");
        assert!(m.contains("thermal, piston, elastic"), "{m}");
        let m = refused("name = \"t\"\n[grid]\nalpha_w = 0.5\n");
        assert!(m.contains("must be a list"), "{m}");
        let m = refused("name = \"t\"\ntime = 0\n");
        assert!(m.contains("time"), "{m}");
        let m = refused("name = \"t\"\nscene = \"nowhere\"\n");
        assert!(m.contains("experiment"), "{m}");
    }
}
