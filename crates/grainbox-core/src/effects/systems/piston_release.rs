//! The piston leaving the disks at rest on it behind: disks at rest move with the base
//! (`resting.rs`), but a piston that decelerates faster than gravity pulls away from
//! them, and at that moment they all take off with its velocity. A system on its own
//! clock: scheduled when the first disk comes to rest, idle when none is at rest.

use super::SystemEffect;
use crate::Simulation;
use crate::dynamics::NEVER;
use crate::effects::{Effects, HOLD_PUSH};

/// When the piston next leaves the disks at rest on it behind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PistonRelease {
    /// Local time of the release, s ([`NEVER`]: no disk at rest, or a base that never
    /// leaves them behind).
    next: f64,
}

impl PistonRelease {
    /// The first disk has come to rest at local time `now` s: the release is due when the
    /// piston of `effects` next decelerates faster than gravity by [`HOLD_PUSH`]·g, so
    /// that the disks it leaves, moving with it, draw away from it at once (at exactly g
    /// the two accelerations agree to their round-off, and the contact search could see
    /// the disk pressed on still). Never without a piston.
    pub fn first_at_rest(&mut self, effects: &Effects, now: f64) {
        self.next = match effects.base().and_then(|b| b.piston()) {
            Some(p) => {
                let h = p.release_height(effects.gravity) * (1.0 + HOLD_PUSH);
                p.next_pass(h, true, now)
            }
            None => NEVER,
        };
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
