//! What the subcommands share: the value parsers of their flags (clap refuses a bad value
//! with exit code 2 and a message that names the flag), the field flags of `run`, `sweep`
//! and `figure`, the member flags of `sweep` and `figure`, and the resolution of a scene
//! and its `--set`s.

use clap::Args;

use super::CliError;
pub use grainbox_core::Setting;
use grainbox_core::params::PARAM_KEYS;
use grainbox_core::{Scene, SimParams};
use grainbox_measure::fields::FieldConfig;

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

/// The field flags of `run`, `sweep` and `figure`.
#[derive(Args, Clone, Copy, Debug)]
pub struct FieldFlags {
    /// Size of the field cells, mm (default 10, or the sweep spec's).
    #[arg(long, value_name = "MM", value_parser = positive)]
    pub grid: Option<f64>,
    /// Interval of the field snapshots, simulated s (default 0.01, or the sweep spec's).
    #[arg(long, value_name = "S", value_parser = positive)]
    pub fields_dt: Option<f64>,
}

impl FieldFlags {
    /// The field sampler's configuration: `base` with the flags that were given.
    pub fn config_or(&self, base: FieldConfig) -> FieldConfig {
        FieldConfig {
            cell: self.grid.unwrap_or(base.cell),
            dt: self.fields_dt.unwrap_or(base.dt),
            ..base
        }
    }
}

/// The flags of `sweep` and `figure` that say how each member runs: its seed, warm-up,
/// averaging time and fields, and how many members run at once. Each one not given is the
/// sweep's or figure's own (docs/cli.md).
#[derive(Args, Clone, Copy, Debug)]
pub struct MemberFlags {
    /// Base seed; member k uses seed + k (default: the spec's; 1 for the built-in sweeps
    /// and the figures).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Simulated warm-up of each member, s (default: the spec's; 50 for the built-in
    /// sweeps; a figure's own, docs/cli.md).
    #[arg(long, value_parser = non_negative)]
    pub warmup: Option<f64>,
    /// Simulated averaging time of each member after its warm-up, s (default: the spec's;
    /// 200 for the built-in sweeps; a figure's own, docs/cli.md).
    #[arg(long, value_parser = positive)]
    pub time: Option<f64>,
    /// The fields' cells and sampling interval.
    #[command(flatten)]
    pub fields: FieldFlags,
    /// Worker threads: members run at once (default: one per core).
    #[arg(long, value_parser = at_least_one)]
    pub jobs: Option<usize>,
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
}
