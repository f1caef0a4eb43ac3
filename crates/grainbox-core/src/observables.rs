//! Exact running sums of the whole gas: kinetic energy, vertical momentum and height,
//! with their time integrals. Between events every disk in flight falls on a parabola, so
//! its part of each sum is a polynomial in time (under exact friction, a combination of
//! e^(−γt), τ and φ: [`crate::flight::sums`]); a disk at rest on a fixed floor adds a
//! constant, and one riding a moving base (the piston) what that base says
//! ([`Base::riding_integrals`]). The integrals are therefore exact, and
//! events add their jumps. The sums are moved on only where they change or are read (a
//! velocity jump, a disk coming to rest or taking off, a sample, a run's end, a change of
//! the effects): O(1) per such event, none per cell crossing, and only when a run asks for
//! them ([`crate::Simulation::enable_observables`]).

use crate::effects::Base;
use crate::flight::{Flight, FlightSums};

/// Running sums at local time `t`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Observables {
    /// Local time the sums hold at, s.
    pub t: f64,
    /// Number of disks.
    pub n: f64,
    /// Number of disks in flight (the others are at rest on the base).
    pub falling: f64,
    /// Number of disks at rest on a piston, riding it.
    pub riding: f64,
    /// Σ of the riding disks' heights above the piston surface, mm.
    pub riding_height: f64,
    /// Σ |v|²/2, mm²/s².
    pub kinetic: f64,
    /// Σ v_y, mm/s.
    pub momentum_y: f64,
    /// Σ y, mm.
    pub height: f64,
    /// ∫ Σ|v|²/2 dt since the last reset, mm²/s.
    pub kinetic_integral: f64,
    /// ∫ Σ y dt since the last reset, mm·s.
    pub height_integral: f64,
    /// Time integrated since the last reset, s.
    pub span: f64,
}

impl Observables {
    /// The riding disks' part of (kinetic, momentum_y, height) at local time `t` on the
    /// moving base `base`.
    fn riding_part(&self, base: Option<&Base>, t: f64) -> (f64, f64, f64) {
        match base {
            Some(b) if self.riding > 0.0 => {
                let v = b.velocity(t);
                (
                    0.5 * self.riding * v * v,
                    self.riding * v,
                    self.riding_height + self.riding * b.height(t),
                )
            }
            _ => (0.0, 0.0, 0.0),
        }
    }

    /// Moves the sums from their time to `t` with the disks in flight flying by `flight`,
    /// integrating on the way; `base` is the moving base ([`crate::effects::Effects::moving_base`]),
    /// which the riding disks move with.
    #[inline]
    pub fn advance(&mut self, t: f64, flight: Flight, base: Option<&Base>) {
        let dt = t - self.t;
        if dt == 0.0 {
            return;
        }
        let (kr0, pr0, sr0) = self.riding_part(base, self.t);
        let (kr1, pr1, sr1) = self.riding_part(base, t);
        // A base that does not move: the riding part is constant.
        let (kr_int, sr_int) = match base {
            Some(b) if self.riding > 0.0 => {
                b.riding_integrals(self.riding, self.riding_height, (self.t, t))
            }
            _ => None,
        }
        .unwrap_or((kr0 * dt, sr0 * dt));
        let flown = flight.fly_sums(
            FlightSums {
                kinetic: self.kinetic - kr0,
                momentum_y: self.momentum_y - pr0,
                height: self.height - sr0,
                n: self.falling,
            },
            dt,
        );
        self.kinetic_integral += flown.kinetic_integral + kr_int;
        self.height_integral += flown.height_integral + sr_int;
        self.kinetic = flown.kinetic + kr1;
        self.momentum_y = flown.momentum_y + pr1;
        self.height = flown.height + sr1;
        self.span += dt;
        self.t = t;
    }

    /// Records a velocity jump of one disk, (vx, vy) → (wx, wy), at the sums' time.
    #[inline]
    pub fn kick(&mut self, vx: f64, vy: f64, wx: f64, wy: f64) {
        self.kinetic += 0.5 * ((wx * wx + wy * wy) - (vx * vx + vy * vy));
        self.momentum_y += wy - vy;
    }

    /// A disk in flight comes to rest at `y_frame` mm above the base surface (`riding`:
    /// the base is a piston), after its velocity jump to the base's was recorded.
    pub fn rest(&mut self, y_frame: f64, riding: bool) {
        self.falling -= 1.0;
        if riding {
            self.riding += 1.0;
            self.riding_height += y_frame;
        }
    }

    /// A disk at rest at `y_frame` mm above the base surface takes off (with the base's
    /// velocity: no jump).
    pub fn take_off(&mut self, y_frame: f64, riding: bool) {
        self.falling += 1.0;
        if riding {
            self.riding -= 1.0;
            self.riding_height -= y_frame;
        }
    }

    /// Clears the integrals (a new averaging window starts now).
    pub fn reset_integrals(&mut self) {
        self.kinetic_integral = 0.0;
        self.height_integral = 0.0;
        self.span = 0.0;
    }
}
