//! How good a velocity picture is: how well the time-averaged flow u of a run so far
//! matches the flow it converges to, estimated from the run's own noise, and the
//! density-weighted correlation with a reference that `grainbox bench picture` measures
//! it against.
//!
//! # The correlation
//! Of a measured flow f with a reference flow r, over the cells valid in both, with the
//! reference's mean number of disks per cell N_c as weights:
//! ρ = Σ N_c f_c·r_c / √(Σ N_c |f_c|² · Σ N_c |r_c|²). 1 is the same picture; noise
//! lowers it.
//!
//! # Estimated from the run itself
//! A measured flow is the true flow plus noise, f = u + e, with ⟨e⟩ = 0 and
//! ⟨|e_c|²⟩ = se(u_x)² + se(u_y)² (the fields' jackknife errors). Its expected
//! correlation with u is then ρ̂ = √(S / (S + E)), S = Σ N_c |u_c|² (the noise-free
//! square of the convection intensity, [`crate::analysis::Convection::intensity_sq`],
//! times Σ N_c) and E = Σ N_c |e_c|². On the `experiment` scene ρ̂ follows the
//! correlation with a 300 s reference to within a few hundredths once it passes 0.85
//! (docs/benchmarks.md, "Time to picture").
//!
//! That estimate trusts the jackknife errors, whose batches are short early in a run: a
//! flow that fluctuates slowly (a roll that comes and goes, as between elastic walls)
//! looks steadier than it is. So a second estimate comes from the run itself, split in
//! two halves in time: r, the density-weighted correlation of the first half's mean
//! momenta with the second half's (normalised by the stronger half, so that a flow that
//! keeps its shape while it dies away, as after a change to elastic walls, does not pass
//! for a steady one), measures everything that differs between them, slow fluctuations
//! and drifts included, and the Spearman–Brown formula turns it into the expected
//! correlation of the whole run with its converged flow, √(2r / (1 + r)). The picture
//! counts the lower of the two.
//!
//! # When the picture is ready
//! [`PictureQuality::ready`]: after at least [`MIN_SPAN`] s of averaging, either
//! ρ̂ ≥ [`READY_CORRELATION`] (the flow is known: convection), or the intensity is below
//! [`NO_FLOW_SIGMA`] standard errors (no flow stands out of the noise: no convection),
//! or [`MAX_SPAN`] s have been averaged whatever the flow does.

use crate::analysis::Convection;
use crate::compare::cell_at;
use crate::fields::Fields;

/// ρ̂ at which a convecting flow's picture is ready.
pub const READY_CORRELATION: f64 = 0.9;
/// An intensity below this many standard errors is no flow.
pub const NO_FLOW_SIGMA: f64 = 2.0;
/// Least averaging before a picture can be ready, simulated s.
pub const MIN_SPAN: f64 = 10.0;
/// Averaging after which a picture is ready whatever the flow does, simulated s.
pub const MAX_SPAN: f64 = 60.0;

/// Why a picture is ready (or that it is not).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Readiness {
    /// Not yet.
    NotYet,
    /// A flow, known to ρ̂ ≥ [`READY_CORRELATION`].
    Flow,
    /// No flow stands out of the noise.
    NoFlow,
    /// [`MAX_SPAN`] averaged.
    LongEnough,
}

impl Readiness {
    /// "not yet", "flow", "no flow", "long enough".
    pub fn as_str(self) -> &'static str {
        match self {
            Self::NotYet => "not yet",
            Self::Flow => "flow",
            Self::NoFlow => "no flow",
            Self::LongEnough => "long enough",
        }
    }
}

/// The quality of one set of averaged fields as a flow picture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PictureQuality {
    /// ρ̂, the expected correlation with the converged flow: the lower of the noise and
    /// the split-half estimates (module doc); 0 without a flow.
    pub correlation: f64,
    /// The estimate from the jackknife noise alone, √(S / (S + E)).
    pub from_noise: f64,
    /// The split-half estimate √(2r / (1 + r)) (NaN with fewer than two batches).
    pub from_halves: f64,
    /// Simulated time averaged, s.
    pub span: f64,
    /// Whether (and why) the picture is ready.
    pub readiness: Readiness,
}

impl PictureQuality {
    /// The quality of `fields`, whose convection analysis is `convection`.
    pub fn of(fields: &Fields, convection: &Convection) -> Self {
        let (mut mass, mut noise) = (0.0, 0.0);
        for c in 0..fields.nx * fields.ny {
            let n = fields.number[c];
            if fields.valid[c] && n > 0.0 {
                mass += n;
                noise += n * (fields.stderr_ux[c].powi(2) + fields.stderr_uy[c].powi(2));
            }
        }
        let signal = (convection.intensity_sq.0 * mass).max(0.0);
        let from_noise = if signal > 0.0 && signal.is_finite() && noise.is_finite() {
            (signal / (signal + noise)).sqrt()
        } else {
            0.0
        };
        let r = split_half_correlation(fields);
        let from_halves = if r.is_finite() {
            (2.0 * r.max(0.0) / (1.0 + r.max(0.0))).sqrt()
        } else {
            f64::NAN
        };
        let correlation = if from_halves.is_finite() {
            from_noise.min(from_halves)
        } else {
            from_noise
        };
        let span = fields.span;
        let readiness = if span < MIN_SPAN {
            Readiness::NotYet
        } else if correlation >= READY_CORRELATION {
            Readiness::Flow
        } else if convection.intensity.is_finite()
            && convection.intensity_err.is_finite()
            && convection.intensity < NO_FLOW_SIGMA * convection.intensity_err
        {
            Readiness::NoFlow
        } else if span >= MAX_SPAN {
            Readiness::LongEnough
        } else {
            Readiness::NotYet
        };
        Self {
            correlation,
            from_noise,
            from_halves,
            span,
            readiness,
        }
    }

    /// Whether the picture is ready.
    pub fn ready(&self) -> bool {
        self.readiness != Readiness::NotYet
    }
}

/// r: the agreement of the mean momenta of the first half of `f`'s batches (in time)
/// with those of the second half, Σ P_a·P_b / max(Σ P_a², Σ P_b²), each cell's terms
/// weighted by 1/N (so that Σ P_a·P_b / N is Σ N u_a·u_b), over valid cells: their
/// correlation when the halves are equally strong, less when the flow's strength drifts;
/// NaN with fewer than two batches or no flow.
pub fn split_half_correlation(f: &Fields) -> f64 {
    let nb = f.batch_span.len();
    if nb < 2 || f.batch_px.len() != nb || f.batch_py.len() != nb {
        return f64::NAN;
    }
    let total: f64 = f.batch_span.iter().sum();
    // The batch where the first half ends (by time).
    let mut acc = 0.0;
    let mut split = nb / 2;
    for (b, w) in f.batch_span.iter().enumerate() {
        acc += w;
        if acc >= 0.5 * total {
            split = (b + 1).clamp(1, nb - 1);
            break;
        }
    }
    let mean = |range: std::ops::Range<usize>, c: usize| {
        let w: f64 = f.batch_span[range.clone()].iter().sum();
        let px: f64 = range
            .clone()
            .map(|b| f.batch_span[b] * f.batch_px[b][c])
            .sum();
        let py: f64 = range.map(|b| f.batch_span[b] * f.batch_py[b][c]).sum();
        (px / w, py / w)
    };
    let (mut ab, mut aa, mut bb) = (0.0, 0.0, 0.0);
    for c in 0..f.nx * f.ny {
        let n = f.number[c];
        if !f.valid[c] || n <= 0.0 {
            continue;
        }
        let (ax, ay) = mean(0..split, c);
        let (bx, by) = mean(split..nb, c);
        ab += (ax * bx + ay * by) / n;
        aa += (ax * ax + ay * ay) / n;
        bb += (bx * bx + by * by) / n;
    }
    // Normalised by the stronger half, not by √(aa·bb): a flow whose shape stays but
    // whose strength drifts between the halves (a roll dying after a change) is not
    // steady, and counts as r = √(weaker/stronger) times its shape's correlation.
    let norm = aa.max(bb);
    if norm > 0.0 { ab / norm } else { f64::NAN }
}

/// The density-weighted correlation ρ of `test`'s flow with `reference`'s (module doc);
/// NaN when no cell is valid in both or either flow is zero.
pub fn velocity_correlation(test: &Fields, reference: &Fields) -> f64 {
    let r = reference;
    let (mut tr, mut tt, mut rr) = (0.0, 0.0, 0.0);
    for iy in 0..r.ny {
        for ix in 0..r.nx {
            let c = r.index(ix, iy);
            if !r.valid[c] {
                continue;
            }
            let Some(k) = cell_at(test, r.x[ix], r.y[iy]) else {
                continue;
            };
            if !test.valid[k] {
                continue;
            }
            let w = r.number[c];
            tr += w * (test.ux[k] * r.ux[c] + test.uy[k] * r.uy[c]);
            tt += w * (test.ux[k].powi(2) + test.uy[k].powi(2));
            rr += w * (r.ux[c].powi(2) + r.uy[c].powi(2));
        }
    }
    let norm = (tt * rr).sqrt();
    if norm > 0.0 { tr / norm } else { f64::NAN }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two batches of one cell's flow, of the given momenta, 1 s each.
    fn two_halves(first: (f64, f64), second: (f64, f64)) -> Fields {
        Fields {
            nx: 1,
            ny: 1,
            number: vec![1.0],
            valid: vec![true],
            batch_span: vec![1.0, 1.0],
            batch_px: vec![vec![first.0], vec![second.0]],
            batch_py: vec![vec![first.1], vec![second.1]],
            ..Fields::default()
        }
    }

    /// The same flow in both halves agrees fully; the same shape at half the strength
    /// (a roll dying away) counts as half, not as the same picture; opposite flows as −1.
    #[test]
    fn split_halves_see_a_flow_that_dies_away() {
        let r = split_half_correlation(&two_halves((3.0, 4.0), (3.0, 4.0)));
        assert!((r - 1.0).abs() < 1e-12, "{r}");
        let r = split_half_correlation(&two_halves((3.0, 4.0), (1.5, 2.0)));
        assert!((r - 0.5).abs() < 1e-12, "{r}");
        let r = split_half_correlation(&two_halves((1.5, 2.0), (3.0, 4.0)));
        assert!((r - 0.5).abs() < 1e-12, "{r}");
        let r = split_half_correlation(&two_halves((3.0, 4.0), (-3.0, -4.0)));
        assert!((r + 1.0).abs() < 1e-12, "{r}");
    }
}
