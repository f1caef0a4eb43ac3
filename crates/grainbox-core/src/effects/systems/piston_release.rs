//! The piston leaving the disks at rest on it behind: disks at rest move with the base
//! (`resting.rs`), but a piston that decelerates faster than gravity pulls away from
//! them, and at that moment they all take off with its velocity. A system on its own
//! clock: scheduled when the first disk comes to rest, idle when none is at rest.

use super::SystemEffect;
use crate::Simulation;
use crate::dynamics::NEVER;
use crate::effects::Effects;

/// When the piston next leaves the disks at rest on it behind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PistonRelease {
    /// Local time of the release, s ([`NEVER`]: no disk at rest, or a base that never
    /// leaves them behind).
    next: f64,
}

impl PistonRelease {
    /// The first disk has come to rest at local time `now` s: the release is due when the
    /// base of `effects` next leaves it behind ([`crate::effects::Base::next_release`]).
    /// Never without a base that moves.
    pub fn first_at_rest(&mut self, effects: &Effects, now: f64) {
        self.next = effects.base().map_or(NEVER, |b| {
            b.next_release(effects.gravity, effects.flight().gamma, now)
        });
    }

    /// No disk is at rest any more: nothing to release.
    pub fn none_at_rest(&mut self) {
        self.next = NEVER;
    }
}

impl SystemEffect for PistonRelease {
    /// No disk is at rest in a freshly built simulation.
    fn start(_effects: &Effects, _now: f64) -> Self {
        Self { next: NEVER }
    }

    #[inline(always)]
    fn next_time(&self, _effects: &Effects, _now: f64) -> f64 {
        self.next
    }

    /// Every disk at rest takes off (the last one sets the release idle).
    fn run(self, sim: &mut Simulation) {
        sim.release_all();
    }

    fn rebase(&mut self, shift: f64) {
        self.next -= shift;
    }
}
