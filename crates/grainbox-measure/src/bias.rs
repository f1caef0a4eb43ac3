//! A setting's error split into its two parts: the *bias* (what the setting gets wrong
//! however long one averages) and the *noise* (what more averaging removes), from K
//! independent runs of the setting (different seeds) against J independent runs of a
//! reference. The measure of `grainbox bench accuracy`.
//!
//! # The norm
//! The relative L2 norms of [`crate::compare`]: every cell c of the reference grid is a
//! point p_c, a run's map is read there (the value of its cell containing p_c), and a
//! field's squared error is Σ w_c |x(p_c) − r_c|² / Σ w_c r_c², with w_c the cell's
//! accessible area for the density ν and its mean number of disks for the temperature T
//! and the mean velocity u (both components). The reference r and the weights are the
//! means over the J reference runs. A point counts if every run and every reference has
//! a value there (ν: accessible area; T and u: a valid cell); `coverage` is the fraction
//! of the reference's mass at such points.
//!
//! # The split
//! With x̄_c, s²_c the mean and sample variance of the K runs at point c, and ȳ_c, q²_c
//! those of the J references:
//! - bias² = [Σ w (x̄ − ȳ)² − Σ w s²/K − Σ w q²/J] / R, R = Σ w (ȳ² − q²/J): unbiased
//!   for the squared distance between the expected map of the setting and that of the
//!   reference (the two noise terms are what independent noise adds to (x̄ − ȳ)² on
//!   average). It can come out negative when the bias is below its error.
//! - noise² = Σ w s² / R: the expected squared distance of *one* run from its own
//!   expectation, so for the runs' averaging time. It falls as 1/time once the time is
//!   long against the flow's correlation time.
//! - error² = bias² + noise²: the expected squared error of one run against the
//!   reference's expectation.
//!
//! The noise is the scatter between independent seeds, not a within-run estimate, so
//! slow fluctuations (rolls that wander over minutes) count in full.
//!
//! # Uncertainties
//! Delete-one jackknife over the runs and, separately, over the references, added in
//! quadrature: var = (K−1)/K Σ_k (θ₋ₖ − θ̄)² + (J−1)/J Σ_j (θ₋ⱼ − θ̄)², for θ = bias² and
//! θ = noise² (K, J ≥ 3). The whole maps are left out together, so correlations between
//! cells (a roll that moves shifts many cells at once) are in the error. The three
//! fields' [`Part`]s are combined as the mean of their squares (the RMS of the three, as
//! in [`crate::compare::MapError::combined`]), with their own jackknife.

use crate::compare::cell_at;
use crate::fields::Fields;

/// Bias and noise of one map (or of the three combined), as squared relative norms
/// with their standard errors (dimensionless; 0.0025 = (5 %)²).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Part {
    /// bias² (may be negative: a bias below its error).
    pub bias2: f64,
    /// Standard error of `bias2`.
    pub bias2_err: f64,
    /// noise² of one run.
    pub noise2: f64,
    /// Standard error of `noise2`.
    pub noise2_err: f64,
}

impl Part {
    /// The bias, √max(bias², 0) (NaN when bias² is).
    pub fn bias(&self) -> f64 {
        if self.bias2.is_nan() {
            f64::NAN
        } else {
            self.bias2.max(0.0).sqrt()
        }
    }

    /// The bias's one-sigma upper error: √(max(bias², 0) + σ) − √max(bias², 0), σ the
    /// standard error of bias². About σ/(2·bias) for a resolved bias; √σ, the one-sigma
    /// upper bound, for a bias consistent with zero.
    pub fn bias_err(&self) -> f64 {
        if self.bias2.is_nan() {
            return f64::NAN;
        }
        let b2 = self.bias2.max(0.0);
        (b2 + self.bias2_err).sqrt() - b2.sqrt()
    }

    /// The bias's upper bound at `z` standard errors of bias², √max(bias² + z·σ, 0).
    pub fn bias_bound(&self, z: f64) -> f64 {
        (self.bias2 + z * self.bias2_err).max(0.0).sqrt()
    }

    /// Whether the bias is resolved: bias² above `z` of its standard errors.
    pub fn resolved(&self, z: f64) -> bool {
        self.bias2 > z * self.bias2_err
    }

    /// The noise of one run, √noise² (NaN when noise² is).
    pub fn noise(&self) -> f64 {
        if self.noise2.is_nan() {
            f64::NAN
        } else {
            self.noise2.max(0.0).sqrt()
        }
    }

    /// Standard error of the noise, σ(noise²)/(2·noise).
    pub fn noise_err(&self) -> f64 {
        let n = self.noise();
        if n > 0.0 {
            self.noise2_err / (2.0 * n)
        } else {
            f64::NAN
        }
    }

    /// The expected error of one run, √max(bias² + noise², 0) (NaN when either is).
    pub fn error(&self) -> f64 {
        let e2 = self.bias2 + self.noise2;
        if e2.is_nan() {
            f64::NAN
        } else {
            e2.max(0.0).sqrt()
        }
    }
}

/// A setting's error split into bias and noise (see the module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Split {
    /// Packing fraction ν.
    pub density: Part,
    /// Temperature T.
    pub temperature: Part,
    /// Mean velocity u.
    pub velocity: Part,
    /// The three combined: means of their squares.
    pub combined: Part,
    /// Noise² of the references' mean (Σ w q²/J / R), combined as the three maps' mean:
    /// the reference's own contribution to `bias2`'s error.
    pub reference_noise2: f64,
    /// Fraction of the reference's mass at the compared points, in [0, 1].
    pub coverage: f64,
    /// Runs K.
    pub runs: usize,
    /// References J.
    pub references: usize,
}

/// Which map a channel belongs to.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Map {
    Density,
    Temperature,
    Velocity,
}

const MAPS: [Map; 3] = [Map::Density, Map::Temperature, Map::Velocity];

/// One scalar compared at one point: its weight, the runs' values, the references'.
struct Channel {
    map: Map,
    weight: f64,
    runs: Vec<f64>,
    refs: Vec<f64>,
}

/// (mean, sample variance) of the values picked by `pick`.
fn mean_var(v: &[f64], pick: &[bool]) -> (f64, f64) {
    let (mut n, mut sum) = (0.0, 0.0);
    for (x, &on) in v.iter().zip(pick) {
        if on {
            n += 1.0;
            sum += x;
        }
    }
    let mean = sum / n;
    let mut ss = 0.0;
    for (x, &on) in v.iter().zip(pick) {
        if on {
            ss += (x - mean).powi(2);
        }
    }
    (mean, ss / (n - 1.0))
}

/// (bias², noise², reference noise²) of the three maps, from the runs and references
/// that `runs` and `refs` pick.
fn estimate(channels: &[Channel], runs: &[bool], refs: &[bool]) -> [(f64, f64, f64); 3] {
    let k = runs.iter().filter(|&&b| b).count() as f64;
    let j = refs.iter().filter(|&&b| b).count() as f64;
    // Per map: Σ w (x̄−ȳ)², Σ w s², Σ w q², Σ w ȳ².
    let mut sums = [[0.0; 4]; 3];
    for ch in channels {
        let (x, s2) = mean_var(&ch.runs, runs);
        let (y, q2) = mean_var(&ch.refs, refs);
        let m = MAPS.iter().position(|&m| m == ch.map).unwrap_or(0);
        let s = &mut sums[m];
        s[0] += ch.weight * (x - y).powi(2);
        s[1] += ch.weight * s2;
        s[2] += ch.weight * q2;
        s[3] += ch.weight * y * y;
    }
    sums.map(|[d, s2, q2, y2]| {
        let r = y2 - q2 / j;
        if r > 0.0 {
            ((d - s2 / k - q2 / j) / r, s2 / r, q2 / j / r)
        } else {
            (f64::NAN, f64::NAN, f64::NAN)
        }
    })
}

/// The channels at the reference's points (see the module doc), and the coverage.
fn channels(runs: &[Fields], refs: &[Fields]) -> (Vec<Channel>, f64) {
    let r0 = &refs[0];
    let j = refs.len() as f64;
    let mut out = Vec::new();
    let (mut mass, mut compared) = (0.0, 0.0);
    for iy in 0..r0.ny {
        for ix in 0..r0.nx {
            let c = r0.index(ix, iy);
            let (px, py) = (r0.x[ix], r0.y[iy]);
            let cells: Option<Vec<usize>> = runs.iter().map(|f| cell_at(f, px, py)).collect();
            let Some(cells) = cells else {
                continue;
            };
            let at = |map: &dyn Fn(&Fields, usize) -> f64| -> (Vec<f64>, Vec<f64>) {
                (
                    runs.iter().zip(&cells).map(|(f, &k)| map(f, k)).collect(),
                    refs.iter().map(|f| map(f, c)).collect(),
                )
            };
            if r0.area[c] > 0.0 {
                let (x, y) = at(&|f, k| f.nu[k]);
                if x.iter().chain(&y).all(|v| v.is_finite()) {
                    out.push(Channel {
                        map: Map::Density,
                        weight: r0.area[c],
                        runs: x,
                        refs: y,
                    });
                }
            }
            if !refs.iter().all(|f| f.valid[c]) {
                continue;
            }
            let w = refs.iter().map(|f| f.number[c]).sum::<f64>() / j;
            mass += w;
            if !runs.iter().zip(&cells).all(|(f, &k)| f.valid[k]) {
                continue;
            }
            let mut add = Vec::new();
            for (map, get) in [
                (
                    Map::Temperature,
                    (&|f: &Fields, k: usize| f.temperature[k]) as &dyn Fn(&Fields, usize) -> f64,
                ),
                (Map::Velocity, &|f: &Fields, k: usize| f.ux[k]),
                (Map::Velocity, &|f: &Fields, k: usize| f.uy[k]),
            ] {
                let (x, y) = at(get);
                if !x.iter().chain(&y).all(|v| v.is_finite()) {
                    add.clear();
                    break;
                }
                add.push(Channel {
                    map,
                    weight: w,
                    runs: x,
                    refs: y,
                });
            }
            if !add.is_empty() {
                compared += w;
                out.extend(add);
            }
        }
    }
    let coverage = if mass > 0.0 { compared / mass } else { 0.0 };
    (out, coverage)
}

/// Jackknife variance of the estimates `loo` (one left out each) around their mean.
fn jackknife_var(loo: &[f64]) -> f64 {
    let n = loo.len() as f64;
    let mean = loo.iter().sum::<f64>() / n;
    (n - 1.0) / n * loo.iter().map(|x| (x - mean).powi(2)).sum::<f64>()
}

/// The split of `runs` (K ≥ 3 independent runs of one setting) against `references`
/// (J ≥ 3 independent runs of the reference, all on the same grid). Every number is NaN
/// when there are too few runs or no point to compare.
pub fn split(runs: &[Fields], references: &[Fields]) -> Split {
    let (k, j) = (runs.len(), references.len());
    let mut out = Split {
        runs: k,
        references: j,
        ..Split::default()
    };
    let nan = Part {
        bias2: f64::NAN,
        bias2_err: f64::NAN,
        noise2: f64::NAN,
        noise2_err: f64::NAN,
    };
    if k < 3 || j < 3 {
        out.density = nan;
        out.temperature = nan;
        out.velocity = nan;
        out.combined = nan;
        out.reference_noise2 = f64::NAN;
        return out;
    }
    let (channels, coverage) = channels(runs, references);
    out.coverage = coverage;
    let all_runs = vec![true; k];
    let all_refs = vec![true; j];
    // The estimates with all, then with each run and each reference left out: each as
    // [density, temperature, velocity, combined] × (bias², noise²).
    let with = |runs: &[bool], refs: &[bool]| -> ([[f64; 2]; 4], f64) {
        let e = estimate(&channels, runs, refs);
        let mut v = [[0.0; 2]; 4];
        for m in 0..3 {
            v[m] = [e[m].0, e[m].1];
        }
        v[3] = [
            (e[0].0 + e[1].0 + e[2].0) / 3.0,
            (e[0].1 + e[1].1 + e[2].1) / 3.0,
        ];
        (v, (e[0].2 + e[1].2 + e[2].2) / 3.0)
    };
    let (full, ref_noise2) = with(&all_runs, &all_refs);
    let leave_out = |n: usize, runs_side: bool| -> Vec<[[f64; 2]; 4]> {
        (0..n)
            .map(|i| {
                let mut pick = vec![true; n];
                pick[i] = false;
                if runs_side {
                    with(&pick, &all_refs).0
                } else {
                    with(&all_runs, &pick).0
                }
            })
            .collect()
    };
    let loo_runs = leave_out(k, true);
    let loo_refs = leave_out(j, false);
    let part = |i: usize| -> Part {
        let err = |q: usize| {
            let a: Vec<f64> = loo_runs.iter().map(|v| v[i][q]).collect();
            let b: Vec<f64> = loo_refs.iter().map(|v| v[i][q]).collect();
            (jackknife_var(&a) + jackknife_var(&b)).sqrt()
        };
        Part {
            bias2: full[i][0],
            bias2_err: err(0),
            noise2: full[i][1],
            noise2_err: err(1),
        }
    };
    out.density = part(0);
    out.temperature = part(1);
    out.velocity = part(2);
    out.combined = part(3);
    out.reference_noise2 = ref_noise2;
    out
}

/// Bias and noise of a scalar (the convection intensity, say) from `runs` against
/// `references`, relative to the references' mean: (bias, its standard error, the noise
/// of one run), NaN with fewer than two of either.
pub fn split_scalar(runs: &[f64], references: &[f64]) -> (f64, f64, f64) {
    if runs.len() < 2 || references.len() < 2 {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    let (x, s2) = mean_var(runs, &vec![true; runs.len()]);
    let (y, q2) = mean_var(references, &vec![true; references.len()]);
    let err = (s2 / runs.len() as f64 + q2 / references.len() as f64).sqrt();
    ((x - y) / y.abs(), err / y.abs(), s2.sqrt() / y.abs())
}
