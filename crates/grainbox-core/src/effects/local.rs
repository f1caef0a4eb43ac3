//! Locals (DynamO's name): effects fixed in space that a disk touches on its own — the
//! side walls, the top wall, the base. Each is one file of [`crate::effects`] that
//! implements [`LocalEffect`]: its contact time, its bounce, which cells it can be reached
//! from, where it leaves room for disk centres, and its names. The scheduler only loops
//! over the [`Locals`] of a scene; it knows none of them by name.
//!
//! # Adding a local
//! Write its file (a type implementing [`LocalEffect`]), add one line to the
//! `register_locals!` list below (its kind, its type, its counter name), and push it in
//! [`crate::effects::Effects::new`] when the parameters ask for it.

use super::base::Base;
use super::guard::CollapseGuard;
use super::side_wall::SideWall;
use super::top_wall::TopWall;
use crate::disk::Disk;
use crate::flight::Flight;
use crate::geometry::{Plane, Rect};
use crate::rng::SimRng;

/// Most locals in one scene: each has one bit in the cell grid's near masks
/// ([`crate::cells::CellGrid::near`], a `u8`).
pub const MAX_LOCALS: usize = 8;

/// The position of a local in its scene's [`Locals`] (0 to [`MAX_LOCALS`] − 1): an enum
/// rather than a number so that an [`crate::disk::EventKind`] holding one stays one byte.
#[repr(u8)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Slot {
    S0,
    S1,
    S2,
    S3,
    S4,
    S5,
    S6,
    S7,
}

impl Slot {
    /// Every slot, in order.
    pub const ALL: [Self; MAX_LOCALS] = [
        Self::S0,
        Self::S1,
        Self::S2,
        Self::S3,
        Self::S4,
        Self::S5,
        Self::S6,
        Self::S7,
    ];

    /// The slot of position `k` (taken modulo [`MAX_LOCALS`]).
    #[inline(always)]
    pub fn new(k: usize) -> Self {
        Self::ALL[k % MAX_LOCALS]
    }

    /// Its position.
    #[inline(always)]
    pub fn index(self) -> usize {
        self as usize
    }
}

/// A disk at the moment it touches a local, with what a bounce may depend on.
pub struct Touch<'a> {
    /// Centre x of the disk, mm.
    pub x: f64,
    /// Centre y of the disk, mm.
    pub y: f64,
    /// Velocity x of the disk, mm/s.
    pub vx: f64,
    /// Velocity y of the disk, mm/s.
    pub vy: f64,
    /// Gravity along −y, mm/s².
    pub g: f64,
    /// Drag rate of the flight (exact friction), 1/s; 0 without.
    pub gamma: f64,
    /// Local time of the contact, s.
    pub now: f64,
    /// Time since the disk's last collision, s (for the TC guard).
    pub since: f64,
    /// The collapse guards.
    pub guard: &'a CollapseGuard,
    /// The run's random stream (a thermal wall draws from it).
    pub rng: &'a mut SimRng,
}

/// A support that a bounce pressed the disk against: what the resting-contact treatment
/// and the hop guard ([`crate::effects::CollapseGuard::rest_speed`]) need to know.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Support {
    /// Unit normal of the support, pointing to the disk.
    pub normal: (f64, f64),
    /// Velocity of the support, mm/s.
    pub velocity: (f64, f64),
    /// How hard gravity (less the support's own acceleration) presses the disk onto the
    /// support, along the normal, mm/s² (≤ 0: it does not).
    pub push: f64,
}

/// The outcome of a contact: the disk's new velocity, and the support it was pressed
/// against, if any.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounce {
    /// New velocity (vx, vy), mm/s.
    pub v: (f64, f64),
    /// The support, for a contact that gravity presses shut.
    pub support: Option<Support>,
}

/// Whether a local lets a disk that touches it come to rest
/// ([`LocalEffect::rest_contact`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RestContact {
    /// Not touching, or touching without holding or hindering rest (the top wall).
    None,
    /// Touching; the support's unit normal (pointing to the disk) holds the disk up.
    Holds((f64, f64)),
    /// Touching a local that would move relative to a disk at rest: no rest here.
    Forbids,
}

/// What every local provides to the scheduler.
pub trait LocalEffect {
    /// Time from local time `now` until disk `d` (at time `now`), flying by `flight`
    /// (gravity, and drag when friction is exact), touches this local, s
    /// ([`crate::dynamics::NEVER`] for never). A local whose search
    /// is costly may stop at `cap` s (the disk has an earlier event; it is asked again
    /// after it), and may return an earlier time to look again: its bounce must then find
    /// the disk not touching and return `None`.
    fn contact_time(&self, d: &Disk, flight: Flight, now: f64, cap: f64) -> f64;

    /// The outcome of the contact `touch`, or `None` when the contact leaves the disk
    /// unchanged (not touching, or already moving away: no velocity change is recorded).
    fn bounce(&self, touch: Touch<'_>) -> Option<Bounce>;

    /// Whether a disk centred at (x, y) that touches this local (a gap of at most `touch`
    /// mm) at local time `now` can rest on it under the flight `flight` (gravity and drag). `moving` is whether disks
    /// at rest move with the base (a piston): a local fixed in space that they would slide
    /// along or into forbids rest.
    fn rest_contact(
        &self,
        _x: f64,
        _y: f64,
        _flight: Flight,
        _now: f64,
        _touch: f64,
        _moving: bool,
    ) -> RestContact {
        RestContact::None
    }

    /// Time from `now` until a disk at rest on the moving base `base`, centred at `x` mm
    /// and at height `y_frame` mm above the base surface, touches this local, s. Only
    /// asked with a base that carries the disks at rest ([`Base::carries_resting`]).
    fn carried_contact_time(&self, _x: f64, _y_frame: f64, _base: &Base, _now: f64) -> f64 {
        crate::dynamics::NEVER
    }

    /// Whether a disk centred anywhere in `cell` can touch this local before it leaves
    /// the cell: the local passes within `reach` mm of the cell (the disk radius plus a
    /// margin for round-off).
    fn reaches(&self, cell: &Rect, reach: f64) -> bool;

    /// The half-plane where disk centres can be as far as this local is concerned (for
    /// the accessible areas of the field cells): its surface moved in by a radius, at
    /// its farthest reach into the box when it moves.
    fn centre_limit(&self) -> Plane;

    /// Pushes the names of the effects this local switches on (for
    /// [`crate::effects::Effects::active`]; duplicates are dropped there).
    fn names(&self, names: &mut Vec<&'static str>);

    /// The local time origin moves forward by `shift` s (a moving local keeps its phase).
    fn rebase(&mut self, _shift: f64) {}
}

/// Declares the registered locals: the [`Local`] enum (one variant per type, enum dispatch
/// on the hot path, no trait objects) and its fieldless [`LocalKind`], in list order.
macro_rules! register_locals {
    ($($kind:ident($ty:ty) => $counter:literal, $doc:literal;)+) => {
        /// One local of a scene.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub enum Local {
            $(#[doc = $doc] $kind($ty),)+
        }

        /// The kind of a local: its counter in [`crate::EventCounters`] and its slot in
        /// [`crate::Impulses`], in registration order.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum LocalKind {
            $(#[doc = $doc] $kind,)+
        }

        impl LocalKind {
            /// Every kind, in registration order.
            pub const ALL: [Self; [$($counter),+].len()] = [$(Self::$kind),+];
            /// Number of kinds.
            pub const COUNT: usize = Self::ALL.len();

            /// Name of the kind's counter (a key of the event counts in summaries).
            pub fn counter_name(self) -> &'static str {
                match self {
                    $(Self::$kind => $counter,)+
                }
            }
        }

        impl Local {
            /// Its kind.
            #[inline(always)]
            pub fn kind(&self) -> LocalKind {
                match self {
                    $(Self::$kind(_) => LocalKind::$kind,)+
                }
            }

            /// See [`LocalEffect::contact_time`].
            #[inline(always)]
            pub fn contact_time(&self, d: &Disk, flight: Flight, now: f64, cap: f64) -> f64 {
                match self {
                    $(Self::$kind(l) => LocalEffect::contact_time(l, d, flight, now, cap),)+
                }
            }

            /// See [`LocalEffect::bounce`].
            #[inline(always)]
            pub fn bounce(&self, touch: Touch<'_>) -> Option<Bounce> {
                match self {
                    $(Self::$kind(l) => LocalEffect::bounce(l, touch),)+
                }
            }

            /// See [`LocalEffect::rest_contact`].
            pub fn rest_contact(
                &self,
                x: f64,
                y: f64,
                flight: Flight,
                now: f64,
                touch: f64,
                moving: bool,
            ) -> RestContact {
                match self {
                    $(Self::$kind(l) => LocalEffect::rest_contact(l, x, y, flight, now, touch, moving),)+
                }
            }

            /// See [`LocalEffect::carried_contact_time`].
            pub fn carried_contact_time(
                &self,
                x: f64,
                y_frame: f64,
                base: &Base,
                now: f64,
            ) -> f64 {
                match self {
                    $(Self::$kind(l) => LocalEffect::carried_contact_time(l, x, y_frame, base, now),)+
                }
            }

            /// See [`LocalEffect::reaches`].
            pub fn reaches(&self, cell: &Rect, reach: f64) -> bool {
                match self {
                    $(Self::$kind(l) => LocalEffect::reaches(l, cell, reach),)+
                }
            }

            /// See [`LocalEffect::centre_limit`].
            pub fn centre_limit(&self) -> Plane {
                match self {
                    $(Self::$kind(l) => LocalEffect::centre_limit(l),)+
                }
            }

            /// See [`LocalEffect::names`].
            pub fn names(&self, names: &mut Vec<&'static str>) {
                match self {
                    $(Self::$kind(l) => LocalEffect::names(l, names),)+
                }
            }

            /// See [`LocalEffect::rebase`].
            pub fn rebase(&mut self, shift: f64) {
                match self {
                    $(Self::$kind(l) => LocalEffect::rebase(l, shift),)+
                }
            }
        }
    };
}

// The registration: one line per type of local. The order is that of the counters in
// summaries; the order in which a scene's locals are tested is that of `Effects::new`.
register_locals! {
    SideWall(SideWall) => "side_wall", "A side wall (left or right), possibly tilted and dissipative.";
    Base(Base) => "base", "The base: thermal wall, piston or elastic floor.";
    TopWall(TopWall) => "top", "The elastic top wall.";
}

/// A per-kind table of values (counts, sums), indexed by [`LocalKind`].
pub type PerLocalKind<T> = [T; LocalKind::COUNT];

/// The locals of one scene, in the order they are tested (ties go to the first): at most
/// [`MAX_LOCALS`], held inline so the scheduler reaches them without an indirection.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Locals {
    slots: [Option<Local>; MAX_LOCALS],
    len: usize,
}

impl Locals {
    /// Appends `local`. Panics past [`MAX_LOCALS`] (a registration error, not a runtime
    /// condition).
    pub fn push(&mut self, local: Local) {
        assert!(self.len < MAX_LOCALS, "more than {MAX_LOCALS} locals");
        self.slots[self.len] = Some(local);
        self.len += 1;
    }

    /// Number of locals.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Local number `k` (`None` past the end).
    #[inline(always)]
    pub fn get(&self, k: usize) -> Option<&Local> {
        self.slots[k % MAX_LOCALS].as_ref()
    }

    /// Calls `f(k, local)` for every local k whose bit is set in `near` (a cell's near
    /// mask), in list order. Unrolled over the slots: each slot's test and call is code of
    /// its own, so a branch predictor learns each local of the scene apart (one shared
    /// loop branch, taken for some slots and not others, mispredicts).
    #[inline(always)]
    pub fn for_each_near(&self, near: u8, mut f: impl FnMut(usize, &Local)) {
        const _: () = assert!(MAX_LOCALS == 8, "for_each_near unrolls 8 slots");
        macro_rules! slots {
            ($($k:literal)*) => {$(
                if near & (1 << $k) != 0
                    && let Some(local) = &self.slots[$k]
                {
                    f($k, local);
                }
            )*};
        }
        slots!(0 1 2 3 4 5 6 7);
    }

    /// The locals in test order.
    pub fn iter(&self) -> impl Iterator<Item = &Local> {
        self.slots[..self.len.min(MAX_LOCALS)].iter().flatten()
    }

    /// The locals in test order, for changes (a rebase).
    pub fn iter_mut(&mut self) -> impl Iterator<Item = &mut Local> {
        self.slots.iter_mut().flatten()
    }
}
