//! The piston's contact search ([`Piston::search`]) against a brute-force scan: a fine
//! time grid, every sign change of the gap and every local minimum found by bisection.
//! Over random disk/piston states — Γ up to 1e4, a 1 Hz piston with disks settling on it,
//! no gravity, linear drag (exact friction) — the search never misses a first contact (no dip below −tolerance before
//! the time it returns) and never reports a false one (a root it returns touches), and a
//! time to look again is always before any contact.
//!
//! The oracle shares no code with the search: the disk's flight is the textbook closed
//! form written out here (the parabola, or under linear drag γ the solution of
//! dv/dt = −g − γv), the piston is y_p(t) = A·sin(ωt + φ₀), and the times the disk falls
//! by a given height are found by bisection of that closed form.

use grainbox_core::dynamics::{Found, NEVER};
use grainbox_core::effects::{PISTON_TOLERANCE, Piston, Restitution};
use grainbox_core::flight::Flight;
use grainbox_core::geometry::RADIUS;
use grainbox_core::rng::SimRng;

/// One disk/piston state: a disk at height `y` with vertical velocity `vy` under gravity
/// `g` and drag `gamma` (0: none), the piston at local time `now`, a search capped at
/// `cap` s.
#[derive(Clone, Copy, Debug)]
struct State {
    piston: Piston,
    y: f64,
    vy: f64,
    g: f64,
    gamma: f64,
    now: f64,
    cap: f64,
}

impl State {
    /// The disk's height and vertical velocity at `t` s from now, mm and mm/s: the
    /// parabola, or under drag γ the textbook solution of dv/dt = −g − γv,
    /// v(t) = v0·e^(−γt) − (g/γ)(1 − e^(−γt)),
    /// y(t) = y0 + (v0 + g/γ)(1 − e^(−γt))/γ − g·t/γ.
    fn flight(&self, t: f64) -> (f64, f64) {
        let (y0, v0, g, gamma) = (self.y, self.vy, self.g, self.gamma);
        if gamma > 0.0 {
            let e = libm::exp(-gamma * t);
            let one_minus_e = -libm::expm1(-gamma * t);
            (
                y0 + (v0 + g / gamma) * one_minus_e / gamma - g * t / gamma,
                v0 * e - g / gamma * one_minus_e,
            )
        } else {
            (y0 + v0 * t - 0.5 * g * t * t, v0 - g * t)
        }
    }

    /// The gap and its slope at `t` s from now, mm and mm/s.
    fn gap(&self, t: f64) -> (f64, f64) {
        let p = &self.piston;
        let phase = p.omega * (self.now + t) + p.phase0;
        let (y, v) = self.flight(t);
        (
            y - RADIUS - p.amp * libm::sin(phase),
            v - p.amp * p.omega * libm::cos(phase),
        )
    }

    /// Under drag, the first time the disk's height has fallen by `drop` mm > 0, s (∞ if
    /// never): by bisection of [`State::flight`]. The height rises at most until the
    /// velocity vanishes, at t = ln(1 + γ·v0/g)/γ, and falls for ever after (with g > 0),
    /// so the root after that time is the first.
    fn dragged_fall(&self, drop: f64) -> f64 {
        let (v0, g, gamma) = (self.vy, self.g, self.gamma);
        let reached = |t: f64| self.flight(t).0 <= self.y - drop;
        let top = if v0 <= 0.0 {
            0.0
        } else if g > 0.0 {
            libm::log(1.0 + gamma * v0 / g) / gamma
        } else {
            return NEVER;
        };
        // Without gravity the disk slides at most |v0|/γ.
        if g == 0.0 && drop >= -v0 / gamma {
            return NEVER;
        }
        let (mut lo, mut hi) = (top, top + 1e-6);
        while !reached(hi) {
            lo = hi;
            hi = top + 2.0 * (hi - top);
            if hi > 1e9 {
                return NEVER;
            }
        }
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            if m <= lo || m >= hi {
                break;
            }
            if reached(m) { hi = m } else { lo = m }
        }
        hi
    }

    /// Time until the disk's bottom falls by `drop` mm, s.
    fn fall(&self, drop: f64) -> f64 {
        if drop <= 0.0 {
            0.0
        } else if self.gamma > 0.0 {
            self.dragged_fall(drop)
        } else if self.g == 0.0 {
            if self.vy < 0.0 {
                drop / -self.vy
            } else {
                NEVER
            }
        } else {
            (self.vy + (self.vy * self.vy + 2.0 * self.g * drop).sqrt()) / self.g
        }
    }

    /// When the disk's bottom first falls to the piston's highest point (0 if it is
    /// below it now), a little early, s.
    fn entry(&self) -> f64 {
        let above = self.y - RADIUS - self.piston.amp;
        if above <= 0.0 {
            return 0.0;
        }
        self.fall(above) * (1.0 - 1e-9)
    }

    /// The first time in [0, end] at which the gap falls to −`depth` or below, by brute
    /// force, or ∞: a fine time grid (every sign change and every local minimum of the
    /// gap bisected), skipping where the gap's slope bound keeps it open.
    fn brute_first(&self, end: f64, depth: f64) -> f64 {
        let p = &self.piston;
        let period = if p.omega > 0.0 {
            2.0 * std::f64::consts::PI / p.omega
        } else {
            NEVER
        };
        let speed = self.vy.abs() + self.g * end + p.amp * p.omega + 1e-9;
        // Steps short against the period and against the time to cross a tenth of the
        // band at the fastest relative speed.
        let step = (period / 400.0)
            .min(0.2 * (p.amp + 0.05) / speed)
            .min(end / 200.0)
            .max(end / 2_000_000.0);
        let below = |t: f64| self.gap(t).0 <= -depth;
        if self.gap(0.0).0 <= -depth {
            return 0.0;
        }
        // Nothing can touch before the disk's bottom falls to the piston's highest point.
        let mut t0 = self.entry().min(end);
        let (mut h0, mut s0) = self.gap(t0);
        while t0 < end {
            // Far from the piston the gap cannot fall to −depth before (h0 + depth)/speed
            // (|h′| ≤ speed): skip there, step finely near it.
            let t1 = (t0 + step.max((h0 + depth) / speed)).min(end);
            let (h1, s1) = self.gap(t1);
            if h1 <= -depth {
                // Bisect the crossing.
                let (mut a, mut b) = (t0, t1);
                for _ in 0..80 {
                    let m = 0.5 * (a + b);
                    if below(m) { b = m } else { a = m }
                }
                return b;
            }
            if s0 < 0.0 && s1 > 0.0 {
                // A minimum inside: bisect the slope, then look at the gap there.
                let (mut a, mut b) = (t0, t1);
                for _ in 0..80 {
                    let m = 0.5 * (a + b);
                    if self.gap(m).1 < 0.0 { a = m } else { b = m }
                }
                if below(a) {
                    let (mut lo, mut hi) = (t0, a);
                    for _ in 0..80 {
                        let m = 0.5 * (lo + hi);
                        if below(m) { hi = m } else { lo = m }
                    }
                    return hi;
                }
            }
            (t0, h0, s0) = (t1, h1, s1);
        }
        NEVER
    }
}

/// Which kind of state to draw.
#[derive(Clone, Copy, Debug)]
enum Kind {
    /// Any gravity, Γ log-uniform in [1e-2, 1e4].
    Driven,
    /// A 1 Hz piston with a disk settling on it: touching or nearly, moving with it.
    Settling,
    /// No gravity.
    Weightless,
    /// Any gravity and Γ as `Driven`, with linear drag γ log-uniform in [0.05, 50] /s.
    Dragged,
}

fn log_uniform(rng: &mut SimRng, lo: f64, hi: f64) -> f64 {
    libm::exp(libm::log(lo) + rng.uniform() * (libm::log(hi) - libm::log(lo)))
}

fn draw(rng: &mut SimRng, kind: Kind) -> State {
    let tau = 2.0 * std::f64::consts::PI;
    let now = 64.0 * rng.uniform();
    let phase0 = tau * rng.uniform();
    let (g, amp, omega) = match kind {
        Kind::Driven | Kind::Dragged => {
            let g = log_uniform(rng, 10.0, 1e4);
            let amp = 0.1 + 2.9 * rng.uniform();
            let gamma = log_uniform(rng, 1e-2, 1e4);
            (g, amp, (gamma * g / amp).sqrt())
        }
        Kind::Settling => (9810.0, 0.5 + 1.5 * rng.uniform(), tau),
        Kind::Weightless => {
            let amp = 0.1 + 2.9 * rng.uniform();
            (0.0, amp, tau * log_uniform(rng, 1.0, 1e3))
        }
    };
    let piston = Piston {
        amp,
        omega,
        phase0,
        restitution: Restitution::new(1.0),
    };
    let floor = piston.height(now);
    let vp = piston.velocity(now);
    let u = rng.uniform();
    let gap = match kind {
        Kind::Settling => log_uniform(rng, 1e-12, 1e-4),
        _ if u < 0.3 => log_uniform(rng, 1e-12, 1e-3),
        _ if u < 0.7 => (amp - floor).max(0.0) * rng.uniform(),
        _ => (amp - floor).max(0.0) + 20.0 * rng.uniform(),
    };
    let w = rng.uniform();
    let vy = match kind {
        Kind::Settling => vp + (2.0 * rng.uniform() - 1.0) * log_uniform(rng, 1e-3, 1.0),
        _ if w < 0.2 => vp + (2.0 * rng.uniform() - 1.0) * log_uniform(rng, 1e-6, 1.0),
        _ if w < 0.3 => (2.0 * rng.uniform() - 1.0) * log_uniform(rng, 1e-6, 1.0),
        _ => 1000.0 * rng.uniform() - 500.0,
    };
    let cap = if rng.uniform() < 0.5 {
        NEVER
    } else {
        0.2 * rng.uniform()
    };
    State {
        piston,
        y: floor + RADIUS + gap,
        vy,
        g,
        gamma: match kind {
            Kind::Dragged => log_uniform(rng, 0.05, 50.0),
            _ => 0.0,
        },
        now,
        cap,
    }
}

/// The span the brute force scans when the search found nothing: up to the cap, up to
/// the disk falling below the piston's lowest point (every contact is before it), and at
/// most 5 s (or 20 periods without gravity).
fn horizon(s: &State) -> f64 {
    let p = &s.piston;
    let bottom = s.y - RADIUS;
    let below = if s.g > 0.0 || s.vy < 0.0 {
        s.fall(bottom + p.amp)
    } else {
        20.0 * 2.0 * std::f64::consts::PI / p.omega
    };
    let below = if below == NEVER {
        20.0 * 2.0 * std::f64::consts::PI / p.omega
    } else {
        below
    };
    s.cap.min(below * (1.0 + 1e-9) + 1e-12).min(5.0)
}

#[derive(Default, Debug)]
struct Tally {
    roots: usize,
    clear: usize,
    budget: usize,
}

/// Checks `count` random states of each kind from `seed`.
fn check(count: usize, seed: u64) -> Tally {
    let mut rng = SimRng::new(seed);
    let mut tally = Tally::default();
    // A dip this deep is a contact; the search's tolerance is PISTON_TOLERANCE.
    let depth = 4.0 * PISTON_TOLERANCE;
    for k in 0..count {
        let kind = [
            Kind::Driven,
            Kind::Settling,
            Kind::Weightless,
            Kind::Dragged,
        ][k % 4];
        let s = draw(&mut rng, kind);
        let flight = Flight {
            g: s.g,
            gamma: s.gamma,
        };
        let found = s.piston.search(s.y, s.vy, flight, s.now, s.cap);
        match found {
            Found::Root(t) => {
                tally.roots += 1;
                let (h, _) = s.gap(t);
                assert!(
                    h <= 2.0 * PISTON_TOLERANCE,
                    "false contact: gap {h:e} mm at {t} s, {s:?}"
                );
                assert!(t <= s.cap, "root past the cap: {t} > {}, {s:?}", s.cap);
                let first = s.brute_first(t, depth);
                assert!(
                    first == NEVER,
                    "missed first contact at {first} s, search said {t} s, {s:?}"
                );
            }
            Found::Budget(t) => {
                tally.budget += 1;
                let first = s.brute_first(t, depth);
                assert!(
                    first == NEVER,
                    "look-again time {t} s is past a contact at {first} s, {s:?}"
                );
            }
            Found::Clear => {
                tally.clear += 1;
                let end = horizon(&s);
                let first = s.brute_first(end, depth);
                assert!(
                    first == NEVER,
                    "missed contact at {first} s (scanned to {end} s), {s:?}"
                );
            }
        }
    }
    tally
}

/// 160 000 states (≥ 1e5) of the four kinds, 40 000 each (about a second).
#[test]
fn piston_search_matches_brute_force() {
    let tally = check(160_000, 1);
    eprintln!("{tally:?}");
    assert!(tally.roots > 20_000 && tally.clear > 20_000, "{tally:?}");
}

/// 1 200 000 states from another seed, the long version (ignored: run with `--ignored`;
/// `scripts/test` runs it in release, in its step of long tests).
#[test]
#[ignore = "long: about ten seconds"]
fn piston_search_matches_brute_force_long() {
    let tally = check(1_200_000, 2);
    eprintln!("{tally:?}");
    assert!(tally.roots > 200_000 && tally.clear > 200_000, "{tally:?}");
}
