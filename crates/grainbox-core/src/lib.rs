//! grainbox's simulation core: an exact event-driven molecular dynamics (EDMD) of
//! inelastic hard disks under gravity in a vibrated box.
//!
//! # Conventions
//! - Lengths in mm (one disk diameter σ = 1 mm), time in s, velocities in mm/s, mass 1.
//! - x runs from the left wall (x = 0) to the right (x = `lx`); y runs up from the base
//!   (y = 0) to the top wall (y = `ly`). Gravity points towards −y.
//!
//! A crate of its own, so that "the core has no UI" is a rule of the compiler: it depends
//! on no UI or web crate. Plain `f64`, deterministic for a given seed (one PCG stream,
//! `libm` for every transcendental function), identical on native and wasm32.
//!
//! # Shape
//! One scheduler ([`Simulation`]) with effects around it, after DynamO:
//! - the **interaction**: disk-disk collisions with restitution α ([`effects`]);
//! - **locals**, one file each: the side walls (α_w), the top wall, the base (thermal
//!   wall, piston or elastic floor); the scheduler loops over a scene's list of them;
//! - a **global**: the cell grid ([`cells`]), whose crossings are events;
//! - **systems** on their own clock, one file each ([`effects::systems`] registers them):
//!   deferred piston changes, the piston leaving disks at rest behind, the friction
//!   ticker; and the caller's [`Sampler`]s.
//!
//! Every disk has one pending event in a calendar queue ([`calendar`]); events predicted
//! against a partner that has since changed are discarded lazily by collision counters.
//! Disks are only moved at their own events (local clocks).

// crates/clippy.toml bans std's transcendental functions from the core (libm only); the
// unit tests may check against them.
#![cfg_attr(test, allow(clippy::disallowed_methods))]

pub mod calendar;
pub mod cells;
mod changes;
pub mod counters;
pub mod disk;
pub mod dynamics;
pub mod effects;
pub mod evals;
#[cfg(feature = "event-timing")]
pub mod event_timing;
pub mod flight;
pub mod geometry;
pub mod jam;
// The binary heap the calendar queue replaced: the reference of the calendar's tests and
// of `grainbox bench core --only queue`, not part of the core's API.
#[cfg(any(test, feature = "reference-heap"))]
#[doc(hidden)]
pub mod heap;
pub mod observables;
pub mod params;
pub mod placement;
mod predict;
mod resting;
pub mod rng;
pub mod scenes;
mod simulation;
pub mod stall;
pub mod validate;

pub use counters::EventCounters;
pub use params::{
    BaseModel, Gravity, ParamError, ParamKey, ParamValue, Setting, SimParams, TopModel,
};
pub use scenes::Scene;
pub use simulation::{Impulses, NoSampler, RunEnd, Sampler, Simulation};
pub use stall::Stall;
pub use validate::Validation;
