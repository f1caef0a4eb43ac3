//! Free flight under gravity and linear drag, dv/dt = −g·ŷ − γ·v (rolling friction of a
//! bead on the plate), in closed form, and the contact times it needs.
//!
//! With τ(t) = (1 − e^(−γt))/γ and φ(t) = (t − τ)/γ, a disk starting at (x, y) with
//! velocity (vx, vy) is at
//!
//! x(t) = x + vx·τ,  y(t) = y + vy·τ − g·φ,  v(t) = v·e^(−γt) − g·τ·ŷ,
//!
//! which is the parabola when γ → 0 (τ → t, φ → t²/2). Two disks under the same drag and
//! gravity move relative to each other on a straight line in τ, so their contact is the
//! root of the frictionless quadratic in τ, mapped back to t ([`t_of_tau`]); it happens
//! only if that τ is below 1/γ (the disks stop before). A gap to a plane,
//! h(t) = h0 + vn·τ + an·φ (an: gravity along the plane's normal), has
//! h″ = (an − γ·vn)·e^(−γt): one sign for the whole flight, and a bound that only
//! shrinks with time. [`gap_time`] finds its first root by conservative advancement on
//! that bound: Newton steps from the left that never pass the root. A cell's horizontal
//! edges are cheaper in τ ([`rise_tau`], [`fall_tau`]), where φ(τ) is a series with
//! positive terms, bounded by τ²/2 and τ²/(2(1 − γτ)).
//!
//! Small γt would lose digits in the differences above, so τ, φ and the integrals of
//! [`crate::observables`] are evaluated as t^k times a function of z = γt, by its Taylor
//! series below z = 1.

use super::Flight;
use super::pairs::{NeighbourFlight, PairClock};
use crate::disk::{CellSide, Disk, EventKind, NextEvent};
use crate::dynamics::NEVER;

/// (1 − e^(−z))/z, accurate for every z ≥ 0 (1 at z = 0).
#[inline]
pub fn e1(z: f64) -> f64 {
    if z == 0.0 { 1.0 } else { -libm::expm1(-z) / z }
}

/// Terms of the Taylor series below: enough for 1e-17 at z < 1 (they fall faster than
/// 2^k/k!).
const TERMS: usize = 22;

/// The series' coefficients c_k of (−z)^k, k = 0..[`TERMS`]: `kind` 0 for [`e2`]
/// (1/(k+2)!), 1 for [`e_tau_e`] ((2^(k+1) − 1)/(k+2)!), 2 for [`e_tau2`]
/// ((2^(k+2) − 2)/(k+3)!), 3 for [`e_phi`] (1/(k+3)!).
const fn coefficients(kind: u8) -> [f64; TERMS] {
    let mut c = [0.0; TERMS];
    let mut k = 0;
    while k < TERMS {
        let shift = if kind >= 2 { 3 } else { 2 };
        let mut f = 1.0;
        let mut n = 2;
        while n <= k + shift {
            f /= n as f64;
            n += 1;
        }
        let two = (1u64 << (k + if kind == 2 { 2 } else { 1 })) as f64;
        c[k] = match kind {
            0 | 3 => f,
            1 => (two - 1.0) * f,
            _ => (two - 2.0) * f,
        };
        k += 1;
    }
    c
}

const C_E2: [f64; TERMS] = coefficients(0);
const C_TAU_E: [f64; TERMS] = coefficients(1);
const C_TAU2: [f64; TERMS] = coefficients(2);
const C_PHI: [f64; TERMS] = coefficients(3);

/// Σ_k c_k·(−z)^k by Horner, 0 ≤ z < 1, with as many terms as z needs.
#[inline]
fn series(z: f64, c: &[f64; TERMS]) -> f64 {
    let n = if z < 1e-3 {
        6
    } else if z < 0.03 {
        10
    } else if z < 0.2 {
        14
    } else {
        TERMS
    };
    let mut sum = 0.0;
    for k in (0..n).rev() {
        sum = sum * -z + c[k];
    }
    sum
}

/// (z − 1 + e^(−z))/z²: φ(t) = t²·e2(γt) (½ at z = 0).
#[inline]
pub fn e2(z: f64) -> f64 {
    if z < 1.0 {
        series(z, &C_E2)
    } else {
        (z - 1.0 + libm::exp(-z)) / (z * z)
    }
}

/// (e1(z) − e1(2z))/z: ∫₀ᵗ τ·e^(−γs) ds = t²·e_tau_e(γt) (½ at z = 0).
#[inline]
pub fn e_tau_e(z: f64) -> f64 {
    if z < 1.0 {
        series(z, &C_TAU_E)
    } else {
        (e1(z) - e1(2.0 * z)) / z
    }
}

/// (z − 3/2 + 2e^(−z) − e^(−2z)/2)/z³: ∫₀ᵗ τ² ds = t³·e_tau2(γt) (⅓ at z = 0).
#[inline]
pub fn e_tau2(z: f64) -> f64 {
    if z < 1.0 {
        series(z, &C_TAU2)
    } else {
        (z - 1.5 + 2.0 * libm::exp(-z) - 0.5 * libm::exp(-2.0 * z)) / (z * z * z)
    }
}

/// (z²/2 − z + 1 − e^(−z))/z³: ∫₀ᵗ φ ds = t³·e_phi(γt) (⅙ at z = 0).
#[inline]
pub fn e_phi(z: f64) -> f64 {
    if z < 1.0 {
        series(z, &C_PHI)
    } else {
        (0.5 * z * z - z + 1.0 - libm::exp(-z)) / (z * z * z)
    }
}

/// (e^(−z), e1(z), e2(z)) at once: below z = 1 from the series of e2 alone
/// (e1 = 1 − z·e2, e^(−z) = 1 − z·e1: no transcendental function, no cancellation), above
/// from exp.
#[inline(always)]
pub fn factors(z: f64) -> (f64, f64, f64) {
    crate::evals::count_eval!(crate::evals::Eval::Drag);
    if z < 1.0 {
        let f2 = series(z, &C_E2);
        let f1 = 1.0 - z * f2;
        (1.0 - z * f1, f1, f2)
    } else {
        let e = libm::exp(-z);
        ((e), (1.0 - e) / z, (z - 1.0 + e) / (z * z))
    }
}

/// τ(t) = (1 − e^(−γt))/γ, s.
#[inline]
pub fn tau(gamma: f64, t: f64) -> f64 {
    t * e1(gamma * t)
}

/// The time t (s) at which τ(t) = `tau`: −ln(1 − γτ)/γ, or [`NEVER`] when γτ ≥ 1 (the
/// flight stops short of it).
#[inline]
pub fn t_of_tau(gamma: f64, tau: f64) -> f64 {
    let u = gamma * tau;
    if u >= 1.0 || tau == NEVER {
        NEVER
    } else if u == 0.0 {
        tau
    } else {
        tau * (-libm::log1p(-u) / u)
    }
}

/// Position and velocity after a flight of `dt` s under gravity `g` (mm/s², along −y) and
/// drag `gamma` (1/s > 0).
#[inline]
pub fn fly(x: f64, y: f64, vx: f64, vy: f64, g: f64, gamma: f64, dt: f64) -> (f64, f64, f64, f64) {
    let (e, f1, f2) = factors(gamma * dt);
    fly_by(x, y, vx, vy, g, (e, dt * f1, dt * dt * f2))
}

/// Position and velocity after a flight whose factors (e^(−γt), τ s, φ s²) are known:
/// [`fly`]'s last step, shared with neighbours flown on a common decay clock.
#[inline(always)]
pub fn fly_by(
    x: f64,
    y: f64,
    vx: f64,
    vy: f64,
    g: f64,
    (e, tau, phi): (f64, f64, f64),
) -> (f64, f64, f64, f64) {
    (
        x + vx * tau,
        y + vy * tau - g * phi,
        vx * e,
        vy * e - g * tau,
    )
}

/// Position, velocity and acceleration along one axis after `s` s, starting at `p` with
/// velocity `v`, under a constant acceleration `a` and drag `gamma`: (p, v, a) at s.
#[inline]
pub fn motion(p: f64, v: f64, a: f64, gamma: f64, s: f64) -> (f64, f64, f64) {
    let (e, f1, f2) = factors(gamma * s);
    let tau = s * f1;
    let vs = v * e + a * tau;
    (p + v * tau + a * s * s * f2, vs, a - gamma * vs)
}

/// Time (s) until the gap h(t) = h0 + vn·τ + an·φ first closes from above, under drag
/// `gamma` > 0: the drag counterpart of [`super::parabola::plane_contact_time`], with the
/// same conventions (h0 is clamped at 0; a touching gap that approaches, or is pressed
/// shut at rest, closes now; one that opens waits for the next closing).
pub fn gap_time(h0: f64, vn: f64, an: f64, gamma: f64) -> f64 {
    let h0 = h0.max(0.0);
    if an == 0.0 {
        return if vn < 0.0 {
            t_of_tau(gamma, h0 / -vn)
        } else {
            NEVER
        };
    }
    if vn >= 0.0 && an > 0.0 {
        // Moving away and pulled away: h′ = vn·e + an·τ ≥ 0 for ever.
        return NEVER;
    }
    let mut end = NEVER;
    if an > 0.0 {
        // vn < 0, pulled away: the gap is least where h′ = 0, at e^(−γt) = an/(an − γvn).
        let s_min = libm::log1p(-gamma * vn / an) / gamma;
        let (h_min, _, _) = motion(h0, vn, an, gamma, s_min);
        if h_min > 0.0 {
            return NEVER;
        }
        end = s_min;
    }
    let mut s = 0.0;
    for _ in 0..200 {
        // h″ = an − γ·h′ = (an − γ·vn)·e^(−γs).
        let (h, slope, bend) = motion(h0, vn, an, gamma, s);
        if h <= 0.0 && (slope < 0.0 || (slope == 0.0 && bend < 0.0)) {
            return s;
        }
        // h(s + u) ≥ h + slope·u − m·u²/2 for every u ≥ 0: |h″| only shrinks.
        let m = (-bend).max(0.0);
        let hp = h.max(0.0);
        let disc = slope * slope + 2.0 * m * hp;
        let step = if slope < 0.0 {
            2.0 * hp / (-slope + disc.sqrt())
        } else if m > 0.0 {
            (slope + disc.sqrt()) / m
        } else {
            return NEVER;
        };
        let next = s + step;
        if next == s || next > end {
            return next.min(end);
        }
        s = next;
    }
    s
}

/// φ as a function of τ: φ(τ) = (−ln(1 − γτ) − γτ)/γ² = τ²·Σ (γτ)^k/(k+2) (s²), by
/// its series below γτ = 0.05 (13 terms: 1e-17), where the logarithm would lose digits.
#[inline]
pub fn phi_of_tau(gamma: f64, tau: f64) -> f64 {
    const K: [f64; 13] = {
        let mut c = [0.0; 13];
        let mut k = 0;
        while k < 13 {
            c[k] = 1.0 / (k as f64 + 2.0);
            k += 1;
        }
        c
    };
    let z = gamma * tau;
    if z < 0.05 {
        let mut s = K[12];
        let mut k = 12;
        while k > 0 {
            k -= 1;
            s = K[k] + z * s;
        }
        tau * tau * s
    } else {
        (-libm::log1p(-z) - z) / (gamma * gamma)
    }
}

/// The first τ ≤ `tau_max` at which a height y(τ) = y0 + v·τ − g·φ(τ) (g ≥ 0, v > 0)
/// rises by `rise` > 0 mm, or [`NEVER`]: a cell's upper edge in τ. Below the apex the
/// gap is convex in τ (its second derivative is g/(1 − γτ)²), so Newton's steps from the
/// parabola's root (an earlier one: φ ≥ τ²/2) approach the root from below and never
/// pass it.
pub fn rise_tau(rise: f64, v: f64, g: f64, gamma: f64, tau_max: f64) -> f64 {
    let rise = rise.max(0.0);
    if g == 0.0 {
        let t = rise / v;
        return if t <= tau_max { t } else { NEVER };
    }
    let disc = v * v - 2.0 * g * rise;
    if disc < 0.0 {
        return NEVER;
    }
    let mut t = 2.0 * rise / (v + disc.sqrt());
    for _ in 0..60 {
        if t > tau_max {
            return NEVER;
        }
        let gap = rise - v * t + g * phi_of_tau(gamma, t);
        if gap <= 0.0 {
            return t;
        }
        let slope = g * t / (1.0 - gamma * t) - v;
        if slope >= 0.0 {
            // Past the apex with the gap still open: never reached.
            return NEVER;
        }
        let next = t - gap / slope;
        if next <= t {
            return t;
        }
        t = next;
    }
    t
}

/// The first τ ≤ `tau_max` at which a height y(τ) = y0 + v·τ − g·φ(τ) (g ≥ 0) falls by
/// `fall` ≥ 0 mm, or [`NEVER`]: a cell's lower edge in τ. The gap is concave in τ, so
/// Newton's steps from a point past the root (the parabola's, a later one) approach it
/// from above, to rounding. Falls long in γτ (≥ 1/2) go to [`gap_time`] in t.
pub fn fall_tau(fall: f64, v: f64, g: f64, gamma: f64, tau_max: f64) -> f64 {
    let fall = fall.max(0.0);
    if g == 0.0 {
        let t = if v < 0.0 { fall / -v } else { NEVER };
        return if t <= tau_max { t } else { NEVER };
    }
    if fall == 0.0 && v <= 0.0 {
        return 0.0;
    }
    let late = (v + (v * v + 2.0 * g * fall).sqrt()) / g;
    let mut t = late.min(tau_max);
    if gamma * t >= 0.5 {
        let t = gap_time(fall, v, -g, gamma);
        let tau_fall = if t < NEVER { tau(gamma, t) } else { NEVER };
        return if tau_fall <= tau_max { tau_fall } else { NEVER };
    }
    let gap = |t: f64| fall + v * t - g * phi_of_tau(gamma, t);
    let mut h = gap(t);
    if h > 0.0 {
        // Still above at τ_max (then above all along: the gap is least at an end).
        return NEVER;
    }
    for _ in 0..60 {
        let slope = v - g * t / (1.0 - gamma * t);
        if h == 0.0 || slope >= 0.0 {
            return t;
        }
        let next = t - h / slope;
        if next >= t {
            return t;
        }
        t = next;
        h = gap(t);
    }
    t
}

/// Time (s) until a disk `d` in flight under gravity `g` (mm/s²) and drag `gamma` (1/s > 0)
/// leaves the cell spanning `xs` × `ys` (mm; infinite ends are never crossed), and through
/// which side: the parabola's [`super::parabola::cell_exit`] in τ, where x is linear (one
/// logarithm maps the earliest edge back to time). The height rises to one apex, then
/// falls; a horizontal edge is searched for only if the parabolas that bound the height in
/// τ (y0 + v·τ − g·τ²/2 above it, y0 + v·τ − g·τ²/(2(1 − γτ)) below) say it can be reached
/// before the vertical one ([`rise_tau`], [`fall_tau`]).
pub fn cell_exit(
    d: &Disk,
    g: f64,
    gamma: f64,
    (x_lo, x_hi): (f64, f64),
    (y_lo, y_hi): (f64, f64),
) -> (f64, CellSide) {
    // τ never reaches 1/γ (the disk stops short of it).
    let mut best = 1.0 / gamma;
    let mut side = CellSide::Up;
    if d.vx > 0.0 && x_hi < f64::INFINITY {
        best = best.min((x_hi - d.x).max(0.0) / d.vx);
        side = CellSide::Right;
    } else if d.vx < 0.0 && x_lo > f64::NEG_INFINITY {
        best = best.min((d.x - x_lo).max(0.0) / -d.vx);
        side = CellSide::Left;
    }
    if y_hi < f64::INFINITY && d.vy > 0.0 {
        // The highest point before `best`: the apex (v_y = 0 at τ = v_y/(γ·v_y + g)).
        let top = (d.vy / (gamma * d.vy + g)).min(best);
        if d.y + top * (d.vy - 0.5 * g * top) >= y_hi {
            let t = rise_tau(y_hi - d.y, d.vy, g, gamma, best);
            if t < best {
                best = t;
                side = CellSide::Up;
            }
        }
    }
    if y_lo > f64::NEG_INFINITY {
        // The lowest point before `best` is at one of its ends.
        let u = gamma * best;
        let low = if u < 1.0 {
            d.y + best * (d.vy - 0.5 * g * best / (1.0 - u))
        } else {
            f64::NEG_INFINITY
        };
        if low <= y_lo {
            let t = fall_tau(d.y - y_lo, d.vy, g, gamma, best);
            if t < best {
                best = t;
                side = CellSide::Down;
            }
        }
    }
    (t_of_tau(gamma, best), side)
}

/// Pair roots compared in τ under drag `gamma` (1/s) from local time `now` (s): the
/// earliest is mapped back to time once, at the end (roots at τ ≥ 1/γ are never reached:
/// the disks stop first).
#[derive(Clone, Copy, Debug)]
pub struct InTau {
    gamma: f64,
    now: f64,
    /// The partner of the earliest root so far and its collision count.
    found: Option<(u32, u32)>,
}

impl InTau {
    /// The clock of a search at local time `now` under drag `gamma`.
    #[inline(always)]
    pub fn new(gamma: f64, now: f64) -> Self {
        Self {
            gamma,
            now,
            found: None,
        }
    }
}

impl PairClock for InTau {
    #[inline(always)]
    fn reading(&self, dt: f64) -> f64 {
        if dt < NEVER {
            tau(self.gamma, dt).min(1.0 / self.gamma)
        } else {
            1.0 / self.gamma
        }
    }

    #[inline(always)]
    fn hit(&mut self, _e: &mut NextEvent, _reading: f64, j: u32, count: u32) {
        self.found = Some((j, count));
    }

    #[inline(always)]
    fn finish(&mut self, e: &mut NextEvent, reading: f64) {
        if let Some((j, count)) = self.found {
            let t = self.now + t_of_tau(self.gamma, reading);
            if t < e.t {
                e.t = t;
                e.kind = EventKind::Pair;
                e.partner = j;
                e.partner_count = count;
            }
        }
    }
}

/// Neighbours of a pair search under drag, each flown to local time `now` (s) by the
/// series ([`fly`]): for drags too weak for the shared decay clock
/// ([`super::decay_clock::DecayClock::usable`]).
#[derive(Clone, Copy, Debug)]
pub struct DragSeries {
    /// The flight law (γ > 0).
    pub flight: Flight,
    /// The time the neighbours are flown to, local s.
    pub now: f64,
}

impl NeighbourFlight for DragSeries {
    #[inline(always)]
    fn fly(&mut self, _j: usize, o: &Disk) -> (f64, f64, f64, f64) {
        let Flight { g, gamma } = self.flight;
        fly(o.x, o.y, o.vx, o.vy, g, gamma, self.now - o.t)
    }
}

/// {t ≥ 0: p(t) ≥ `level`} for p(t) = p0 + v·τ − g·φ (g ≥ 0), as a closed interval (its end
/// may be ∞), if not empty: the drag counterpart of the parabola's.
pub fn at_least(p0: f64, v: f64, g: f64, gamma: f64, level: f64) -> Option<(f64, f64)> {
    let start = if p0 >= level {
        0.0
    } else {
        // Rising to the level: the gap level − p closes.
        let t = gap_time(level - p0, -v, g, gamma);
        if t == NEVER {
            return None;
        }
        t
    };
    let (_, v_start, _) = motion(p0, v, -g, gamma, start);
    let gap = if start == 0.0 { p0 - level } else { 0.0 };
    let fall = gap_time(gap, v_start, -g, gamma);
    Some((start, start + fall))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The functions of z against their direct formulas where those are accurate, and
    /// against their limits at z → 0.
    #[test]
    fn series_match_the_closed_forms() {
        for z in [0.3f64, 0.7, 0.999, 1.0, 1.001] {
            let direct_e2 = (z - 1.0 + (-z).exp()) / (z * z);
            assert!((e2(z) / direct_e2 - 1.0).abs() < 1e-13, "e2({z})");
            let direct = (e1(z) - e1(2.0 * z)) / z;
            assert!((e_tau_e(z) / direct - 1.0).abs() < 1e-13, "e_tau_e({z})");
            let direct = (z - 1.5 + 2.0 * (-z).exp() - 0.5 * (-2.0 * z).exp()) / (z * z * z);
            assert!((e_tau2(z) / direct - 1.0).abs() < 1e-12, "e_tau2({z})");
            let direct = (0.5 * z * z - z + 1.0 - (-z).exp()) / (z * z * z);
            assert!((e_phi(z) / direct - 1.0).abs() < 1e-12, "e_phi({z})");
        }
        assert_eq!(e2(0.0), 0.5);
        assert_eq!(e_tau_e(0.0), 0.5);
        assert!((e_tau2(0.0) - 1.0 / 3.0).abs() < 1e-16);
        assert!((e_phi(0.0) - 1.0 / 6.0).abs() < 1e-16);
        // Integrals by quadrature: ∫₀¹ τ e^(−γs) ds, ∫ τ², ∫ φ at γ = 2.
        let (gamma, t) = (2.0, 1.0);
        let n = 200_000;
        let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
        for k in 0..n {
            let s = (k as f64 + 0.5) / n as f64 * t;
            let ta = tau(gamma, s);
            a += ta * (-gamma * s).exp();
            b += ta * ta;
            c += (s - ta) / gamma;
        }
        let h = t / n as f64;
        assert!((a * h / (t * t * e_tau_e(gamma * t)) - 1.0).abs() < 1e-9);
        assert!((b * h / (t * t * t * e_tau2(gamma * t)) - 1.0).abs() < 1e-9);
        assert!((c * h / (t * t * t * e_phi(gamma * t)) - 1.0).abs() < 1e-9);
    }

    /// A flight under drag satisfies dv/dt = −g ŷ − γ v and dx/dt = v; two half flights
    /// make one whole.
    #[test]
    fn flight_solves_the_equation_of_motion() {
        let (g, gamma) = (700.0, 1.3);
        let (x, y, vx, vy) = (10.0, 20.0, 150.0, 80.0);
        let t = 0.37;
        let eps = 1e-6;
        let at = |s: f64| fly(x, y, vx, vy, g, gamma, s);
        let (a, b) = (at(t - eps), at(t + eps));
        let (_, _, wx, wy) = at(t);
        assert!(((b.0 - a.0) / (2.0 * eps) - wx).abs() < 1e-6);
        assert!(((b.1 - a.1) / (2.0 * eps) - wy).abs() < 1e-6);
        assert!(((b.2 - a.2) / (2.0 * eps) + gamma * wx).abs() < 1e-5);
        assert!(((b.3 - a.3) / (2.0 * eps) + g + gamma * wy).abs() < 1e-5);
        let half = at(t / 2.0);
        let whole = fly(half.0, half.1, half.2, half.3, g, gamma, t / 2.0);
        let full = at(t);
        for (u, v) in [
            (whole.0, full.0),
            (whole.1, full.1),
            (whole.2, full.2),
            (whole.3, full.3),
        ] {
            assert!((u - v).abs() < 1e-12 * (1.0 + v.abs()), "{u} vs {v}");
        }
        // γ → 0: the parabola.
        let p = fly(x, y, vx, vy, g, 1e-12, t);
        let q = crate::flight::parabola::fly(x, y, vx, vy, g, t);
        for (u, v) in [(p.0, q.0), (p.1, q.1), (p.2, q.2), (p.3, q.3)] {
            assert!((u - v).abs() < 1e-9, "{u} vs {v}");
        }
    }

    /// Contact times land on a zero of the gap, are the first zero (a fine scan finds none
    /// earlier), and agree with the parabola's as γ → 0.
    #[test]
    fn gap_time_finds_the_first_closing() {
        let gamma = 2.0;
        let cases = [
            (10.0, -50.0, -700.0),  // falling onto a floor
            (10.0, 100.0, -700.0),  // thrown up, comes back
            (0.0, 100.0, -700.0),   // leaving the floor: back after the hop
            (10.0, -400.0, 700.0),  // towards a ceiling, pulled away: reaches it
            (10.0, -100.0, 700.0),  // … does not
            (10.0, -100.0, 0.0),    // vertical wall: linear in τ
            (10.0, -10.0, 0.0),     // … stops 5 mm short
            (5.0, -3000.0, -100.0), // faster than terminal speed (convex gap)
        ];
        for (h0, vn, an) in cases {
            let t = gap_time(h0, vn, an, gamma);
            // Scan for the first sign change.
            let n = 100_000;
            let mut first = NEVER;
            for k in 1..=n {
                let s = k as f64 * 4.0 / n as f64;
                if motion(h0, vn, an, gamma, s).0 <= 0.0 {
                    first = s;
                    break;
                }
            }
            if first == NEVER {
                assert_eq!(t, NEVER, "{h0} {vn} {an}: found {t}");
                continue;
            }
            assert!(
                (t - first).abs() <= 4.0 / n as f64,
                "{h0} {vn} {an}: {t} vs {first}"
            );
            let (h, _, _) = motion(h0, vn, an, gamma, t);
            assert!(h.abs() < 1e-9, "{h0} {vn} {an}: h = {h}");
        }
        // Pressed shut at rest closes now; touching and opening waits for the fall.
        assert_eq!(gap_time(0.0, 0.0, -700.0, gamma), 0.0);
        assert!(gap_time(0.0, 10.0, -700.0, gamma) > 0.0);
        // γ → 0: the parabola's root.
        let t = gap_time(10.0, 100.0, -700.0, 1e-9);
        let p = crate::flight::parabola::plane_contact_time(10.0, 100.0, -700.0);
        assert!((t / p - 1.0).abs() < 1e-8, "{t} vs {p}");
    }

    #[test]
    fn factors_agree_with_exp() {
        for z in [0.0f64, 1e-6, 5e-4, 0.01, 0.1, 0.5, 0.99, 1.0, 3.0] {
            let (e, f1, f2) = factors(z);
            assert!((e - (-z).exp()).abs() < 2e-16, "e at {z}");
            assert!((f1 / e1(z) - 1.0).abs() < 4e-16, "e1 at {z}");
            assert!((f2 / e2(z) - 1.0).abs() < 4e-16, "e2 at {z}");
        }
    }

    #[test]
    fn tau_maps_back_to_time() {
        for (gamma, t) in [(1.0, 1e-9), (1.0, 0.3), (5.0, 2.0), (1e-3, 1.0)] {
            let back = t_of_tau(gamma, tau(gamma, t));
            assert!((back / t - 1.0).abs() < 1e-12, "{gamma} {t}: {back}");
        }
        assert_eq!(t_of_tau(2.0, 0.5), NEVER);
        assert_eq!(t_of_tau(2.0, NEVER), NEVER);
    }

    #[test]
    fn at_least_brackets_the_flight_above_a_level() {
        let (g, gamma) = (700.0, 1.5);
        // Thrown up from 0 at 200 mm/s: above 5 mm between the two crossings.
        let (a, b) = at_least(0.0, 200.0, g, gamma, 5.0).expect("reaches 5 mm");
        assert!(a > 0.0 && b > a);
        assert!((motion(0.0, 200.0, -g, gamma, a).0 - 5.0).abs() < 1e-9);
        assert!((motion(0.0, 200.0, -g, gamma, b).0 - 5.0).abs() < 1e-9);
        // Never that high.
        assert_eq!(at_least(0.0, 20.0, g, gamma, 5.0), None);
        // Starting above: from now until the fall through it.
        let (a, b) = at_least(10.0, 0.0, g, gamma, 5.0).expect("above");
        assert_eq!(a, 0.0);
        assert!((motion(10.0, 0.0, -g, gamma, b).0 - 5.0).abs() < 1e-9);
        // No gravity: a bounded flight that stops at p0 + v/γ.
        assert_eq!(at_least(0.0, 15.0, 0.0, gamma, 10.0 + 1e-9), None);
        assert!(at_least(0.0, 15.0, 0.0, gamma, 9.9).is_some_and(|(_, b)| b == NEVER));
    }

    /// φ(τ), from its series and from its logarithm, against φ(t) from the series in t.
    #[test]
    fn phi_of_tau_is_phi() {
        for gamma in [0.01, 0.3, 1.0, 10.0] {
            for z in [1e-6, 1e-3, 0.02, 0.049_999, 0.05, 0.2, 0.7, 0.99] {
                let tau_ = z / gamma;
                let t = t_of_tau(gamma, tau_);
                // φ(t) = t²·f₂(γt), the series `motion` flies by.
                let direct = t * t * factors(gamma * t).2;
                let rel = (phi_of_tau(gamma, tau_) / direct - 1.0).abs();
                assert!(rel < 1e-13, "γ = {gamma}, z = {z}: {rel:e}");
            }
        }
    }

    /// The height at τ, through the flight in time (an independent formula).
    fn height(v: f64, g: f64, gamma: f64, tau_: f64) -> f64 {
        motion(0.0, v, -g, gamma, t_of_tau(gamma, tau_)).0
    }

    /// The first τ in [lo, hi] at which `f` changes sign (f(lo) > 0 ≥ f(hi)), by bisection.
    fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if f(mid) > 0.0 { lo = mid } else { hi = mid }
        }
        hi
    }

    /// Cell edges in τ against bisection of the height computed in time, over throws up
    /// and down, weak to strong drag, with and without gravity, edges near and far, and
    /// searches cut short: the same roots (rises never later than the true one), and
    /// [`NEVER`] exactly when the edge is not reached in time.
    #[test]
    fn edges_in_tau_match_the_flight() {
        let mut rng = crate::rng::SimRng::new(42);
        let mut u = || rng.uniform();
        let (mut rises, mut falls) = (0, 0);
        for case in 0..4000 {
            let g = [0.0, 350.0, 9810.0][case % 3];
            let gamma = [0.05, 0.3, 1.0, 10.0][(case / 3) % 4];
            let v = 1000.0 * (u() - 0.5);
            let level = 30.0 * u() * u();
            let tau_max = (0.999 * u() + 1e-3 * u()) / gamma;
            let tol = |t: f64| 1e-12 * t + 1e-15;
            // Rising by `level`: the height climbs until its apex.
            if v > 0.0 && level > 0.0 {
                let apex = if g > 0.0 {
                    v / (gamma * v + g)
                } else {
                    1.0 / gamma
                };
                let end = apex.min(tau_max);
                let found = rise_tau(level, v, g, gamma, tau_max);
                if height(v, g, gamma, end) < level - 1e-9 {
                    assert_eq!(
                        found, NEVER,
                        "rise {case}: g {g} γ {gamma} v {v} by {level}"
                    );
                } else if height(v, g, gamma, end) > level + 1e-9 {
                    let truth = bisect(|t| level - height(v, g, gamma, t), 0.0, end);
                    assert!(
                        found <= truth + tol(truth) && found >= truth - 1e-10 * truth,
                        "rise {case}: g {g} γ {gamma} v {v} by {level}: {found} vs {truth}"
                    );
                    rises += 1;
                }
            }
            // Falling by `level`: the height is least at the ends of [0, τ_max].
            let found = fall_tau(level, v, g, gamma, tau_max);
            let low = height(v, g, gamma, tau_max);
            if low > -level + 1e-9 {
                assert_eq!(
                    found, NEVER,
                    "fall {case}: g {g} γ {gamma} v {v} by {level}"
                );
            } else if low < -level - 1e-9 {
                let apex = if v > 0.0 && g > 0.0 {
                    v / (gamma * v + g)
                } else {
                    0.0
                };
                let from = apex.min(tau_max);
                let truth = bisect(|t| height(v, g, gamma, t) + level, from, tau_max);
                assert!(
                    (found - truth).abs() <= 1e-10 * truth + 1e-15,
                    "fall {case}: g {g} γ {gamma} v {v} by {level}: {found} vs {truth}"
                );
                falls += 1;
            }
        }
        assert!(
            rises > 500 && falls > 1500,
            "{rises} rises, {falls} falls tested"
        );
    }
}
