//! The flight under gravity alone: a parabola (a straight line at g = 0), and its contact
//! times. All root formulas are cancellation-free, and all of them treat a contact that is
//! already overlapping (from round-off) the same way: approaching means "now" (t = 0),
//! receding means "no event" — so an overlap can never grow.
//!
//! This is the hot path of every scene without exact friction: [`super::Flight`] calls it
//! behind one predictable branch, and everything here is inlined.

use super::pairs::{NeighbourFlight, PairClock};
use crate::disk::{CellSide, Disk, EventKind, NextEvent};
use crate::dynamics::{NEVER, intervals_between};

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
    let c = dx * dx + dy * dy - sigma_sq;
    let a = dvx * dvx + dvy * dvy;
    let disc = b * b - a * c;
    // One branch, on the outcome that is rare in a pair scan (approaching, and meeting),
    // not one on approaching alone, which is a coin toss per neighbour. An overlapping
    // pair (c ≤ 0) that approaches has disc ≥ b² > 0, and its root c/(…) ≤ 0 clamps to 0.
    if (b < 0.0) & (disc >= 0.0) {
        (c / (-b + disc.sqrt())).max(0.0)
    } else {
        NEVER
    }
}

/// Time (s) until a disk `d` in flight under gravity `g` (mm/s²) leaves the cell spanning
/// `xs` × `ys` (mm; infinite ends are never crossed), and through which side.
#[inline(always)]
pub fn cell_exit(
    d: &Disk,
    g: f64,
    (x_lo, x_hi): (f64, f64),
    (y_lo, y_hi): (f64, f64),
) -> (f64, CellSide) {
    // The side edge ahead, by a select rather than a branch (the sign of vx is random): an
    // infinite edge gives an infinite time (its sign is vx's), and vx = 0 none.
    let right = d.vx > 0.0;
    let edge = std::hint::select_unpredictable(right, x_hi, x_lo);
    let t = ((edge - d.x) / d.vx).max(0.0);
    let mut best = if d.vx == 0.0 { NEVER } else { t };
    let mut side = match (best < NEVER, right) {
        (false, _) => CellSide::Up,
        (true, true) => CellSide::Right,
        (true, false) => CellSide::Left,
    };
    if g > 0.0 {
        // Gravity pulls down: a disk moving up that reaches the top edge does so before its
        // apex (t ≤ vy/g), long before it could fall back to the bottom edge (t ≥ 2·vy/g),
        // so the bottom is solved only when the top is out of reach. The same comparisons
        // as below, one square root fewer.
        if d.vy > 0.0 && y_hi < f64::INFINITY {
            let t = plane_contact_time(y_hi - d.y, -d.vy, g);
            if t < NEVER {
                return if t < best {
                    (t, CellSide::Up)
                } else {
                    (best, side)
                };
            }
        }
        if y_lo > f64::NEG_INFINITY {
            let t = plane_contact_time(d.y - y_lo, d.vy, -g);
            if t < best {
                best = t;
                side = CellSide::Down;
            }
        }
        return (best, side);
    }
    if y_hi < f64::INFINITY {
        let t = plane_contact_time(y_hi - d.y, -d.vy, g);
        if t < best {
            best = t;
            side = CellSide::Up;
        }
    }
    if y_lo > f64::NEG_INFINITY {
        let t = plane_contact_time(d.y - y_lo, d.vy, -g);
        if t < best {
            best = t;
            side = CellSide::Down;
        }
    }
    (best, side)
}

/// Neighbours of a pair search on parabolas under gravity `g` (mm/s²), flown to local
/// time `now` (s); their roots are compared in time itself.
#[derive(Clone, Copy, Debug)]
pub struct Parabolas {
    /// Gravity along −y, mm/s².
    pub g: f64,
    /// The time the neighbours are flown to, local s.
    pub now: f64,
}

impl NeighbourFlight for Parabolas {
    #[inline(always)]
    fn fly(&mut self, _j: usize, o: &Disk) -> (f64, f64, f64, f64) {
        fly(o.x, o.y, o.vx, o.vy, self.g, self.now - o.t)
    }
}

/// Pair roots compared in time from local time `now` (s): each better root is the disk's
/// event at once.
#[derive(Clone, Copy, Debug)]
pub struct InTime {
    /// The time of the search, local s.
    pub now: f64,
}

impl PairClock for InTime {
    #[inline(always)]
    fn reading(&self, dt: f64) -> f64 {
        dt
    }

    #[inline(always)]
    fn hit(&mut self, e: &mut NextEvent, reading: f64, j: u32, count: u32) {
        e.t = self.now + reading;
        e.kind = EventKind::Pair;
        e.partner = j;
        e.partner_count = count;
    }

    #[inline(always)]
    fn finish(&mut self, _e: &mut NextEvent, _reading: f64) {}
}

/// The times t ≥ 0 at which p(t) = p0 + v·t − g·t²/2 (g ≥ 0: a parabola opening
/// downwards, or a line) lies in [lo, hi]: at most two intervals, in order (`None` for
/// none). Analytic and cancellation-free, so that a root search can skip the flight
/// outside a band (the piston's stroke, a neighbour's reach).
pub fn band_intervals(p0: f64, v: f64, g: f64, lo: f64, hi: f64) -> [Option<(f64, f64)>; 2] {
    intervals_between(|level| at_least(p0, v, g, level), lo, hi)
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
