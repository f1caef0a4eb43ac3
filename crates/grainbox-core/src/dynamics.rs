//! Free flight under gravity and the contact-time primitives every effect shares.
//!
//! All root formulas are cancellation-free, and all of them treat a contact that is
//! already overlapping (from round-off) the same way: approaching means "now" (t = 0),
//! receding means "no event" — so an overlap can never grow.

/// "No event": an infinitely late time.
pub const NEVER: f64 = f64::INFINITY;

/// Position and velocity after a free flight of `dt` seconds under gravity `g` (mm/s²,
/// pointing to −y).
#[inline(always)]
pub fn fly(x: f64, y: f64, vx: f64, vy: f64, g: f64, dt: f64) -> (f64, f64, f64, f64) {
    (x + vx * dt, y + (vy - 0.5 * g * dt) * dt, vx, vy - g * dt)
}

/// Time until a gap `h(t) = h0 + vn·t + an·t²/2` first closes from above (h → 0 while
/// decreasing). `h0` is clamped at 0: an overlapping, approaching contact returns 0, an
/// overlapping one that moves apart waits until the acceleration brings it back.
///
/// Used for plane walls (gap = distance − σ/2, `an` = gravity along the wall normal) and
/// for cell boundaries.
#[inline(always)]
pub fn plane_contact_time(h0: f64, vn: f64, an: f64) -> f64 {
    let h0 = if h0 > 0.0 { h0 } else { 0.0 };
    if an == 0.0 {
        return if vn < 0.0 { h0 / -vn } else { NEVER };
    }
    let disc = vn * vn - 2.0 * an * h0;
    if an > 0.0 {
        // Accelerating away: only an approaching contact with enough speed closes.
        if vn >= 0.0 || disc < 0.0 {
            return NEVER;
        }
        2.0 * h0 / (-vn + disc.sqrt())
    } else if vn < 0.0 {
        // Accelerating towards: always closes; the smaller root without cancellation.
        2.0 * h0 / (-vn + disc.sqrt())
    } else {
        (vn + disc.sqrt()) / -an
    }
}

/// Time until two disks, relative position `(dx, dy)` and relative velocity `(dvx, dvy)`
/// (gravity cancels: the relative motion is straight), reach centre distance `sigma`.
/// Approaching overlapping pairs collide at once (0); receding pairs never.
#[inline(always)]
pub fn pair_contact_time(dx: f64, dy: f64, dvx: f64, dvy: f64, sigma_sq: f64) -> f64 {
    let b = dx * dvx + dy * dvy;
    if b >= 0.0 {
        return NEVER;
    }
    let c = dx * dx + dy * dy - sigma_sq;
    if c <= 0.0 {
        return 0.0;
    }
    let a = dvx * dvx + dvy * dvy;
    let disc = b * b - a * c;
    if disc < 0.0 {
        return NEVER;
    }
    c / (-b + disc.sqrt())
}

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

/// The times t ≥ 0 at which p(t) = p0 + v·t − g·t²/2 (g ≥ 0: a parabola opening
/// downwards, or a line) lies in [lo, hi]: at most two intervals, in order (`None` for
/// none). Analytic and cancellation-free, so that a root search can skip the flight
/// outside a band (the piston's stroke, a neighbour's reach).
pub fn band_intervals(p0: f64, v: f64, g: f64, lo: f64, hi: f64) -> [Option<(f64, f64)>; 2] {
    intervals_between(|level| at_least(p0, v, g, level), lo, hi)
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

/// {t ≥ 0: p0 + v·t − g·t²/2 ≥ level} as a closed interval (its end may be ∞), if not
/// empty.
fn at_least(p0: f64, v: f64, g: f64, level: f64) -> Option<(f64, f64)> {
    let c = p0 - level;
    let (lo, hi) = if g == 0.0 {
        if v > 0.0 {
            (-c / v, NEVER)
        } else if v < 0.0 {
            (f64::NEG_INFINITY, -c / v)
        } else if c >= 0.0 {
            (f64::NEG_INFINITY, NEVER)
        } else {
            return None;
        }
    } else {
        // −g/2·t² + v·t + c = 0: roots q/(g/2)·½ and −2c/q with q = v ± √(v² + 2gc).
        let disc = v * v + 2.0 * g * c;
        if disc < 0.0 {
            return None;
        }
        let q = v + v.signum() * disc.sqrt();
        let q = if q == 0.0 { disc.sqrt() } else { q };
        let (r1, r2) = (q / g, -2.0 * c / q);
        (r1.min(r2), r1.max(r2))
    };
    let lo = lo.max(0.0);
    (hi >= lo).then_some((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn falling_disk_hits_floor_when_the_parabola_says() {
        // h0 = 10 mm above, at rest, g = 9810: t = sqrt(2 h / g).
        let t = plane_contact_time(10.0, 0.0, -9810.0);
        assert!((t - (2.0 * 10.0 / 9810.0f64).sqrt()).abs() < 1e-15);
        // Thrown up at 100 mm/s from contact: back after 2v/g.
        let t = plane_contact_time(0.0, 100.0, -9810.0);
        assert!((t - 200.0 / 9810.0).abs() < 1e-15);
    }

    #[test]
    fn top_wall_is_reached_only_with_enough_speed() {
        // 10 mm below the top, g pulls away: needs v² > 2 g h.
        assert_eq!(plane_contact_time(10.0, -100.0, 9810.0), NEVER);
        let t = plane_contact_time(10.0, -1000.0, 9810.0);
        let h = |t: f64| 10.0 - 1000.0 * t + 0.5 * 9810.0 * t * t;
        assert!(h(t).abs() < 1e-12);
    }

    #[test]
    fn overlaps_never_grow() {
        // Overlapping and approaching: now.
        assert_eq!(pair_contact_time(0.999, 0.0, -1.0, 0.0, 1.0), 0.0);
        // Overlapping and receding: never.
        assert_eq!(pair_contact_time(0.999, 0.0, 1.0, 0.0, 1.0), NEVER);
        assert_eq!(plane_contact_time(-1e-12, 1.0, 0.0), NEVER);
        assert_eq!(plane_contact_time(-1e-12, -1.0, 0.0), 0.0);
    }

    #[test]
    fn grazing_pair_roots_are_accurate() {
        // Impact parameter 1 − 1e-9: a grazing contact still found, no cancellation.
        let b = 1.0 - 1e-9;
        let t = pair_contact_time(-10.0, b, 1.0, 0.0, 1.0);
        assert!(t.is_finite());
        let (dx, dy) = (-10.0 + t, b);
        assert!((dx * dx + dy * dy - 1.0).abs() < 1e-12);
        // Missing by a hair: no event.
        assert_eq!(pair_contact_time(-10.0, 1.0 + 1e-9, 1.0, 0.0, 1.0), NEVER);
    }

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

    #[test]
    fn band_intervals_cut_out_the_flight_above() {
        // Thrown up at 10 mm/s from p = 0 under g = 10: above 1 for t in (0.1127, 1.8873),
        // back below −1 after 2.0954.
        let [a, b] = band_intervals(0.0, 10.0, 10.0, -1.0, 1.0);
        let (a, b) = (a.expect("first"), b.expect("second"));
        let root = |l: f64| (10.0 - (100.0f64 - 20.0 * l).sqrt()) / 10.0;
        assert_eq!(a.0, 0.0);
        assert!((a.1 - root(1.0)).abs() < 1e-15, "{a:?}");
        assert!((b.0 - (2.0 - root(1.0))).abs() < 1e-14, "{b:?}");
        assert!((b.1 - (1.0 + (1.0f64 + 0.2).sqrt())).abs() < 1e-14, "{b:?}");
        // Starting above the band: one interval from the fall through hi.
        let [a, b] = band_intervals(5.0, 0.0, 10.0, -1.0, 1.0);
        let a = a.expect("one");
        assert!(
            (a.0 - (0.8f64).sqrt()).abs() < 1e-15 && b.is_none(),
            "{a:?}"
        );
        // Lines: rising out of the band, and at rest inside it forever.
        assert_eq!(
            band_intervals(0.5, 1.0, 0.0, -1.0, 1.0),
            [Some((0.0, 0.5)), None]
        );
        assert_eq!(
            band_intervals(0.5, 0.0, 0.0, -1.0, 1.0),
            [Some((0.0, NEVER)), None]
        );
        assert_eq!(band_intervals(2.0, 1.0, 0.0, -1.0, 1.0), [None, None]);
    }
}
