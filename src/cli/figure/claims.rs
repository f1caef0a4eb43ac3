//! `claims.csv`: one row per claim of the paper, the quantity grainbox measured for it,
//! its value and standard error, and whether the claim holds at that error.

use std::io::Write as _;
use std::path::Path;

use super::estimate::Estimate;
use crate::cli::CliError;

/// How many standard errors decide a claim: a difference beyond it is real, a bound
/// within it is met.
pub const DECISIVE_SIGMAS: f64 = 2.0;

/// Whether a claim holds at the measured error.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The measurement supports the claim beyond its error.
    Holds,
    /// The measurement contradicts it beyond its error.
    Fails,
    /// The error is too large to say.
    Undecided,
    /// Not a claim of its own: a number the claims rest on.
    Measured,
}

impl Verdict {
    /// The word in claims.csv.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Holds => "yes",
            Self::Fails => "no",
            Self::Undecided => "undecided",
            Self::Measured => "measured",
        }
    }

    /// The verdict on "`e` > 0": yes beyond [`DECISIVE_SIGMAS`], no beyond it the other
    /// way, undecided in between (or without an error).
    pub fn positive(e: Estimate) -> Self {
        let s = e.sigmas();
        if s > DECISIVE_SIGMAS {
            Self::Holds
        } else if s < -DECISIVE_SIGMAS {
            Self::Fails
        } else {
            Self::Undecided
        }
    }

    /// The verdict on "every one of these holds": no if one fails, undecided if one is
    /// undecided, yes otherwise (and undecided for none).
    pub fn all(vs: impl IntoIterator<Item = Self>) -> Self {
        let mut out = None;
        for v in vs {
            out = Some(match (out, v) {
                (_, Self::Fails) | (Some(Self::Fails), _) => Self::Fails,
                (_, Self::Undecided | Self::Measured)
                | (Some(Self::Undecided | Self::Measured), _) => Self::Undecided,
                _ => Self::Holds,
            });
        }
        out.unwrap_or(Self::Undecided)
    }
}

/// One row of claims.csv.
#[derive(Clone, Debug)]
pub struct Claim {
    /// The figure (`fig2`, `fig3`, `fig4`).
    pub figure: &'static str,
    /// The paper's claim, in words.
    pub claim: String,
    /// What grainbox measured for it, in words, with its unit.
    pub quantity: String,
    /// The measured value and its standard error.
    pub measured: Estimate,
    /// Whether the claim holds at that error.
    pub verdict: Verdict,
    /// How the verdict was reached (the test and its numbers).
    pub basis: String,
}

/// A CSV cell: quoted when it holds a comma, a quote or a line break.
pub fn cell(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

/// A number for a CSV cell: empty for NaN.
pub fn number(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        String::new()
    }
}

/// Writes `claims` to `path` as CSV.
pub fn write(path: &Path, claims: &[Claim]) -> Result<(), CliError> {
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(out, "figure,claim,quantity,value,stderr,holds,basis")?;
    for c in claims {
        writeln!(
            out,
            "{},{},{},{},{},{},{}",
            c.figure,
            cell(&c.claim),
            cell(&c.quantity),
            number(c.measured.value),
            number(c.measured.se),
            c.verdict.as_str(),
            cell(&c.basis)
        )?;
    }
    out.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn est(value: f64, se: f64) -> Estimate {
        Estimate { value, se, runs: 2 }
    }

    #[test]
    fn verdicts_follow_the_error() {
        use Verdict::*;
        assert_eq!(Verdict::positive(est(5.0, 2.0)), Holds);
        assert_eq!(Verdict::positive(est(3.0, 2.0)), Undecided);
        assert_eq!(Verdict::positive(est(-5.0, 2.0)), Fails);
        assert_eq!(Verdict::positive(est(5.0, f64::NAN)), Undecided);
        assert_eq!(Verdict::all([Holds, Holds]), Holds);
        assert_eq!(Verdict::all([Holds, Undecided]), Undecided);
        assert_eq!(Verdict::all([Undecided, Fails, Holds]), Fails);
        assert_eq!(Verdict::all([]), Undecided);
    }

    #[test]
    fn cells_with_commas_are_quoted() {
        assert_eq!(cell("a, b"), "\"a, b\"");
        assert_eq!(cell("say \"x\""), "\"say \"\"x\"\"\"");
        assert_eq!(cell("plain"), "plain");
    }
}
