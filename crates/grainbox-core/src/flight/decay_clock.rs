//! The shared decay clock: neighbours flown to now under drag with a multiply instead of a
//! series.
//!
//! A pair test flies its neighbour j from its own time t_j to now, which under drag needs
//! e^(−γ(now − t_j)). That factor is the product e^(−γ(now − s₀))·e^(γ(t_j − s₀)) of one
//! factor per current time and one per disk state, for a common origin s₀: the first is
//! computed once per time, the second once per state of disk j (cached by t_j), and the
//! flight is then τ = (1 − e)/γ, φ = (Δt − τ)/γ. The origin is the last multiple of 1/γ
//! before now, so that γ(now − s₀) < 1 and both exponents stay small and their rounding (≲ 4e-16 in
//! e) costs at most ≈ g·4e-16/γ² in a neighbour's height: [`DecayClock::usable`] accepts a
//! drag only where that stays below [`MAX_ERROR`] (the series of [`super::drag`] serve the
//! rest, whose flights are short in γt).

use std::cell::RefCell;

use super::Flight;
use super::drag;
use super::pairs::NeighbourFlight;
use crate::disk::Disk;

/// The largest error (mm) a neighbour's position may take from the frame's rounding.
pub const MAX_ERROR: f64 = 1e-11;

/// The cache of the per-time and per-state factors (one per simulation).
#[derive(Clone, Debug, Default)]
pub struct DecayClock {
    inner: RefCell<Cache>,
}

#[derive(Clone, Debug, Default)]
struct Cache {
    /// The drag the factors are for, 1/s (0: none cached).
    gamma: f64,
    /// The origin s₀, local s.
    origin: f64,
    /// The time `decay_now` is for, local s.
    now: f64,
    /// e^(−γ(now − s₀)).
    decay_now: f64,
    /// Per disk: (the time t_j the factor is for, e^(γ(t_j − s₀))); NaN: none.
    disks: Vec<(f64, f64)>,
}

/// The factors at one time, lent to a pair search.
pub struct Frame<'a> {
    g: f64,
    gamma: f64,
    inv_gamma: f64,
    origin: f64,
    now: f64,
    decay_now: f64,
    disks: &'a mut [(f64, f64)],
}

impl DecayClock {
    /// Whether the frame flies neighbours within [`MAX_ERROR`] under `flight` (a drag
    /// with γ² ≥ g·4e-16/[`MAX_ERROR`]).
    #[inline]
    pub fn usable(flight: Flight) -> bool {
        flight.gamma * flight.gamma * MAX_ERROR >= 4e-16 * flight.g
    }

    /// Runs `f` with the frame of `flight` (a drag) at local time `now`, for `n` disks.
    #[inline]
    pub fn with<R>(&self, flight: Flight, now: f64, n: usize, f: impl FnOnce(Frame<'_>) -> R) -> R {
        let mut cache = self.inner.borrow_mut();
        let gamma = flight.gamma;
        if cache.gamma != gamma || cache.disks.len() != n {
            cache.gamma = gamma;
            cache.origin = f64::NAN;
            cache.now = f64::NAN;
            cache.disks.clear();
            cache.disks.resize(n, (f64::NAN, 0.0));
        }
        if cache.now != now {
            // The origin is a function of now alone (the last multiple of 1/γ), so that
            // the rounding, and so the trajectory, does not depend on when the cache was
            // filled (a clone or a restored save continues bit for bit).
            let origin = (gamma * now).floor() / gamma;
            if cache.origin != origin {
                cache.origin = origin;
                cache.disks.fill((f64::NAN, 0.0));
            }
            cache.now = now;
            cache.decay_now = libm::exp(-gamma * (now - origin));
        }
        let Cache {
            origin,
            decay_now,
            ref mut disks,
            ..
        } = *cache;
        f(Frame {
            g: flight.g,
            gamma,
            inv_gamma: 1.0 / gamma,
            origin,
            now,
            decay_now,
            disks,
        })
    }
}

impl Frame<'_> {
    /// Disk `j` (state `o`) flown to now: (x, y, vx, vy).
    #[inline(always)]
    pub fn fly(&mut self, j: usize, o: &Disk) -> (f64, f64, f64, f64) {
        let dt = self.now - o.t;
        if dt == 0.0 {
            return (o.x, o.y, o.vx, o.vy);
        }
        let slot = &mut self.disks[j];
        if slot.0 != o.t {
            *slot = (o.t, libm::exp(self.gamma * (o.t - self.origin)));
        }
        let e = self.decay_now * slot.1;
        let tau = (1.0 - e) * self.inv_gamma;
        let phi = (dt - tau) * self.inv_gamma;
        drag::fly_by(o.x, o.y, o.vx, o.vy, self.g, (e, tau, phi))
    }
}

impl NeighbourFlight for Frame<'_> {
    #[inline(always)]
    fn fly(&mut self, j: usize, o: &Disk) -> (f64, f64, f64, f64) {
        Frame::fly(self, j, o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The frame's flights agree with the series' to the error it promises, for drags it
    /// accepts, over flights from 0 to 5/γ and origins up to 1/γ back.
    #[test]
    fn flights_agree_with_the_series() {
        let g = 350.0;
        for gamma in [0.2, 0.3, 1.0, 3.0, 30.0] {
            let flight = Flight { g, gamma };
            assert!(DecayClock::usable(flight));
            let frame = DecayClock::default();
            let mut worst: f64 = 0.0;
            for k in 0..400 {
                let now = 10.0 + (k as f64) * 0.01 / gamma;
                let dt = (k % 50) as f64 * 0.1 / gamma * ((k % 7) as f64 / 7.0);
                let o = Disk::new(3.0, 40.0, 120.0, -80.0, now - dt);
                let (x, y, vx, vy) = frame.with(flight, now, 1, |mut f| f.fly(0, &o));
                // The flight the frame sees (now − t_j, not `dt` before rounding).
                let dt = now - o.t;
                let (x1, y1, vx1, vy1) = drag::fly(o.x, o.y, o.vx, o.vy, g, gamma, dt);
                worst = worst.max((x - x1).abs()).max((y - y1).abs());
                assert!(
                    (vx - vx1).abs() < 1e-12 && (vy - vy1).abs() < 1e-10,
                    "γ = {gamma}, dt = {dt}: {:e} {:e}",
                    vx - vx1,
                    vy - vy1
                );
            }
            assert!(worst < MAX_ERROR, "γ = {gamma}: {worst:e} mm");
        }
        assert!(!DecayClock::usable(Flight {
            g: 350.0,
            gamma: 0.1
        }));
    }

    /// A flight's bits do not depend on what the cache held before (a fresh frame, as
    /// after a clone or a restored save, gives the same numbers as a warm one).
    #[test]
    fn flights_do_not_depend_on_the_cache_history() {
        let flight = Flight {
            g: 350.0,
            gamma: 0.7,
        };
        let warm = DecayClock::default();
        for k in 0..300 {
            let now = 3.0 + (k as f64) * 0.037;
            let o = Disk::new(3.0, 40.0, 120.0, -80.0, now - 0.013 * (k % 11) as f64);
            let a = warm.with(flight, now, 1, |mut f| f.fly(0, &o));
            let b = DecayClock::default().with(flight, now, 1, |mut f| f.fly(0, &o));
            assert_eq!(a, b, "now = {now}");
        }
    }
}
