//! How a disk flies between events, in one place: a parabola under gravity
//! ([`parabola`]), or, with exact friction on, the closed-form flight under gravity and
//! linear drag ([`drag`]), whose pair searches fly their neighbours on a shared decay
//! clock ([`decay_clock`]). Every prediction and every move goes through a [`Flight`], the
//! one interface the scheduler and the effects call whatever γ is: its methods test γ = 0
//! once and run the parabola's code inlined (one predictable branch), so a scene without
//! friction keeps its trajectories, and its speed, bit for bit. The pair search's view of
//! flight (neighbours flown to now, roots compared in t or τ) is [`pairs`]; the gas's
//! running sums in flight are [`sums`].
//!
//! A new kind of flight is a file here with its flight, its contact times, its
//! [`pairs::NeighbourFlight`] (and a [`pairs::PairClock`] if its pair roots are not
//! compared in time or τ), and one branch in each method of [`Flight`].

pub mod decay_clock;
pub mod drag;
pub mod pairs;
pub mod parabola;
pub mod sums;

pub use decay_clock::DecayClock;
pub use pairs::{NeighbourFlight, PairClock, PairScan};
pub use sums::{FlightSums, FlownSums};

use crate::disk::{CellSide, Disk};
use crate::dynamics::intervals_between;

/// The flight law of a scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flight {
    /// Gravity along −y, mm/s².
    pub g: f64,
    /// Linear drag rate γ, 1/s (0: none, the parabola).
    pub gamma: f64,
}

impl Flight {
    /// Time (s) until disk `d` (in flight, at its own time) leaves the cell spanning `xs` ×
    /// `ys` (mm; infinite ends are never crossed), and through which side.
    #[inline(always)]
    pub fn cell_exit(&self, d: &Disk, xs: (f64, f64), ys: (f64, f64)) -> (f64, CellSide) {
        if self.gamma == 0.0 {
            parabola::cell_exit(d, self.g, xs, ys)
        } else {
            drag::cell_exit(d, self.g, self.gamma, xs, ys)
        }
    }

    /// Position and velocity (x, y, vx, vy) after `dt` s from (x, y, vx, vy), mm and mm/s.
    #[inline(always)]
    pub fn fly(&self, x: f64, y: f64, vx: f64, vy: f64, dt: f64) -> (f64, f64, f64, f64) {
        if self.gamma == 0.0 {
            parabola::fly(x, y, vx, vy, self.g, dt)
        } else {
            drag::fly(x, y, vx, vy, self.g, self.gamma, dt)
        }
    }

    /// Time (s) until the gap to a plane, h0 mm now, closing at −`vn` mm/s, with gravity's
    /// component `an` mm/s² along the plane's normal, first closes
    /// ([`parabola::plane_contact_time`]'s conventions).
    #[inline(always)]
    pub fn plane_time(&self, h0: f64, vn: f64, an: f64) -> f64 {
        if self.gamma == 0.0 {
            parabola::plane_contact_time(h0, vn, an)
        } else {
            drag::gap_time(h0, vn, an, self.gamma)
        }
    }

    /// The times at which a height p (mm, velocity `v` mm/s now, falling under gravity)
    /// lies in [lo, hi] ([`parabola::band_intervals`]).
    #[inline]
    pub fn band_intervals_y(&self, p0: f64, v: f64, lo: f64, hi: f64) -> [Option<(f64, f64)>; 2] {
        self.band_intervals(p0, v, self.g, lo, hi)
    }

    /// The times at which a horizontal position (mm, velocity `v` mm/s now) lies in
    /// [lo, hi].
    #[inline]
    pub fn band_intervals_x(&self, p0: f64, v: f64, lo: f64, hi: f64) -> [Option<(f64, f64)>; 2] {
        self.band_intervals(p0, v, 0.0, lo, hi)
    }

    fn band_intervals(&self, p0: f64, v: f64, g: f64, lo: f64, hi: f64) -> [Option<(f64, f64)>; 2] {
        if self.gamma == 0.0 {
            parabola::band_intervals(p0, v, g, lo, hi)
        } else {
            let gamma = self.gamma;
            intervals_between(|level| drag::at_least(p0, v, g, gamma, level), lo, hi)
        }
    }

    /// Height, vertical velocity and vertical acceleration (mm, mm/s, mm/s²) `s` s after
    /// height `y` with vertical velocity `vy`.
    #[inline]
    pub fn motion_y(&self, y: f64, vy: f64, s: f64) -> (f64, f64, f64) {
        if self.gamma == 0.0 {
            (y + (vy - 0.5 * self.g * s) * s, vy - self.g * s, -self.g)
        } else {
            drag::motion(y, vy, -self.g, self.gamma, s)
        }
    }

    /// Horizontal position, velocity and acceleration `s` s after position `x` with
    /// velocity `vx`.
    #[inline]
    pub fn motion_x(&self, x: f64, vx: f64, s: f64) -> (f64, f64, f64) {
        if self.gamma == 0.0 {
            (x + vx * s, vx, 0.0)
        } else {
            drag::motion(x, vx, 0.0, self.gamma, s)
        }
    }

    /// Bound (mm/s²) on the magnitude of a disk's acceleration for the rest of a flight
    /// that starts with velocity (vx, vy): g, or |γv + g ŷ| under drag (it decays as
    /// e^(−γt)).
    #[inline]
    pub fn acceleration_bound(&self, vx: f64, vy: f64) -> f64 {
        if self.gamma == 0.0 {
            self.g
        } else {
            let (ax, ay) = (self.gamma * vx, self.g + self.gamma * vy);
            (ax * ax + ay * ay).sqrt()
        }
    }

    /// A disk's acceleration in flight with velocity (vx, vy) mm/s: (0, −g), and under
    /// drag −γ·v more, mm/s².
    #[inline]
    pub fn acceleration(&self, vx: f64, vy: f64) -> (f64, f64) {
        if self.gamma == 0.0 {
            (0.0, -self.g)
        } else {
            (-self.gamma * vx, -self.g - self.gamma * vy)
        }
    }

    /// The same bound for the vertical acceleration alone, mm/s².
    #[inline]
    pub fn vertical_acceleration_bound(&self, vy: f64) -> f64 {
        if self.gamma == 0.0 {
            self.g
        } else {
            (self.g + self.gamma * vy).abs()
        }
    }
}
