//! The interaction: collisions of two smooth disks with normal restitution α (elastic
//! under the collapse guards); the tangential velocities are kept and momentum is
//! conserved exactly. Two disks in flight meet at a root of a quadratic
//! ([`crate::flight::parabola::pair_contact_time`]: gravity cancels in the relative motion); a
//! disk in flight meets one at rest on the base ([`RestingPair`]) by a bounded root search.
//! The cell grid finds the partners.
//!
//! # Every bounce separates the pair
//! A bounce leaves the pair receding as the next prediction will judge it, computed the
//! same way: otherwise the pair would be predicted to touch again at once, forever (a
//! pair touching almost sideways whose rounded normal velocity disagrees with the sign
//! the prediction uses, or a kick below the velocities' rounding step). When the kick
//! falls short by round-off it is doubled until it does not; the energy this adds is of
//! the order of the velocities' last bits.

use super::base::Base;
use super::guard::CollapseGuard;
use super::restitution::Restitution;
use crate::disk::Disk;
use crate::dynamics::{Found, Gap, closes, first_root_bounded};
use crate::flight::Flight;

/// Gap (mm) below which a disk in flight counts as touching one at rest.
pub const RESTING_PAIR_TOLERANCE: f64 = 1e-10;

/// Conservative steps one prediction may spend on one resting neighbour; past them it
/// looks again later.
pub const RESTING_PAIR_STEPS: u32 = 64;

/// Disk-disk collisions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiskDisk {
    /// Normal restitution α.
    pub restitution: Restitution,
}

impl DiskDisk {
    /// The new velocities ((vx, vy) of `a`, of `b`, mm/s) of two touching disks in flight,
    /// both at local time `now`, or `None` when they are already moving apart by the
    /// prediction's own test (round-off at the contact). After it they recede by that test.
    #[inline(always)]
    pub fn bounce(
        &self,
        a: &Disk,
        b: &Disk,
        now: f64,
        guard: &CollapseGuard,
    ) -> Option<[(f64, f64); 2]> {
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        // The sign `pair_contact_time` decides "approaching" by.
        let receding = |a: (f64, f64), b: (f64, f64)| dx * (b.0 - a.0) + dy * (b.1 - a.1) >= 0.0;
        if receding((a.vx, a.vy), (b.vx, b.vy)) {
            return None;
        }
        let inv = 1.0 / (dx * dx + dy * dy).sqrt();
        let (nx, ny) = (dx * inv, dy * inv);
        let vn = (b.vx - a.vx) * nx + (b.vy - a.vy) * ny;
        // Rounded apart, the normal velocity may disagree with the sign above: the pair
        // still approaches, by at least nothing.
        let vn = vn.min(-0.0);
        let since = now - a.last.max(b.last);
        crate::evals::count_eval!(crate::evals::Eval::DiskRestitution, if self.restitution.is_dissipative());
        let alpha = self.restitution.coefficient(guard, -vn, since);
        let mut k = 0.5 * (1.0 + alpha) * vn;
        // The last bit of the largest velocity component: a kick that falls short by
        // round-off grows by at least this much each time.
        let mut bit =
            (a.vx.abs() + a.vy.abs() + b.vx.abs() + b.vy.abs()) * f64::EPSILON + f64::MIN_POSITIVE;
        loop {
            let out = [
                (a.vx + k * nx, a.vy + k * ny),
                (b.vx - k * nx, b.vy - k * ny),
            ];
            if receding(out[0], out[1]) || !k.is_finite() {
                return Some(out);
            }
            k = 2.0 * k - bit;
            bit *= 2.0;
        }
    }
}

/// A disk in flight and a disk at rest on the base: the gap between them, its contact
/// search, and the bounce of the flying disk off the resting one when the resting one
/// holds (an impact below the rest speed: the support takes it).
///
/// The disk at rest stays put (a fixed floor) or rides the piston: its centre is at
/// (xc, y_frame + y_p(t)). The flying one, at (x, y) with velocity (vx, vy) at `now`,
/// falls under g. The gap h = |r| − σ has h″ ≥ −|r″| ≥ −(g + Aω²) (the curvature of a
/// distance is never negative), so the search is [`first_root_bounded`], and only where
/// both |rx| and |ry| can be within reach: analytic windows
/// ([`Flight::band_intervals_x`], [`Flight::band_intervals_y`]).
#[derive(Clone, Copy, Debug)]
pub struct RestingPair<'a> {
    /// x of the flying disk minus x of the resting one, mm.
    pub rx: f64,
    /// y of the flying disk minus the resting one's height above the base surface, mm.
    pub ry: f64,
    /// Velocity of the flying disk, mm/s.
    pub v: (f64, f64),
    /// How the flying disk flies (gravity, drag).
    pub flight: Flight,
    /// The moving base the resting disk rides on ([`super::Effects::moving_base`]; `None`:
    /// a fixed floor).
    pub base: Option<&'a Base>,
    /// Local time of the state, s.
    pub now: f64,
}

impl RestingPair<'_> {
    /// The gap (h, h′, h″) at `s` s from now, mm.
    #[inline]
    pub fn gap(&self, s: f64) -> Gap {
        let (vx, vy) = self.v;
        let (hp, vp, ap) = match self.base {
            Some(b) => b.motion(self.now + s),
            None => (0.0, 0.0, 0.0),
        };
        let g = self.flight.g;
        if self.flight.gamma == 0.0 {
            let rx = self.rx + vx * s;
            let ry = self.ry + (vy - 0.5 * g * s) * s - hp;
            let (ux, uy) = (vx, vy - g * s - vp);
            let d = (rx * rx + ry * ry).sqrt();
            let slope = (rx * ux + ry * uy) / d;
            let bend = (ux * ux + uy * uy - slope * slope) / d + ry * (-g - ap) / d;
            return (d - 1.0, slope, bend);
        }
        let (x, ux, ax) = self.flight.motion_x(self.rx, vx, s);
        let (y, wy, ay) = self.flight.motion_y(self.ry, vy, s);
        let (ry, uy) = (y - hp, wy - vp);
        let d = (x * x + ry * ry).sqrt();
        let slope = (x * ux + ry * uy) / d;
        let bend = (ux * ux + uy * uy - slope * slope) / d + (x * ax + ry * (ay - ap)) / d;
        (d - 1.0, slope, bend)
    }

    /// Bound on the gap's downward curvature, mm/s²: g + Aω² (under drag the flying
    /// disk's acceleration bound, |γv + g ŷ|, in place of g).
    fn curvature(&self) -> f64 {
        self.flight.acceleration_bound(self.v.0, self.v.1)
            + self.base.map_or(0.0, |b| b.max_acceleration())
    }

    /// Whether the pair touches and closes now (the search's own test at s = 0).
    pub fn closing_now(&self) -> bool {
        closes(self.gap(0.0), self.curvature(), RESTING_PAIR_TOLERANCE)
    }

    /// The first contact within `cap` s, or a time to look again.
    pub fn search(&self, cap: f64) -> Found {
        let (low, high) = self.base.map_or((0.0, 0.0), |b| (b.lowest(), b.highest()));
        let reach = 1.0 + 1e-9;
        let [x, _] = self
            .flight
            .band_intervals_x(self.rx, self.v.0, -reach, reach);
        let Some((x0, x1)) = x else {
            return Found::Clear;
        };
        let (lo, hi) = (low - reach, reach + high);
        let curvature = self.curvature();
        let mut budget = RESTING_PAIR_STEPS;
        for (start, end) in self
            .flight
            .band_intervals_y(self.ry, self.v.1, lo, hi)
            .into_iter()
            .flatten()
        {
            let (start, end) = (start.max(x0), end.min(x1).min(cap));
            if start > end {
                continue;
            }
            match first_root_bounded(
                |s| self.gap(s),
                curvature,
                (start, end),
                RESTING_PAIR_TOLERANCE,
                &mut budget,
            ) {
                Found::Clear => continue,
                found => return found,
            }
        }
        Found::Clear
    }

    /// The unit normal from the resting disk to the flying one now, and the flying disk's
    /// normal velocity relative to the resting one (< 0: approaching).
    pub fn normal(&self) -> ((f64, f64), f64) {
        let (hp, vp) = self
            .base
            .map_or((0.0, 0.0), |b| (b.height(self.now), b.velocity(self.now)));
        let ry = self.ry - hp;
        let inv = 1.0 / (self.rx * self.rx + ry * ry).sqrt();
        let n = (self.rx * inv, ry * inv);
        (n, self.v.0 * n.0 + (self.v.1 - vp) * n.1)
    }
}
