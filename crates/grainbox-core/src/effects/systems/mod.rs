//! Systems (DynamO's name): effects on their own clock rather than at a disk's contact —
//! a parameter change waiting for the piston, the piston leaving the disks at rest on it
//! behind, the ticks of the paper's time-stepped friction. Each is one file of this folder
//! that implements [`SystemEffect`]: its state when the simulation is (re)built, the local
//! time of its next event, what it does then, and how its times follow a shift of the
//! local time origin. The scheduler ([`crate::Simulation`]) asks [`Systems`] for the
//! earliest time and runs the one that is due; it knows none of them by name.
//!
//! Every registered system is always present (a field of [`Systems`], held inline); one
//! that is off or has nothing to do answers [`NEVER`], so it costs one comparison per
//! event and schedules nothing.
//!
//! # Adding a system
//! Write its file (a `Copy` type implementing [`SystemEffect`]) and add one line to the
//! `register_systems!` list below (its field, its type, its doc). Its place in the list is
//! its turn when several systems are due at once.

mod friction_ticker;
mod pending_change;
mod piston_release;

pub use friction_ticker::FrictionTicker;
pub use pending_change::PendingChange;
pub use piston_release::PistonRelease;

use super::Effects;
use crate::dynamics::NEVER;
use crate::simulation::Simulation;

/// What every system provides to the scheduler. Times are local times (s since the
/// simulation's time origin, which [`SystemEffect::rebase`] moves).
pub trait SystemEffect: Copy {
    /// The system as the simulation is built or rebuilt (a new parameter set) with the
    /// effects `effects`, at local time `now` s.
    fn start(effects: &Effects, now: f64) -> Self;

    /// Local time of its next event, s: `now` or later when it is due, [`NEVER`] when it
    /// has nothing to do. Asked before every event, with the effects in force and the
    /// local time `now` s: keep it a few loads and comparisons.
    fn next_time(&self, effects: &Effects, now: f64) -> f64;

    /// Runs its event at the simulation's current time (it is due). `self` is a copy:
    /// the system keeps its new state (its next time) in its field of `sim.systems`.
    fn run(self, sim: &mut Simulation);

    /// The local time origin moves forward by `shift` s: times it holds move back by as
    /// much.
    fn rebase(&mut self, shift: f64);
}

/// Declares the registered systems: the [`Systems`] struct (one field per system, in list
/// order) and its calls to each system, unrolled in that order (no loop, no trait objects).
macro_rules! register_systems {
    ($($field:ident: $ty:ty, $doc:literal;)+) => {
        /// The systems of a simulation, one field per registered system, held inline. When
        /// several are due at once they run one per system event, in field order.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Systems {
            $(#[doc = $doc] pub $field: $ty,)+
        }

        impl Systems {
            /// Every system as it starts with the effects `effects` at local time `now` s
            /// (see [`SystemEffect::start`]).
            pub fn start(effects: &Effects, now: f64) -> Self {
                Self {
                    $($field: <$ty as SystemEffect>::start(effects, now),)+
                }
            }

            /// Local time of the earliest system event, s ([`NEVER`]: none), with the
            /// effects `effects` at local time `now` s. On the event loop's hot path:
            /// one comparison per system.
            #[inline(always)]
            pub fn next_time(&self, effects: &Effects, now: f64) -> f64 {
                let mut next = NEVER;
                $(
                    let t = SystemEffect::next_time(&self.$field, effects, now);
                    if t < next {
                        next = t;
                    }
                )+
                next
            }

            /// Runs the first system, in registration order, that is due at the current
            /// time of `sim` (none, if none is).
            pub(crate) fn run_due(sim: &mut Simulation) {
                $(
                    if SystemEffect::next_time(&sim.systems.$field, &sim.effects, sim.now)
                        <= sim.now
                    {
                        let system = sim.systems.$field;
                        return SystemEffect::run(system, sim);
                    }
                )+
            }

            /// The local time origin moves forward by `shift` s (see
            /// [`SystemEffect::rebase`]).
            pub fn rebase(&mut self, shift: f64) {
                $(SystemEffect::rebase(&mut self.$field, shift);)+
            }
        }
    };
}

// The registration: one line per system. The order is the order in which systems that are
// due at the same time run: a waiting change first (it rebuilds everything), then the
// release of the disks at rest, then a friction tick.
register_systems! {
    pending_change: Option<PendingChange>, "A parameter change waiting for the piston to rise to a safe height.";
    piston_release: PistonRelease, "The piston leaving the disks at rest on it behind.";
    friction_ticker: FrictionTicker, "The ticks of the time-stepped friction.";
}
