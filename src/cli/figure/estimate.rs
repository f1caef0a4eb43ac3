//! What a figure's point is worth: one number from several seeded runs, with its standard
//! error, and the straight-line fit the claims about trends use.

/// A measured value with its standard error (same unit as the value).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// The value (NaN when no run gave one).
    pub value: f64,
    /// Its standard error (NaN when unknown).
    pub se: f64,
    /// How many runs gave a finite value.
    pub runs: usize,
}

impl Estimate {
    /// An estimate of nothing: NaN ± NaN from no run.
    pub const NONE: Self = Self {
        value: f64::NAN,
        se: f64::NAN,
        runs: 0,
    };

    /// Combines the runs' `(value, standard error)` pairs of one setting (independent
    /// seeds): the mean of the finite values, and as its error the larger of the errors
    /// the runs report (√Σse²/n) and their scatter (sample standard deviation/√n, with
    /// two runs or more), so that neither an optimistic error estimate nor two seeds that
    /// happen to agree make a point look better than it is.
    pub fn of_runs(runs: &[(f64, f64)]) -> Self {
        let finite: Vec<(f64, f64)> = runs.iter().copied().filter(|r| r.0.is_finite()).collect();
        let n = finite.len();
        if n == 0 {
            return Self::NONE;
        }
        let nf = n as f64;
        let mean = finite.iter().map(|r| r.0).sum::<f64>() / nf;
        let reported = finite
            .iter()
            .map(|r| if r.1.is_finite() { r.1 * r.1 } else { f64::NAN })
            .sum::<f64>()
            .sqrt()
            / nf;
        let scatter = if n >= 2 {
            let var = finite.iter().map(|r| (r.0 - mean).powi(2)).sum::<f64>() / (nf - 1.0);
            (var / nf).sqrt()
        } else {
            f64::NAN
        };
        let se = match (reported.is_finite(), scatter.is_finite()) {
            (true, true) => reported.max(scatter),
            (true, false) => reported,
            (false, true) => scatter,
            (false, false) => f64::NAN,
        };
        Self {
            value: mean,
            se,
            runs: n,
        }
    }

    /// `self − other`, errors added in quadrature (independent runs).
    pub fn minus(self, other: Self) -> Self {
        Self {
            value: self.value - other.value,
            se: self.se.hypot(other.se),
            runs: self.runs.min(other.runs),
        }
    }

    /// The value in units of its standard error (NaN when the error is unknown or 0).
    pub fn sigmas(self) -> f64 {
        if self.se > 0.0 {
            self.value / self.se
        } else {
            f64::NAN
        }
    }
}

/// A weighted least-squares straight line y = a + b·x through points with errors:
/// `(slope b, its standard error)`. Weights 1/se²; NaN with fewer than two usable points
/// (finite value and error > 0) or all of them at one x.
pub fn slope(points: &[(f64, Estimate)]) -> (f64, f64) {
    let usable: Vec<(f64, f64, f64)> = points
        .iter()
        .filter(|(x, e)| x.is_finite() && e.value.is_finite() && e.se > 0.0)
        .map(|(x, e)| (*x, e.value, 1.0 / (e.se * e.se)))
        .collect();
    if usable.len() < 2 {
        return (f64::NAN, f64::NAN);
    }
    let sw: f64 = usable.iter().map(|p| p.2).sum();
    let sx: f64 = usable.iter().map(|p| p.2 * p.0).sum();
    let sy: f64 = usable.iter().map(|p| p.2 * p.1).sum();
    let sxx: f64 = usable.iter().map(|p| p.2 * p.0 * p.0).sum();
    let sxy: f64 = usable.iter().map(|p| p.2 * p.0 * p.1).sum();
    let det = sw * sxx - sx * sx;
    if det <= 0.0 || !det.is_finite() {
        return (f64::NAN, f64::NAN);
    }
    ((sw * sxy - sx * sy) / det, (sw / det).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_combine_to_their_mean_with_the_larger_error() {
        // Two runs that agree closely: their own errors dominate.
        let e = Estimate::of_runs(&[(10.0, 2.0), (10.2, 2.0)]);
        assert!((e.value - 10.1).abs() < 1e-12);
        assert!((e.se - 8f64.sqrt() / 2.0).abs() < 1e-12, "{e:?}");
        // Two runs far apart with tiny errors: the scatter, |a − b|/2, dominates.
        let e = Estimate::of_runs(&[(10.0, 0.1), (14.0, 0.1)]);
        assert!((e.se - 2.0).abs() < 1e-12, "{e:?}");
        // A run without a value is left out.
        let e = Estimate::of_runs(&[(f64::NAN, f64::NAN), (5.0, 1.0)]);
        assert_eq!((e.value, e.se, e.runs), (5.0, 1.0, 1));
        assert_eq!(Estimate::of_runs(&[]).runs, 0);
    }

    #[test]
    fn the_fitted_slope_is_the_textbook_one() {
        // y = 3 + 2x with equal errors σ = 1 at x = 0..4: slope 2, and its error is
        // σ/√Σ(x − x̄)² = 1/√10.
        let pts: Vec<(f64, Estimate)> = (0..5)
            .map(|k| {
                let x = f64::from(k);
                (
                    x,
                    Estimate {
                        value: 3.0 + 2.0 * x,
                        se: 1.0,
                        runs: 1,
                    },
                )
            })
            .collect();
        let (b, se) = slope(&pts);
        assert!((b - 2.0).abs() < 1e-12);
        assert!((se - 0.1f64.sqrt()).abs() < 1e-12, "{se}");
        assert!(slope(&pts[..1]).0.is_nan());
    }
}
