//! What grainbox measures on a running simulation, apart from the physics: time-averaged
//! hydrodynamic fields with their standard errors ([`fields`]), the moment a gas has
//! relaxed and averaging may start ([`relaxation`]), the convection analysis of the
//! fields ([`analysis`]), how good a velocity picture is ([`picture`]), what part of the
//! maps is worth showing ([`display`]), the comparison of two sets of maps
//! ([`compare`]) and the recent paths of a few disks ([`tracers`]).
//!
//! These only consume a [`grainbox_core::Simulation`] (through its [`grainbox_core::Sampler`]
//! hook and its read access); nothing here changes a trajectory.
//!
//! Units as in the core: mm, s, mm/s; temperature per degree of freedom,
//! T = ⟨|v − u|²⟩ / 2 (mm²/s²).

pub mod analysis;
pub mod bias;
pub mod compare;
pub mod display;
pub mod fields;
mod pair;
pub mod picture;
pub mod relaxation;
pub mod tracers;

pub use pair::Pair;
