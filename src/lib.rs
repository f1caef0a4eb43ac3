//! grainbox: an exact event-driven simulation of inelastic hard disks under gravity in a
//! vibrated box, and an egui app that shows the convection it makes.
//!
//! # Conventions
//! - Lengths in mm (one disk diameter σ = 1 mm), time in s, velocities in mm/s, mass 1.
//! - x runs from the left wall (x = 0) to the right (x = `lx`); y runs up from the base
//!   (y = 0) to the top wall (y = `ly`). Gravity points towards −y.
//! - Temperature is per degree of freedom and mass-free: T = ⟨|v − u|²⟩ / 2 (mm²/s²).
//!
//! # Layers
//! - [`grainbox_core`] (its own crate) is the physics: plain f64, seeded, no UI or web
//!   crates, the same on native and wasm32.
//! - [`grainbox_measure`] (its own crate) measures a running simulation: fields, their
//!   errors, the convection analysis.
//! - [`app`] is the egui app on top of them; [`palette`] the colours its maps and the
//!   command line's pictures share.
//! - On native builds, [`cli`] is the command line and `snapshot` renders the app
//!   headless (tests, `grainbox snapshot`).

pub mod app;
pub mod map_scale;
pub mod palette;

#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
#[cfg(not(target_arch = "wasm32"))]
pub mod snapshot;

pub use app::GrainboxApp;
pub use grainbox_core;
pub use grainbox_measure;
