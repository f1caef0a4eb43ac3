//! The contact searches every effect shares: "no event" ([`NEVER`]), the bounded root
//! finder that never skips a first root ([`first_root_bounded`]), and the cut of a path
//! into the times it spends inside a band ([`intervals_between`]). The flights themselves,
//! and their closed-form contact times, are in [`crate::flight`].
//!
//! Every search treats a contact that is already overlapping (from round-off) the same
//! way: approaching means "now" (t = 0), receding means "no event" — so an overlap can
//! never grow.

/// "No event": an infinitely late time.
pub const NEVER: f64 = f64::INFINITY;

/// A gap function's value and first two derivatives at one time: (h, h′, h″).
pub type Gap = (f64, f64, f64);

/// Whether a gap (h, h′, h″) with h″ ≥ −`curvature` closes now, as [`first_root_bounded`]
/// judges it: it touches (h ≤ `tolerance`) and either approaches (h′ < 0) or is pressed
/// shut (h″ < 0 and h′ too small to open it by more than the bend closes it over the
/// search's shortest step: a disk sliding along a support that gravity presses it onto).
#[inline]
pub fn closes((h, slope, bend): Gap, curvature: f64, tolerance: f64) -> bool {
    h <= tolerance
        && (slope < 0.0 || (bend < 0.0 && slope < -0.5 * bend * min_step(curvature, tolerance)))
}

/// The shortest step of [`first_root_bounded`], s: over it a gap can fall by at most the
/// tolerance.
#[inline]
fn min_step(curvature: f64, tolerance: f64) -> f64 {
    (2.0 * tolerance / curvature.max(1e-300)).sqrt()
}

/// What [`first_root_bounded`] found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Found {
    /// The gap closes at this time ([`closes`]).
    Root(f64),
    /// The gap stays open over the whole span.
    Clear,
    /// The step budget ran out at this time, before any root: a safe time to look again
    /// from (the gap is still open there).
    Budget(f64),
}

/// The first time in `span` at which a gap `h` closes, for a gap whose second derivative
/// is bounded below (h″ ≥ −`curvature`), by conservative advancement: each step goes to
/// the earliest time the bound allows a root, so no root is ever skipped (near a root the
/// steps become Newton steps from the left). A gap that touches (h ≤ `tolerance`) but
/// opens is stepped over by at least √(2·tolerance/curvature), over which it can fall by
/// at most the tolerance: no closing deeper than the tolerance is missed, and a gap
/// pressed shut is a root ([`closes`]), so an overlap never deepens step by step.
/// Each step costs one unit of `budget`; when it runs out the search stops with
/// [`Found::Budget`], never with a time that is not a root.
///
/// `gap(t)` returns `(h, h′, h″)` at time t.
pub fn first_root_bounded(
    mut gap: impl FnMut(f64) -> Gap,
    curvature: f64,
    span: (f64, f64),
    tolerance: f64,
    budget: &mut u32,
) -> Found {
    let m = curvature.max(1e-300);
    let min_step = min_step(m, tolerance);
    let (mut t, end) = span;
    loop {
        let (h, slope, bend) = gap(t);
        if !(h.is_finite() && slope.is_finite()) {
            return Found::Clear;
        }
        if closes((h, slope, bend), m, tolerance) {
            return Found::Root(t);
        }
        // The lower bound h + slope·s − m s²/2 first reaches 0 at s (a touching gap that
        // opens counts as h = 0).
        let hp = h.max(0.0);
        let disc = slope * slope + 2.0 * m * hp;
        let mut step = if slope < 0.0 {
            2.0 * hp / (-slope + disc.sqrt())
        } else {
            (slope + disc.sqrt()) / m
        };
        if h <= tolerance {
            step = step.max(min_step);
        }
        t += step;
        if t > end {
            return Found::Clear;
        }
        if *budget == 0 {
            return Found::Budget(t);
        }
        *budget -= 1;
    }
}

/// The times t ≥ 0 at which a path p(t) lies in [lo, hi], given `at_least(level)`: the
/// set {t ≥ 0: p ≥ level} as one closed interval (a path that rises at most once and
/// then falls: a parabola, or a flight under drag), `None` when empty.
#[inline]
pub fn intervals_between(
    at_least: impl Fn(f64) -> Option<(f64, f64)>,
    lo: f64,
    hi: f64,
) -> [Option<(f64, f64)>; 2] {
    // {t ≥ 0: p ≥ lo} is one interval (p is unimodal); {p > hi} is one open interval
    // inside it, cut out.
    let Some((a, b)) = at_least(lo) else {
        return [None, None];
    };
    match at_least(hi) {
        Some((c, d)) if d > c => {
            let first = (c > a).then_some((a, c.min(b)));
            let second = (d < b).then_some((d.max(a), b));
            match first {
                Some(f) => [Some(f), second],
                None => [second, None],
            }
        }
        _ => [Some((a, b)), None],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounded_root_finder_never_skips_the_first_root() {
        // h(t) = cos(t) + 0.5 has its first root at 2π/3 and a second at 4π/3.
        let gap = |t: f64| (t.cos() + 0.5, -t.sin(), -t.cos());
        let found = first_root_bounded(gap, 1.0, (0.0, 10.0), 1e-13, &mut 1000);
        let Found::Root(t) = found else {
            panic!("{found:?}")
        };
        assert!((t - 2.0 * std::f64::consts::PI / 3.0).abs() < 1e-9, "{t}");
        // A grazing miss: h(t) = (t − 1)² + 1e-6 never reaches 0.
        let gap = |t: f64| ((t - 1.0).powi(2) + 1e-6, 2.0 * (t - 1.0), 2.0);
        let found = first_root_bounded(gap, 2.0, (0.0, 3.0), 1e-13, &mut 1000);
        assert_eq!(found, Found::Clear);
        // Out of budget: a time before the root, never a time past it.
        let gap = |t: f64| (t.cos() + 0.5, -t.sin(), -t.cos());
        let found = first_root_bounded(gap, 1.0, (0.0, 10.0), 1e-13, &mut 2);
        let Found::Budget(t) = found else {
            panic!("{found:?}")
        };
        assert!(t < 2.0 * std::f64::consts::PI / 3.0, "{t}");
    }

    #[test]
    fn touching_gap_that_opens_is_stepped_over() {
        // Touching, at rest, pushed open (h″ > 0): no root at 0, and the search moves on.
        let gap = |t: f64| (t * t, 2.0 * t, 2.0);
        assert_eq!(
            first_root_bounded(gap, 2.0, (0.0, 1.0), 1e-10, &mut 100),
            Found::Clear
        );
        // Touching, at rest, pressed shut (h″ < 0): a root at once.
        let gap = |t: f64| (-t * t, -2.0 * t, -2.0);
        assert_eq!(
            first_root_bounded(gap, 2.0, (0.0, 1.0), 1e-10, &mut 100),
            Found::Root(0.0)
        );
    }
}
