//! A parameter change that has to wait: a piston low in its stroke cannot jump up into
//! the disks (a smaller amplitude, or a switch to a flat base at y = 0), so the change
//! waits until the piston has risen to the height the new base needs — less than one
//! period. A system on its own clock: at most one change waits (`Option<PendingChange>`);
//! it is due at [`PendingChange::due_time`], and applying it rebuilds the simulation.

use super::SystemEffect;
use crate::Simulation;
use crate::dynamics::NEVER;
use crate::effects::{Base, Effects};
use crate::params::{BaseModel, SimParams};

/// A change waiting for the piston.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PendingChange {
    /// The parameters to apply.
    pub params: SimParams,
    /// Height the piston must have reached first, mm: the new base's lowest point.
    pub safe_height: f64,
}

impl PendingChange {
    /// The wait that a change to `p` needs when the base is `base` at local time `now`
    /// (`None`: it can be applied at once).
    pub fn needed(base: Option<&Base>, p: &SimParams, now: f64) -> Option<Self> {
        if let Some(Base::Piston(old)) = base
            && old.omega > 0.0
            && old.amp > 0.0
        {
            let h = old.height(now);
            let safe = match p.base {
                BaseModel::Piston => -p.amp,
                _ => 0.0,
            };
            if h < safe - 1e-9 {
                return Some(Self {
                    params: *p,
                    safe_height: safe,
                });
            }
        }
        None
    }

    /// Local time at which the change is due with the base `base`, at local time `now`
    /// or later: at once if the piston is already high enough (or there is no piston
    /// any more), else the next time it rises through the safe height.
    pub fn due_time(&self, base: Option<&Base>, now: f64) -> f64 {
        match base {
            Some(Base::Piston(p)) => {
                if p.height(now) >= self.safe_height {
                    now
                } else {
                    p.next_rise(self.safe_height, now)
                }
            }
            _ => now,
        }
    }
}

impl SystemEffect for Option<PendingChange> {
    /// No change waits in a freshly built simulation (a new parameter set supersedes one
    /// that was waiting).
    fn start(_effects: &Effects, _now: f64) -> Self {
        None
    }

    /// Recomputed at every event from the piston's phase (not held), as the piston moves.
    #[inline(always)]
    fn next_time(&self, effects: &Effects, now: f64) -> f64 {
        match self {
            Some(change) => change.due_time(effects.base(), now),
            None => NEVER,
        }
    }

    fn run(self, sim: &mut Simulation) {
        if let Some(change) = self {
            sim.systems.pending_change = None;
            sim.apply_now(change.params);
        }
    }

    /// Nothing to move: its time follows the piston's phase, which the base keeps.
    fn rebase(&mut self, _shift: f64) {}
}
