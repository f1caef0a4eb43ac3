//! The physics a scene is made of, assembled per parameter set (DynamO's shape: an
//! interaction for disk pairs, locals for the walls and the base, systems on their own
//! clock). An effect that is off is an enum variant that does nothing, so it costs
//! nothing on the event loop's hot path.

mod base;
mod friction;
mod guard;
mod restitution;

pub use base::{Base, Piston};
pub use friction::Friction;
pub use guard::CollapseGuard;
pub use restitution::Restitution;

use super::params::SimParams;

/// Every effect of a run, built from its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Effects {
    /// Effective gravity along −y, mm/s² (0: off, straight flights).
    pub gravity: f64,
    /// Disk-disk collisions.
    pub pair: Restitution,
    /// Disk-side-wall contacts.
    pub side_walls: Restitution,
    /// The base.
    pub base: Base,
    /// Whether there is a top wall.
    pub top: bool,
    /// The collapse guards (TC model and elastic-velocity threshold).
    pub guard: CollapseGuard,
    /// Friction during flight (time-stepped), when γ > 0.
    pub friction: Option<Friction>,
}

impl Effects {
    /// The effects `p` calls for; `piston_phase` is the piston's phase at local time 0.
    pub fn new(p: &SimParams, piston_phase: f64) -> Self {
        Self {
            gravity: p.gravity(),
            pair: Restitution::new(p.alpha),
            side_walls: Restitution::new(p.alpha_w),
            base: Base::new(p, piston_phase),
            top: p.top == super::params::TopModel::Wall,
            guard: CollapseGuard::new(p.tc, p.v_el),
            friction: (p.friction > 0.0).then(|| Friction::new(p.friction, p.friction_dt)),
        }
    }

    /// Names of the effects that are on, for summaries and the effects benchmark.
    pub fn active(&self) -> Vec<&'static str> {
        let mut names = vec!["disk-disk"];
        if self.gravity != 0.0 {
            names.push("gravity");
        }
        if self.pair.is_dissipative() {
            names.push("disk-disk-inelasticity");
        }
        if self.side_walls.is_dissipative() {
            names.push("side-wall-inelasticity");
        }
        names.push(match self.base {
            Base::Thermal { .. } => "thermal-base",
            Base::Piston(_) => "piston-base",
            Base::Elastic => "elastic-base",
        });
        if self.top {
            names.push("top-wall");
        }
        if self.guard.is_active() {
            names.push("collapse-guards");
        }
        if self.friction.is_some() {
            names.push("friction");
        }
        names
    }
}
