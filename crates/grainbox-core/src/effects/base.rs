//! The base at y = 0: a thermal wall, a sinusoidal piston ([`Piston`]), or an elastic
//! floor. A local: its contact time, its bounce, and how a change of base model keeps
//! the piston's height continuous.

use super::local::{Bounce, LocalEffect, RestContact, Support, Touch};
use super::piston::{PISTON_TOLERANCE, Piston};
use super::restitution::Restitution;
use crate::disk::Disk;
use crate::dynamics::{NEVER, closes};
use crate::flight::Flight;
use crate::geometry::{Plane, RADIUS, Rect};
use crate::params::{BaseModel, SimParams};

/// Fraction of gravity by which a piston must still push up for a disk to come to rest
/// on it, and by which it must pull away for the disks at rest on it to be left behind.
/// At the moment it leaves its disks behind (the push crosses 0) the push is only
/// known to the round-off of the piston's phase (~1e-9 g after 64 s at 45 Hz): a disk
/// brought to rest there would be released at once and could land again at the same
/// instant, for ever.
pub const HOLD_PUSH: f64 = 1e-6;

/// The base model of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Base {
    /// A flat thermal wall at y = 0: the normal speed is redrawn from the flux-weighted
    /// Maxwellian at `temperature` (mm²/s², = v0²), the tangential one kept.
    Thermal {
        /// Wall temperature, mm²/s².
        temperature: f64,
    },
    /// A moving piston.
    Piston(Piston),
    /// A flat elastic floor at y = 0.
    Elastic,
}

impl Base {
    /// The base `p` asks for; `phase0` is the piston's phase at local time 0.
    pub fn new(p: &SimParams, phase0: f64) -> Self {
        match p.base {
            BaseModel::Thermal => Self::Thermal {
                temperature: p.v0_sq(),
            },
            BaseModel::Elastic => Self::Elastic,
            BaseModel::Piston => Self::Piston(Piston {
                amp: p.amp,
                omega: 2.0 * std::f64::consts::PI * p.freq,
                phase0,
                restitution: Restitution::new(p.alpha_b),
            }),
        }
    }

    /// The piston's phase at local time 0 (rad) for the base `p` asks for, replacing
    /// `old` at local time `now`, that keeps the piston's height continuous; from a flat
    /// floor a piston starts at height 0, rising.
    pub fn phase0_after(old: Option<&Self>, p: &SimParams, now: f64) -> f64 {
        let omega = 2.0 * std::f64::consts::PI * p.freq;
        let phase = match old {
            Some(Self::Piston(old)) if p.base == BaseModel::Piston => {
                old.matching_phase(p.amp, now)
            }
            _ => 0.0,
        };
        phase - omega * now
    }

    /// Height of the base surface at local time `t`, mm.
    #[inline]
    pub fn height(&self, t: f64) -> f64 {
        match self {
            Self::Piston(piston) => piston.height(t),
            _ => 0.0,
        }
    }

    /// Velocity of the base surface at local time `t`, mm/s.
    #[inline]
    pub fn velocity(&self, t: f64) -> f64 {
        match self {
            Self::Piston(piston) => piston.velocity(t),
            _ => 0.0,
        }
    }

    /// Height, velocity and acceleration of the surface at local time `t` (mm, mm/s,
    /// mm/s²), from one sine and one cosine.
    #[inline]
    pub fn motion(&self, t: f64) -> (f64, f64, f64) {
        match self {
            Self::Piston(piston) => piston.motion(t),
            _ => (0.0, 0.0, 0.0),
        }
    }

    /// Bound on the magnitude of the surface's acceleration, mm/s² (0 for a fixed floor).
    #[inline]
    pub fn max_acceleration(&self) -> f64 {
        match self {
            Self::Piston(piston) => piston.max_acceleration(),
            _ => 0.0,
        }
    }

    /// The exact integrals over `span` = (t0, t1) (local s) of the kinetic energy and of
    /// the heights of `riding` disks at rest on the surface, `frame_height` mm above it
    /// in all: (∫ Σ|v|²/2 dt mm²/s, ∫ Σ y dt mm·s); `None` for a surface that does not
    /// move (the sums are constant).
    #[inline]
    pub fn riding_integrals(
        &self,
        riding: f64,
        frame_height: f64,
        span: (f64, f64),
    ) -> Option<(f64, f64)> {
        match self {
            Self::Piston(piston) => piston.riding_integrals(riding, frame_height, span.0, span.1),
            _ => None,
        }
    }

    /// Whether the surface moves, carrying the disks at rest on it up and down (a
    /// piston); disks at rest on a fixed floor stay where they are.
    #[inline]
    pub fn carries_resting(&self) -> bool {
        matches!(self, Self::Piston(_))
    }

    /// Local time of the next moment at or after `now` (s) at which the surface passes
    /// height `h` (mm) moving up (`rising`) or down, s; [`NEVER`] for a
    /// surface that does not move or does not pass `h`. A disk at rest at `y_frame` mm
    /// above the surface reaches height y when the surface passes y − `y_frame`.
    #[inline]
    pub fn next_pass(&self, h: f64, rising: bool, now: f64) -> f64 {
        match self {
            Self::Piston(piston) => piston.next_pass(h, rising, now),
            _ => NEVER,
        }
    }

    /// Local time at or after `now` (s) at which the surface next leaves the disks at
    /// rest on it behind under gravity `g` (mm/s²) and the drag rate `gamma` (1/s: the
    /// exact friction's, 0 without it), s: when it decelerates faster than g
    /// by [`HOLD_PUSH`]·g (with the drag on a disk riding it, under exact friction), so
    /// that the disks it leaves, moving with it, draw away from it at once (at exactly g
    /// the two accelerations agree to their round-off, and the contact search could see
    /// the disk pressed on still). Never for a fixed floor.
    pub fn next_release(&self, g: f64, gamma: f64, now: f64) -> f64 {
        match self {
            Self::Piston(piston) if gamma == 0.0 => {
                let h = piston.release_height(g) * (1.0 + HOLD_PUSH);
                piston.next_pass(h, true, now)
            }
            Self::Piston(piston) => {
                // Under drag the push g + a_p + γ·v_p = g − A·ω·√(ω² + γ²)·sin(θ − δ),
                // δ = atan(γ/ω), falls to −HOLD_PUSH·g at θ = δ + asin(·): past the top
                // of the stroke when δ is large (the piston then passes that height
                // falling).
                let (a, w) = (piston.amp, piston.omega);
                let reach = a * w * libm::sqrt(w * w + gamma * gamma);
                let need = g * (1.0 + HOLD_PUSH);
                if need >= reach || reach.is_nan() {
                    return NEVER;
                }
                let theta = libm::atan2(gamma, w) + libm::asin(need / reach);
                piston.next_pass(a * libm::sin(theta), libm::cos(theta) > 0.0, now)
            }
            _ => NEVER,
        }
    }

    /// How hard gravity `g` presses a disk riding the surface onto it at local time `t`,
    /// mm/s²: g plus the surface's upward acceleration, plus `gamma`·v_p under exact
    /// friction (`gamma` the drag rate, 1/s)
    /// (a piston decelerating faster than that leaves a disk behind: ≤ 0).
    #[inline]
    pub fn push(&self, g: f64, gamma: f64, t: f64) -> f64 {
        match self {
            Self::Piston(piston) if gamma == 0.0 => g + piston.acceleration(t),
            // A disk riding it moves with it: the drag −γ·v_p acts on it too.
            Self::Piston(piston) => g + piston.acceleration(t) + gamma * piston.velocity(t),
            _ => g,
        }
    }

    /// Highest the surface ever is, mm.
    pub fn highest(&self) -> f64 {
        match self {
            Self::Piston(piston) => piston.amp,
            _ => 0.0,
        }
    }

    /// Lowest the surface ever is, mm.
    pub fn lowest(&self) -> f64 {
        match self {
            Self::Piston(piston) => -piston.amp,
            _ => 0.0,
        }
    }
}

impl LocalEffect for Base {
    #[inline(always)]
    fn contact_time(&self, d: &Disk, flight: Flight, now: f64, cap: f64) -> f64 {
        match self {
            Self::Piston(piston) => piston.contact_time(d.y, d.vy, flight, now, cap),
            _ => flight.plane_time(d.y - RADIUS, d.vy, -flight.g),
        }
    }

    /// v_x is kept; the new v_y depends on the model: redrawn (thermal), reversed
    /// (elastic), or reflected with α_b in the piston's frame. The elastic floor and the
    /// piston report themselves as the support, so that a disk slower than the rest speed
    /// comes to rest on them; the thermal wall never holds a disk (each contact draws a
    /// fresh speed). A piston search that stopped short (a time to look again) finds the
    /// disk not touching, or already moving away, and does nothing.
    fn bounce(&self, touch: Touch<'_>) -> Option<Bounce> {
        let Touch {
            vx,
            vy,
            y,
            g,
            gamma,
            now,
            since,
            guard,
            rng,
            ..
        } = touch;
        match self {
            Self::Thermal { temperature } => {
                crate::evals::count_eval!(crate::evals::Eval::ThermalDraw);
                Some(Bounce {
                    v: (
                        vx,
                        rng.wall_flux_speed(*temperature).max(guard.floor_speed(g)),
                    ),
                    support: None,
                })
            }
            Self::Elastic => Some(Bounce {
                v: (vx, -vy),
                support: Some(Support {
                    normal: (0.0, 1.0),
                    velocity: (0.0, 0.0),
                    push: g,
                }),
            }),
            Self::Piston(piston) => {
                let gap = y - RADIUS - piston.height(now);
                // How hard the disk is pressed onto the piston: gravity and the piston's
                // acceleration, and under drag γ·v_y (drag slows a rising disk more than
                // gravity alone: it presses it onto a piston that decelerates faster than
                // g). The gap's curvature is −push, as the search sees it.
                let push = if gamma == 0.0 {
                    g + piston.acceleration(now)
                } else {
                    g + piston.acceleration(now) + gamma * vy
                };
                let vp = piston.velocity(now);
                let rel = vy - vp;
                // Not touching (a time to look again), or moving away (the search's own
                // test): nothing happens.
                let flight = Flight { g, gamma };
                let curvature = flight.vertical_acceleration_bound(vy) + piston.max_acceleration();
                if !closes(
                    (gap - PISTON_TOLERANCE, rel, -push),
                    curvature,
                    PISTON_TOLERANCE,
                ) {
                    return None;
                }
                let out = if rel < 0.0 {
                    -piston.restitution.coefficient(guard, -rel, since) * rel
                } else {
                    rel
                };
                Some(Bounce {
                    v: (vx, vp + out),
                    support: Some(Support {
                        normal: (0.0, 1.0),
                        velocity: (0.0, vp),
                        push,
                    }),
                })
            }
        }
    }

    /// The elastic floor holds a disk at rest; the piston too while it pushes (its
    /// deceleration below g, by more than [`HOLD_PUSH`]); the thermal wall never.
    fn rest_contact(
        &self,
        _x: f64,
        y: f64,
        flight: Flight,
        now: f64,
        touch: f64,
        _moving: bool,
    ) -> RestContact {
        if matches!(self, Self::Thermal { .. }) || y - RADIUS - self.height(now) > touch {
            return RestContact::None;
        }
        if self.push(flight.g, flight.gamma, now) > HOLD_PUSH * flight.g {
            RestContact::Holds((0.0, 1.0))
        } else {
            RestContact::Forbids
        }
    }

    /// Rows that reach down to within `reach` of the surface's highest position.
    fn reaches(&self, cell: &Rect, reach: f64) -> bool {
        cell.y_lo <= self.highest() + reach
    }

    fn centre_limit(&self) -> Plane {
        Plane {
            nx: 0.0,
            ny: 1.0,
            c: -(self.lowest() + RADIUS),
        }
    }

    fn names(&self, names: &mut Vec<&'static str>) {
        names.push(match self {
            Self::Thermal { .. } => "thermal-base",
            Self::Piston(_) => "piston-base",
            Self::Elastic => "elastic-base",
        });
    }

    fn rebase(&mut self, shift: f64) {
        if let Self::Piston(piston) = self {
            piston.rebase(shift);
        }
    }
}
