//! The sinusoidal piston y_p(t) = A·sin(ω t + φ₀): its motion, the contact time of a disk
//! flying on a parabola, and the moments it passes a given height (for parameter changes
//! that must wait for it, for disks resting on it, and for when it leaves them behind).
//!
//! # The contact search
//! The gap h(t) = y(t) − σ/2 − y_p(t) between a parabola and the sinusoid has
//! h″ ≥ −(g + Aω²) (under drag −(|g + γ·v_y| + Aω²), v_y the disk's velocity now), so conservative advancement ([`first_root_bounded`]) never skips its
//! first root. It only runs where a contact is possible at all: while the disk's bottom
//! is inside the piston's band [−A, A], whose entry and exit times are analytic
//! ([`crate::flight::Flight::band_intervals_y`]); the flight above the band costs nothing. It stops at the disk's
//! current best event time (`cap`: anything later is looked for again after that event)
//! and after [`PISTON_STEPS`] steps, in which case it returns the time it reached as a
//! time to look again: the bounce then finds the disk not touching and does nothing
//! ([`crate::effects::Base`]), so a disk is never bounced in mid-air.

use super::restitution::Restitution;
use crate::dynamics::{Found, NEVER, first_root_bounded};
use crate::flight::Flight;
use crate::geometry::RADIUS;

/// Gap (mm) below which a disk counts as touching the piston.
pub const PISTON_TOLERANCE: f64 = 1e-10;

/// Conservative steps one prediction may spend on the piston; past them it looks again
/// later (a grazing disk, or one hovering in the band for many periods).
pub const PISTON_STEPS: u32 = 64;

/// A sinusoidal piston y_p(t) = amp·sin(ω t + phase0) (local time t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piston {
    /// Amplitude, mm.
    pub amp: f64,
    /// Angular frequency, rad/s.
    pub omega: f64,
    /// Phase at local time 0, rad.
    pub phase0: f64,
    /// Restitution against the piston.
    pub restitution: Restitution,
}

impl Piston {
    /// Height of the piston surface at local time `t`, mm.
    #[inline]
    pub fn height(&self, t: f64) -> f64 {
        self.amp * libm::sin(self.omega * t + self.phase0)
    }

    /// Velocity of the piston at local time `t`, mm/s.
    #[inline]
    pub fn velocity(&self, t: f64) -> f64 {
        self.amp * self.omega * libm::cos(self.omega * t + self.phase0)
    }

    /// Acceleration of the piston at local time `t`, mm/s².
    #[inline]
    pub fn acceleration(&self, t: f64) -> f64 {
        -self.omega * self.omega * self.height(t)
    }

    /// Height, velocity and acceleration of the piston at local time `t` (mm, mm/s,
    /// mm/s²), from one sine and one cosine.
    #[inline]
    pub fn motion(&self, t: f64) -> (f64, f64, f64) {
        let phase = self.omega * t + self.phase0;
        let (sin, cos) = (libm::sin(phase), libm::cos(phase));
        let w = self.omega;
        (self.amp * sin, self.amp * w * cos, -self.amp * w * w * sin)
    }

    /// The exact integrals from local time `t0` to `t1` (s) of the kinetic energy and of
    /// the heights of `riding` disks at rest on the piston, `frame_height` mm above its
    /// surface in all: (∫ ½ R (Aω cos θ)² dt mm²/s, ∫ (H + R A sin θ) dt mm·s) over
    /// θ = ω t + φ₀; `None` for a piston that does not move.
    #[inline]
    pub fn riding_integrals(
        &self,
        riding: f64,
        frame_height: f64,
        t0: f64,
        t1: f64,
    ) -> Option<(f64, f64)> {
        if self.omega > 0.0 {
            let dt = t1 - t0;
            let w = self.omega;
            let (th0, th1) = (w * t0 + self.phase0, w * t1 + self.phase0);
            let aw = self.amp * w;
            let kinetic = 0.5
                * riding
                * aw
                * aw
                * (0.5 * dt + (libm::sin(2.0 * th1) - libm::sin(2.0 * th0)) / (4.0 * w));
            let height =
                frame_height * dt + riding * self.amp * (libm::cos(th0) - libm::cos(th1)) / w;
            Some((kinetic, height))
        } else {
            None
        }
    }

    /// Bound on the piston's acceleration, mm/s².
    pub fn max_acceleration(&self) -> f64 {
        self.amp * self.omega * self.omega
    }

    /// Where the search for a disk at height `y` (mm) with vertical velocity `vy` (mm/s),
    /// flying by `flight`, at local time `now`, ends: the time from `now` of the first
    /// contact, a time to look again, or nothing before `cap` s.
    pub fn search(&self, y: f64, vy: f64, flight: Flight, now: f64, cap: f64) -> Found {
        let bottom = y - RADIUS;
        let pad = 1e-9 * (1.0 + self.amp);
        let (lo, hi) = (-self.amp - pad, self.amp + pad);
        let windows = if bottom < lo {
            // Below the lowest piston position (round-off): look from now on.
            [Some((0.0, cap)), None]
        } else {
            flight.band_intervals_y(bottom, vy, lo, hi)
        };
        let gap = |s: f64| {
            let phase = self.omega * (now + s) + self.phase0;
            let (sin, cos) = (libm::sin(phase), libm::cos(phase));
            let w = self.omega;
            let (y, v, a) = flight.motion_y(bottom, vy, s);
            (
                y - self.amp * sin,
                v - self.amp * w * cos,
                a + self.amp * w * w * sin,
            )
        };
        let curvature = flight.vertical_acceleration_bound(vy) + self.max_acceleration();
        let mut budget = PISTON_STEPS;
        for (start, end) in windows.into_iter().flatten() {
            if start > cap {
                break;
            }
            match first_root_bounded(
                gap,
                curvature,
                (start, end.min(cap)),
                PISTON_TOLERANCE,
                &mut budget,
            ) {
                Found::Clear => continue,
                found => return found,
            }
        }
        Found::Clear
    }

    /// Time from `now` until a disk at height `y` with vertical velocity `vy`, flying by
    /// `flight`, touches the piston, or an earlier time to look again
    /// ([`Piston::search`]); [`NEVER`] when there is no contact within `cap` s.
    pub fn contact_time(&self, y: f64, vy: f64, flight: Flight, now: f64, cap: f64) -> f64 {
        crate::evals::count_eval!(crate::evals::Eval::PistonSearch);
        match self.search(y, vy, flight, now, cap) {
            Found::Root(t) | Found::Budget(t) => t,
            Found::Clear => NEVER,
        }
    }

    /// Local time of the next moment after `now` at which the piston rises through
    /// height `h` (mm); [`NEVER`] for a piston that does not move.
    pub fn next_rise(&self, h: f64, now: f64) -> f64 {
        if self.omega == 0.0 || self.amp == 0.0 {
            return NEVER;
        }
        let tau = 2.0 * std::f64::consts::PI;
        let target = libm::asin((h / self.amp).clamp(-1.0, 1.0));
        let phase = self.omega * now + self.phase0;
        let k = libm::ceil((phase - target) / tau);
        ((target + k * tau - self.phase0) / self.omega).max(now)
    }

    /// Local time of the next moment at or after `now` at which the piston passes height
    /// `h` (mm) moving up (`rising`) or down; [`NEVER`] when it does not move or does not
    /// pass `h` (|h| at least the amplitude, to round-off: turning there is no pass).
    pub fn next_pass(&self, h: f64, rising: bool, now: f64) -> f64 {
        if self.omega == 0.0 || h.is_nan() || h.abs() >= self.amp * (1.0 - 1e-12) {
            return NEVER;
        }
        let tau = 2.0 * std::f64::consts::PI;
        let s = libm::asin(h / self.amp);
        let target = if rising { s } else { std::f64::consts::PI - s };
        let phase = self.omega * now + self.phase0;
        let k = libm::ceil((phase - target) / tau);
        ((target + k * tau - self.phase0) / self.omega).max(now)
    }

    /// Height above which the piston decelerates faster than gravity `g` pulls (it leaves
    /// a disk resting on it behind), mm: g/ω² (∞ for a piston that does not move).
    pub fn release_height(&self, g: f64) -> f64 {
        if self.omega == 0.0 {
            NEVER
        } else {
            g / (self.omega * self.omega)
        }
    }

    /// The phase (rad) at which a piston of amplitude `amp` stands where this one stands
    /// at local time `now`, moving the same way (up or down); the top of its stroke when
    /// this one is higher than `amp`.
    pub fn matching_phase(&self, amp: f64, now: f64) -> f64 {
        let current = self.omega * now + self.phase0;
        let h = self.height(now);
        if amp == 0.0 {
            0.0
        } else if h > amp {
            std::f64::consts::FRAC_PI_2
        } else {
            let s = libm::asin((h / amp).clamp(-1.0, 1.0));
            if libm::cos(current) >= 0.0 {
                s
            } else {
                std::f64::consts::PI - s
            }
        }
    }

    /// Moves the time origin forward by `shift` s, keeping the motion.
    pub fn rebase(&mut self, shift: f64) {
        self.phase0 = (self.phase0 + self.omega * shift) % (2.0 * std::f64::consts::PI);
    }
}
