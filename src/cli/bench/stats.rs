//! The statistics the benchmarks print: one place for each, so that a number means the
//! same in every suite's output.
//!
//! Two medians, which differ for an even count: [`median`] (the mean of the two middle
//! values; `bench effects`) and [`upper_median`] (the larger of the two; `bench
//! accuracy`, `frame`, `presets` and `core --only friction-split`).

/// `v` sorted in [`f64::total_cmp`] order (positive NaNs last).
pub fn sorted(v: &[f64]) -> Vec<f64> {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s
}

/// The median of `v`: its middle value, or the mean of the two middle ones for an even
/// count; NaN when `v` is empty.
pub fn median(v: &[f64]) -> f64 {
    let s = sorted(v);
    let k = s.len() / 2;
    if s.is_empty() {
        f64::NAN
    } else if s.len() % 2 == 1 {
        s[k]
    } else {
        0.5 * (s[k - 1] + s[k])
    }
}

/// The value at `percent` % of `v` sorted: the one at index ⌊len · percent / 100⌋, the
/// last one at most; NaN when `v` is empty.
pub fn percentile(v: &[f64], percent: usize) -> f64 {
    let s = sorted(v);
    let k = (s.len() * percent / 100).min(s.len().saturating_sub(1));
    s.get(k).copied().unwrap_or(f64::NAN)
}

/// The upper median of `v`: its middle value, or the larger of the two middle ones for
/// an even count (the value at index ⌊len / 2⌋ of `v` sorted); NaN when `v` is empty.
pub fn upper_median(v: &[f64]) -> f64 {
    percentile(v, 50)
}

/// The [`upper_median`] of the finite values of `v` (NaN when none is finite).
pub fn finite_upper_median(v: &[f64]) -> f64 {
    let finite: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    upper_median(&finite)
}

/// The mean of `v`, summed in the order given (0 when `v` is empty).
pub fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// (least, largest) of `v`: the first and the last of `v` sorted; NaN when `v` is empty.
pub fn range(v: &[f64]) -> (f64, f64) {
    let s = sorted(v);
    match (s.first(), s.last()) {
        (Some(&lo), Some(&hi)) => (lo, hi),
        _ => (f64::NAN, f64::NAN),
    }
}

/// The spread of `v`: (largest − least) / [`median`].
pub fn spread(v: &[f64]) -> f64 {
    let (lo, hi) = range(v);
    (hi - lo) / median(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_two_medians_differ_only_for_an_even_count() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(upper_median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
        assert_eq!(upper_median(&[4.0, 1.0, 3.0, 2.0]), 3.0);
        assert!(median(&[]).is_nan() && upper_median(&[]).is_nan());
        assert_eq!(
            finite_upper_median(&[f64::NAN, 1.0, f64::INFINITY, 2.0]),
            2.0
        );
    }

    #[test]
    fn percentile_range_spread_and_mean() {
        let v: Vec<f64> = (0..20).rev().map(f64::from).collect();
        assert_eq!(percentile(&v, 95), 19.0);
        assert_eq!(percentile(&v, 100), 19.0);
        assert_eq!(range(&v), (0.0, 19.0));
        assert_eq!(spread(&[1.0, 2.0, 3.0]), 1.0);
        assert_eq!(mean(&[1.0, 2.0, 6.0]), 3.0);
        assert_eq!(mean(&[]), 0.0);
    }
}
