//! The per-disk state and its pending event.

use crate::cells::NONE;

/// One disk: its state at its own local time `t` (each disk is updated only at its own
/// events), its collision counter and its links in the cell list. 64 bytes, aligned to
/// a cache line: a pair test touches exactly one line per neighbour.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(align(64))]
pub struct Disk {
    /// Centre x at time `t`, mm.
    pub x: f64,
    /// Centre y at time `t`, mm.
    pub y: f64,
    /// Velocity x at time `t`, mm/s.
    pub vx: f64,
    /// Velocity y at time `t`, mm/s.
    pub vy: f64,
    /// Local time at which the state above holds, s (simulation-local clock).
    pub t: f64,
    /// Local time of the disk's last collision (for the TC guard), s.
    pub last: f64,
    /// Number of velocity changes so far: events predicted against an older count are
    /// stale.
    pub count: u32,
    /// Flat index of the cell the disk is listed in.
    pub cell: u32,
    /// Next disk in the same cell, or [`NONE`].
    pub next: u32,
    /// Previous disk in the same cell, or [`NONE`].
    pub prev: u32,
}

impl Disk {
    /// A disk at (x, y) with velocity (vx, vy) at local time `t`, not yet in a cell.
    pub fn new(x: f64, y: f64, vx: f64, vy: f64, t: f64) -> Self {
        Self {
            x,
            y,
            vx,
            vy,
            t,
            last: f64::NEG_INFINITY,
            count: 0,
            cell: NONE,
            next: NONE,
            prev: NONE,
        }
    }
}

/// What a disk's next contact is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    /// Nothing ahead (time is infinite).
    None,
    /// A collision with disk `partner`, valid while its count is `partner_count`.
    Pair,
    /// A contact with local number `k` of the scene (a wall or the base, in
    /// [`crate::effects::Effects::locals`]).
    Local(crate::effects::Slot),
}

/// The side of a cell a disk leaves through (in the order of [`CellSide::step`]'s table).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CellSide {
    /// Towards −x.
    Left,
    /// Towards +x.
    Right,
    /// Towards −y.
    Down,
    /// Towards +y.
    Up,
}

impl CellSide {
    /// The step (columns, rows) through this side: (−1, 0), (1, 0), (0, −1) or (0, 1).
    /// A table read, not a `match` (which compiles to a jump table: an indirect branch on a
    /// random side, mispredicted most of the time).
    #[inline(always)]
    pub fn step(self) -> (isize, isize) {
        const STEPS: [(isize, isize); 4] = [(-1, 0), (1, 0), (0, -1), (0, 1)];
        STEPS[self as usize]
    }
}

/// A disk's pending events: its earliest contact (pair or wall) and, separately, when it
/// leaves its cell. The event queue holds the earlier of the two. Keeping the contact
/// apart lets a cell crossing scan only the row or column of cells it brings into
/// reach, instead of all nine.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NextEvent {
    /// Local time of the contact, s (∞ for none).
    pub t: f64,
    /// What the contact is.
    pub kind: EventKind,
    /// The partner disk of a [`EventKind::Pair`] contact.
    pub partner: u32,
    /// The partner's count when the contact was predicted.
    pub partner_count: u32,
    /// Local time of the cell crossing, s (∞ for none).
    pub cross_t: f64,
    /// Which side the disk leaves its cell through.
    pub cross: CellSide,
}

impl NextEvent {
    /// No event.
    pub const NONE: Self = Self {
        t: f64::INFINITY,
        kind: EventKind::None,
        partner: NONE,
        partner_count: 0,
        cross_t: f64::INFINITY,
        cross: CellSide::Up,
    };

    /// Local time of the earlier of the contact and the crossing, s.
    #[inline(always)]
    pub fn time(&self) -> f64 {
        self.t.min(self.cross_t)
    }

    /// Whether the cell crossing comes first (a tie goes to the contact).
    #[inline(always)]
    pub fn crosses_first(&self) -> bool {
        self.cross_t < self.t
    }
}
