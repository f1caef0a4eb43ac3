//! What part of a set of maps is worth showing, the same rules for the app's view and the
//! command line's pictures:
//! - **the gas, not the empty box**: the view reaches up to the height below which
//!   [`GAS_FRACTION`] of the mass sits ([`gas_height`]), plus a margin. 95 % rather than
//!   99 %: in the `experiment` scene 99 % of the mass reaches 270 mm, twice the height of
//!   the rolls, through a dilute tail whose few disks carry only noise; 95 % sits below
//!   ~170 mm, just above the rolls;
//! - **data, not noise**: a cell is shown as data where its relative standard error is at
//!   most [`MAX_RELATIVE_ERROR`] (a mean flow: where |u| is at least
//!   [`FLOW_SIGMA`] standard errors) ([`Significance`]); noisier cells fade out;
//! - **colour limits from the significant cells**: the [`LOW_PERCENTILE`]th to
//!   [`HIGH_PERCENTILE`]th percentile of their values ([`robust_range`]), so that one
//!   nearly empty cell high up does not set the scale of the whole map.

use crate::fields::Fields;

/// Fraction of the mass the gas view holds.
pub const GAS_FRACTION: f64 = 0.95;
/// Room above the gas height, as a fraction of it (at least [`MIN_MARGIN`] mm).
pub const MARGIN: f64 = 0.15;
/// Least room above the gas height, mm.
pub const MIN_MARGIN: f64 = 10.0;
/// Largest relative standard error of a cell shown as data.
pub const MAX_RELATIVE_ERROR: f64 = 0.25;
/// A mean flow is data where |u| is at least this many standard errors.
pub const FLOW_SIGMA: f64 = 3.0;
/// Lower colour limit, percentile of the significant cells' values.
pub const LOW_PERCENTILE: f64 = 2.0;
/// Upper colour limit, percentile of the significant cells' values.
pub const HIGH_PERCENTILE: f64 = 98.0;

/// The height (mm) below which a fraction `fraction` of the disks' mean number sits, from
/// the fields' rows (linear within a row); `None` without any samples.
pub fn gas_height(f: &Fields, fraction: f64) -> Option<f64> {
    let rows: Vec<f64> = (0..f.ny)
        .map(|iy| f.row(&f.number, iy).iter().sum())
        .collect();
    height_of(&rows, f.cell, fraction)
}

/// The height (mm) below which a fraction `fraction` of the values `ys` (disk heights,
/// mm) lie; `None` for none.
pub fn height_of_points(ys: &[f64], fraction: f64) -> Option<f64> {
    if ys.is_empty() {
        return None;
    }
    let mut ys: Vec<f64> = ys.iter().copied().filter(|y| y.is_finite()).collect();
    ys.sort_by(f64::total_cmp);
    let k = ((fraction * ys.len() as f64).ceil() as usize).clamp(1, ys.len()) - 1;
    ys.get(k).map(|y| y + 0.5)
}

/// The height below which `fraction` of `rows` (amounts per row of height `cell`, from
/// y = 0 up) lies, linear within the row.
fn height_of(rows: &[f64], cell: f64, fraction: f64) -> Option<f64> {
    let total: f64 = rows.iter().sum();
    if total.is_nan() || total <= 0.0 {
        return None;
    }
    let want = fraction.clamp(0.0, 1.0) * total;
    let mut below = 0.0;
    for (iy, &r) in rows.iter().enumerate() {
        if below + r >= want {
            let part = if r > 0.0 { (want - below) / r } else { 0.0 };
            return Some((iy as f64 + part) * cell);
        }
        below += r;
    }
    Some(rows.len() as f64 * cell)
}

/// The top of the gas view for a gas height `h` (mm) in a box `ly` mm high: `h` plus
/// [`MARGIN`], never above the box.
pub fn view_top(h: f64, ly: f64) -> f64 {
    (h + (MARGIN * h).max(MIN_MARGIN)).min(ly)
}

/// What a view cut at `top` mm says about the cut, in a box `ly` mm high.
pub fn cut_label(top: f64, ly: f64) -> String {
    format!(
        "{:.0} % of the gas below {top:.0} mm · box {ly:.0} mm",
        100.0 * GAS_FRACTION
    )
}

/// Which field's errors decide whether a cell is data.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Significance {
    /// The packing fraction ν and its error.
    Density,
    /// The temperature T and its error.
    Temperature,
    /// The mean velocity: |u| against its error (a flow that stands out of the noise).
    Velocity,
}

impl Significance {
    /// The relative standard error of cell `c` for this field (∞ without data).
    pub fn relative_error(self, f: &Fields, c: usize) -> f64 {
        let ratio = |v: f64, e: f64| {
            if v > 0.0 && e.is_finite() {
                e / v
            } else {
                f64::INFINITY
            }
        };
        match self {
            Self::Density => ratio(f.nu[c], f.stderr_nu[c]),
            Self::Temperature if f.valid[c] => ratio(f.temperature[c], f.stderr_t[c]),
            Self::Velocity if f.valid[c] => ratio(libm::hypot(f.ux[c], f.uy[c]), f.stderr_u[c]),
            _ => f64::INFINITY,
        }
    }

    /// The largest relative error of a cell that is data.
    pub fn limit(self) -> f64 {
        match self {
            Self::Velocity => 1.0 / FLOW_SIGMA,
            _ => MAX_RELATIVE_ERROR,
        }
    }

    /// Whether cell `c` is shown as data (relative error ≤ [`Significance::limit`]).
    pub fn is_data(self, f: &Fields, c: usize) -> bool {
        self.relative_error(f, c) <= self.limit()
    }

    /// Opacity of cell `c`, in [0, 1]: 1 for data, falling to 0 at twice the error limit.
    pub fn opacity(self, f: &Fields, c: usize) -> f64 {
        let r = self.relative_error(f, c) / self.limit();
        if r <= 1.0 {
            1.0
        } else {
            (2.0 - r).clamp(0.0, 1.0)
        }
    }
}

/// The [`LOW_PERCENTILE`]–[`HIGH_PERCENTILE`] range of `value(c)` over the cells that
/// are data for `kind` (`None` when there are none).
pub fn robust_range(
    f: &Fields,
    kind: Significance,
    value: impl Fn(usize) -> f64,
) -> Option<(f64, f64)> {
    let mut v: Vec<f64> = (0..f.nx * f.ny)
        .filter(|&c| kind.is_data(f, c))
        .map(value)
        .filter(|x| x.is_finite())
        .collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let at = |p: f64| {
        let k = (p / 100.0 * (v.len() - 1) as f64).round() as usize;
        v[k.min(v.len() - 1)]
    };
    Some((at(LOW_PERCENTILE), at(HIGH_PERCENTILE)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heights_hold_the_asked_fraction() {
        // 90 disks in the first 10 mm row, 9 in the next, 1 in the third.
        let h = height_of(&[90.0, 9.0, 1.0], 10.0, 0.99).expect("mass");
        assert!((h - 20.0).abs() < 1e-9, "{h}");
        let h = height_of(&[90.0, 9.0, 1.0], 10.0, 0.45).expect("mass");
        assert!((h - 5.0).abs() < 1e-9, "{h}");
        assert_eq!(height_of(&[0.0, 0.0], 10.0, 0.99), None);
        let ys: Vec<f64> = (0..100).map(f64::from).collect();
        assert_eq!(height_of_points(&ys, 0.99), Some(98.5));
        assert_eq!(view_top(100.0, 600.0), 115.0);
        assert_eq!(view_top(590.0, 600.0), 600.0);
        assert_eq!(view_top(20.0, 600.0), 30.0);
        assert_eq!(
            cut_label(172.4, 600.0),
            "95 % of the gas below 172 mm · box 600 mm"
        );
    }
}
