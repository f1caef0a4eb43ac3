//! The physics a scene is made of, assembled per parameter set (DynamO's shape: an
//! interaction for disk pairs, locals for the walls and the base, systems on their own
//! clock). One file per effect, each with its contact time, its response and its names;
//! the scheduler ([`crate::Simulation`]) loops over the locals without knowing any of
//! them by name. An effect that is
//! off is absent or an enum variant that does nothing, so it costs nothing on the event
//! loop's hot path.
//!
//! - the **interaction**: [`DiskDisk`] (`disk_disk.rs`), disk pairs found through the
//!   cell grid;
//! - **locals** ([`local`] registers them): [`SideWall`] (`side_wall.rs`, twice: left and
//!   right), [`TopWall`] (`top_wall.rs`, absent with an open top), [`Base`] (`base.rs`:
//!   thermal wall, [`Piston`] in `piston.rs`, or elastic floor). The scene's list is
//!   [`Locals`], built in [`Effects::new`]; each cell of the grid knows which of them a
//!   disk in it can reach.
//! - **systems** on their own clock ([`systems`] registers them): a [`PendingChange`]
//!   waiting for the piston (`pending_change.rs`), the [`PistonRelease`] of the disks at
//!   rest on it (`piston_release.rs`), and the [`FrictionTicker`] of a time-stepped
//!   [`Friction`] (`friction_ticker.rs`), all in `systems/`; the simulation holds them as
//!   [`Systems`];
//! - the **flight** between events ([`crate::flight::Flight`]): a parabola, or the
//!   closed-form flight under linear drag when [`Friction`] is exact (`friction.rs`).
//!
//! How each effect of a scene is assembled, and what it costs when off:
//! - **gravity** (`g_eff`): a number in the flight formulas; 0 gives straight flights
//!   through the same code (no branch).
//! - **disk-disk inelasticity** (`alpha` < 1) and **side-wall inelasticity**
//!   (`alpha_w` < 1): [`Restitution::Elastic`] when α = 1, which returns 1 without
//!   looking at the collapse guards.
//! - **tilted walls** (`wall_angle` ≠ 0): the side walls are planes either way; a lean only
//!   changes their normals, so there is no code to switch off.
//! - **base** (`base`): one [`Base`] variant; only the piston runs a root finder.
//! - **top wall** (`top`): present or absent from the list of locals.
//! - **collapse guards** (`tc`, `v_el`): consulted only by dissipative contacts, so an
//!   elastic scene never evaluates them; `tc = v_el = 0` switches them off.
//! - **friction** (`friction` > 0): exact (`friction_dt` = 0) it is a rate in the flight
//!   formulas, behind one branch that a scene without it always takes the same way;
//!   time-stepped, a ticker on its own clock. `None` changes no flight and schedules no
//!   event.
//! - **field sampling**: a [`crate::Sampler`] the caller hands to
//!   [`crate::Simulation::run`]; without one the loop never stops for it
//!   ([`FIELD_SAMPLING`] is its name in summaries).

mod base;
mod disk_disk;
mod friction;
mod guard;
pub mod local;
mod piston;
mod restitution;
mod side_wall;
pub mod systems;
mod top_wall;

pub use base::{Base, HOLD_PUSH};
pub use disk_disk::{DiskDisk, RESTING_PAIR_STEPS, RESTING_PAIR_TOLERANCE, RestingPair};
pub use friction::Friction;
pub use guard::{CollapseGuard, ELASTIC_REST_SPEED, MIN_HOP};
pub use local::{
    Bounce, Local, LocalEffect, LocalKind, Locals, MAX_LOCALS, PerLocalKind, RestContact, Slot,
    Support, Touch,
};
pub use piston::{PISTON_STEPS, PISTON_TOLERANCE, Piston};
pub use restitution::Restitution;
pub use side_wall::SideWall;
pub use systems::{FrictionTicker, PendingChange, PistonRelease, SystemEffect, Systems};
pub use top_wall::TopWall;

use crate::flight::Flight;
use crate::geometry::BoxGeometry;
use crate::params::{BaseModel, SimParams};

/// Name of the field-sampling effect in summaries and benchmarks: it lives with the
/// caller (grainbox-measure's `FieldSampler`), not in [`Effects`].
pub const FIELD_SAMPLING: &str = "field-sampling";

/// Every effect of a run, built from its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Effects {
    /// Effective gravity along −y, mm/s² (0: off, straight flights).
    pub gravity: f64,
    /// Disk-disk collisions (the interaction).
    pub disk_disk: DiskDisk,
    /// The collapse guards (TC model and elastic-velocity threshold).
    pub guard: CollapseGuard,
    /// The walls and the base, in the order their contacts are tested.
    pub locals: Locals,
    /// Friction during flight (exact or time-stepped), when γ > 0.
    pub friction: Option<Friction>,
    /// Whether disks may come to rest (`resting.rs`): resting contacts on (`rest`),
    /// gravity on, and something that can hold a disk up (a base that is not the thermal
    /// wall, or leaning side walls): with a thermal base between vertical walls no disk
    /// can ever rest, and the resting code is skipped. In an elastic scene only a disk at
    /// rest to round-off rests.
    pub resting: bool,
    /// How disks fly between events ([`Effects::flight`]), fixed with the effects.
    flight: Flight,
}

impl Effects {
    /// The effects `p` calls for in the box `geom`; `piston_phase` is the piston's phase
    /// at local time 0.
    pub fn new(p: &SimParams, geom: &BoxGeometry, piston_phase: f64) -> Self {
        let side = Restitution::new(p.alpha_w);
        let mut locals = Locals::default();
        for plane in [geom.left, geom.right] {
            locals.push(Local::SideWall(SideWall {
                plane,
                restitution: side,
            }));
        }
        if let Some(plane) = geom.top {
            locals.push(Local::TopWall(TopWall { plane }));
        }
        locals.push(Local::Base(Base::new(p, piston_phase)));
        let friction = (p.friction > 0.0).then(|| Friction::new(p.friction, p.friction_dt));
        Self {
            gravity: p.g_eff(),
            disk_disk: DiskDisk {
                restitution: Restitution::new(p.alpha),
            },
            guard: CollapseGuard::new(p.tc, p.v_el, p.dissipative()),
            locals,
            friction,
            resting: p.rest
                && p.g_eff() > 0.0
                && (p.base != BaseModel::Thermal || p.wall_angle != 0.0),
            flight: Flight {
                g: p.g_eff(),
                gamma: friction.map_or(0.0, |f| f.drag()),
            },
        }
    }

    /// How disks fly between events: gravity, and the exact friction's drag if on.
    #[inline(always)]
    pub fn flight(&self) -> Flight {
        self.flight
    }

    /// The base, if the scene has one.
    pub fn base(&self) -> Option<&Base> {
        self.locals.iter().find_map(|l| match l {
            Local::Base(b) => Some(b),
            _ => None,
        })
    }

    /// The base if it moves, carrying the disks at rest on it ([`Base::carries_resting`]:
    /// a piston); `None` for a fixed floor or no base.
    #[inline]
    pub fn moving_base(&self) -> Option<&Base> {
        self.base().filter(|b| b.carries_resting())
    }

    /// Names of the effects that are on, for summaries and the effects benchmark: the
    /// locals' in registration order ([`LocalKind::ALL`]), each name once.
    pub fn active(&self) -> Vec<&'static str> {
        let mut names = vec!["disk-disk"];
        if self.gravity != 0.0 {
            names.push("gravity");
        }
        if self.disk_disk.restitution.is_dissipative() {
            names.push("disk-disk-inelasticity");
        }
        let mut local_names = Vec::new();
        for kind in LocalKind::ALL {
            for local in self.locals.iter().filter(|l| l.kind() == kind) {
                local.names(&mut local_names);
            }
        }
        for name in local_names {
            if !names.contains(&name) {
                names.push(name);
            }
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
