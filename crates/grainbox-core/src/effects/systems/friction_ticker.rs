//! The ticks of the paper's time-stepped friction (`friction_dt` > 0, see
//! [`crate::effects::Friction`]): every `dt` s every velocity is multiplied by
//! exp(−γ·dt) and every disk is re-predicted. A system on its own clock; idle with exact
//! friction or none.

use super::SystemEffect;
use crate::Simulation;
use crate::dynamics::NEVER;
use crate::effects::{Effects, Friction};

/// The time-stepped friction's clock and its factor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionTicker {
    /// Local time of the next tick, s ([`NEVER`]: no ticks).
    next: f64,
    /// Time between ticks, s.
    dt: f64,
    /// Velocity factor per tick, exp(−γ·dt) (dimensionless).
    factor: f64,
}

impl SystemEffect for FrictionTicker {
    /// The first tick comes `dt` s after `now` when the friction of `effects` is
    /// time-stepped; none otherwise.
    fn start(effects: &Effects, now: f64) -> Self {
        match effects.friction {
            Some(Friction::Stepped { dt, factor, .. }) => Self {
                next: now + dt,
                dt,
                factor,
            },
            _ => Self {
                next: NEVER,
                dt: NEVER,
                factor: 1.0,
            },
        }
    }

    #[inline(always)]
    fn next_time(&self, _effects: &Effects, _now: f64) -> f64 {
        self.next
    }

    /// One tick at the current time: every velocity times exp(−γ·dt); the next tick
    /// `dt` s later.
    fn run(self, sim: &mut Simulation) {
        crate::evals::count_eval!(crate::evals::Eval::FrictionTick);
        let factor = self.factor;
        sim.change_all_velocities(|vx, vy| (vx * factor, vy * factor));
        sim.systems.friction_ticker.next = sim.now + self.dt;
    }

    fn rebase(&mut self, shift: f64) {
        self.next -= shift;
    }
}
