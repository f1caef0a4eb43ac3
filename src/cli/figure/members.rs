//! A figure's members (one seeded run per point and seed) and what each run left in its
//! directory: its `summary.json`, read back, so that a figure can be drawn from member
//! directories whatever machine wrote them.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::cli::CliError;
use grainbox_core::SimParams;

/// One run of a figure.
#[derive(Clone, Debug)]
pub struct Member {
    /// Directory name under `members/`, e.g. `lx=180_s1`.
    pub label: String,
    /// Index of the figure's point this run is a seed of.
    pub point: usize,
    /// The run's seed.
    pub seed: u64,
    /// The run's parameters.
    pub params: SimParams,
}

/// Every run a figure needs, and how long each runs.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The runs, in order (member k has seed `base seed + k`).
    pub members: Vec<Member>,
    /// Simulated warm-up of every run, s.
    pub warmup: f64,
    /// Simulated averaging time of every run, s.
    pub time: f64,
}

impl Plan {
    /// A plan of `points` (label, parameters) with `seeds` runs each, seeds `base`,
    /// `base + 1`, … in member order.
    pub fn new(
        points: &[(String, SimParams)],
        seeds: usize,
        base: u64,
        warmup: f64,
        time: f64,
    ) -> Self {
        let mut members = Vec::new();
        for (point, (label, params)) in points.iter().enumerate() {
            for s in 0..seeds {
                let seed = base.wrapping_add(members.len() as u64);
                members.push(Member {
                    label: format!("{label}_s{}", s + 1),
                    point,
                    seed,
                    params: *params,
                });
            }
        }
        Self {
            members,
            warmup,
            time,
        }
    }
}

/// What one finished run measured (its summary.json).
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The member it is.
    pub member: Member,
    /// Its directory.
    pub dir: PathBuf,
    /// Its summary.json.
    pub summary: Value,
}

impl Outcome {
    /// A number of the summary's `convection` object (NaN when absent or null).
    pub fn conv(&self, key: &str) -> f64 {
        self.summary["convection"][key].as_f64().unwrap_or(f64::NAN)
    }

    /// A word of the summary's `convection` object ("" when absent).
    pub fn conv_word(&self, key: &str) -> &str {
        self.summary["convection"][key].as_str().unwrap_or("")
    }

    /// The number of rolls the analysis counted.
    pub fn cells(&self) -> usize {
        self.summary["convection"]["cells"].as_u64().unwrap_or(0) as usize
    }

    /// (roll width, its standard error), mm; NaN without significant rolls.
    pub fn width(&self) -> (f64, f64) {
        (self.conv("cell_width"), self.conv("cell_width_err"))
    }

    /// (roll width by the roll centres, NaN), mm: the mean over the two rolls of the
    /// horizontal distance from the nearer side wall to the roll's centre (the extremum of
    /// ψ), the other definition of docs/paper.md; NaN unless there are exactly two rolls.
    /// A run gives no error of its own for it: the seeds' scatter is its error.
    pub fn centre_width(&self) -> (f64, f64) {
        let c = &self.summary["convection"]["roll_centres"];
        let x = |k: usize| c[k][0].as_f64().unwrap_or(f64::NAN);
        if self.cells() != 2 || c.as_array().map_or(0, Vec::len) != 2 {
            return (f64::NAN, f64::NAN);
        }
        ((x(0) + (self.member.params.lx - x(1))) / 2.0, f64::NAN)
    }

    /// (intensity, its standard error), mm/s.
    pub fn intensity(&self) -> (f64, f64) {
        (self.conv("intensity"), self.conv("intensity_err"))
    }
}

/// Reads the outcome of every member of `plan` from `dir/LABEL/summary.json`; a member
/// without one is an error that names it.
pub fn load(dir: &Path, plan: &Plan) -> Result<Vec<Outcome>, CliError> {
    plan.members
        .iter()
        .map(|m| {
            let d = dir.join(&m.label);
            let path = d.join("summary.json");
            let text = std::fs::read_to_string(&path).map_err(|e| {
                CliError::Io(format!(
                    "member {} has no result ({}: {e})",
                    m.label,
                    path.display()
                ))
            })?;
            let summary: Value = serde_json::from_str(&text)
                .map_err(|e| CliError::Io(format!("{}: not JSON: {e}", path.display())))?;
            Ok(Outcome {
                member: m.clone(),
                dir: d,
                summary,
            })
        })
        .collect()
}

/// The outcomes of point `k`, in seed order.
pub fn of_point(outcomes: &[Outcome], k: usize) -> Vec<&Outcome> {
    outcomes.iter().filter(|o| o.member.point == k).collect()
}
