//! Predictions: every disk's earliest contact (a pair, a local) and, apart, when it leaves
//! its cell. A disk in flight flies by the scene's [`Flight`] (a parabola, or its drag
//! counterpart: one path here whatever γ is, `crate::flight` branches); a disk at rest on
//! the base (`resting.rs`) stays put, or rides a moving base (the piston), and is listed
//! in its cell's list of disks at rest: pairs in flight meet at a root of a quadratic,
//! pairs at rest never meet, and a pair of one of each is a [`RestingPair`]. A gas with no
//! disk at rest pays one test per prediction for all this.

use crate::cells::NONE;
use crate::disk::{CellSide, Disk, EventKind, NextEvent};
use crate::dynamics::{Found, NEVER};
use crate::effects::RestingPair;
use crate::effects::Slot;
use crate::flight::parabola::pair_contact_time;
use crate::flight::{Flight, NeighbourFlight, PairClock, PairScan};
use crate::simulation::Simulation;

impl Simulation {
    /// When disk `d` (in flight under `flight`, at the current time) leaves its cell
    /// (cx, cy), and through which side.
    #[inline(always)]
    fn crossing(&self, d: &Disk, flight: Flight, (cx, cy): (usize, usize)) -> (f64, CellSide) {
        let (dt, side) = flight.cell_exit(d, self.grid.col_span(cx), self.grid.row_span(cy));
        (self.now + dt, side)
    }

    /// When disk `d`, at rest on the base, leaves its cell: only a disk riding a moving
    /// base (a piston) moves, up and down through the row's edges.
    fn resting_crossing(&self, d: &Disk) -> (f64, CellSide) {
        let Some(base) = self.effects.moving_base() else {
            return (NEVER, CellSide::Up);
        };
        let (_, cy) = self.grid.coords(d.cell as usize);
        let (y_lo, y_hi) = self.grid.row_span(cy);
        let up = if y_hi < f64::INFINITY {
            base.next_pass(y_hi - d.y, true, self.now)
        } else {
            NEVER
        };
        let down = if y_lo > f64::NEG_INFINITY {
            base.next_pass(y_lo - d.y, false, self.now)
        } else {
            NEVER
        };
        if up <= down {
            (up, CellSide::Up)
        } else {
            (down, CellSide::Down)
        }
    }

    /// Lowers `e` to disk `d`'s (in flight under `flight`) earliest contact with a local
    /// (those near its cell), if earlier; ties go to the local listed first. A costly
    /// search stops at the disk's best event so far.
    #[inline(always)]
    fn locals(&self, d: &Disk, flight: Flight, e: &mut NextEvent) {
        let near = self.grid.near[d.cell as usize];
        if near == 0 {
            return;
        }
        let now = self.now;
        self.effects.locals.for_each_near(near, |k, local| {
            let cap = e.t.min(e.cross_t) - now;
            let dt = local.contact_time(d, flight, now, cap);
            if now + dt < e.t {
                e.t = now + dt;
                e.kind = EventKind::Local(Slot::new(k));
            }
        });
    }

    /// Lowers `e` to disk `d`'s (at rest, riding a moving base) earliest contact with a
    /// local it moves towards.
    fn resting_locals(&self, d: &Disk, e: &mut NextEvent) {
        let Some(base) = self.effects.moving_base() else {
            return;
        };
        let near = self.grid.near[d.cell as usize];
        let now = self.now;
        self.effects.locals.for_each_near(near, |k, local| {
            let dt = local.carried_contact_time(d.x, d.y, base, now);
            if now + dt < e.t {
                e.t = now + dt;
                e.kind = EventKind::Local(Slot::new(k));
            }
        });
    }

    /// Lowers `e` to disk `i`'s (in flight under `flight`) earliest collision with the
    /// disks in flight of columns `c0..=c1`, rows `r0..=r1`, if earlier.
    #[inline(always)]
    fn pairs(
        &self,
        i: usize,
        d: &Disk,
        cols: (usize, usize),
        rows: (usize, usize),
        e: &mut NextEvent,
        flight: Flight,
    ) {
        // One scan for every flight ([`scan_block`]); the parabolas' built in place
        // ([`Flight::parabolas`] says why).
        if let Some((neighbours, clock)) = flight.parabolas(self.now) {
            scan_block(self, i, d, cols, rows, e, neighbours, clock);
        } else {
            let scan = BlockPairs {
                sim: self,
                i,
                d,
                cols,
                rows,
                e: &mut *e,
            };
            flight.scan_dragged(&self.decay_clock, self.now, self.disks.len(), scan);
        }
        if self.n_resting > 0 {
            self.resting_pairs(d, cols, rows, e);
        }
    }

    /// The pair of a disk in flight `f` (at the current time) and the disk at rest `r`.
    #[inline]
    pub(super) fn resting_pair(&self, f: &Disk, r: &Disk) -> RestingPair<'_> {
        RestingPair {
            rx: f.x - r.x,
            ry: f.y - r.y,
            v: (f.vx, f.vy),
            flight: self.effects.flight(),
            base: self.effects.moving_base(),
            now: self.now,
        }
    }

    /// Lowers `e` to disk `d`'s (in flight) earliest contact with the disks at rest of
    /// the columns and rows given. The search stops at the earliest contact so far, not
    /// at the cell crossing: a crossing scans only the cells it brings into reach.
    fn resting_pairs(
        &self,
        d: &Disk,
        cols: (usize, usize),
        rows: (usize, usize),
        e: &mut NextEvent,
    ) {
        let now = self.now;
        for row in rows.0..=rows.1 {
            for col in cols.0..=cols.1 {
                let mut j = self.grid.rest_head[row * self.grid.nx + col];
                while j != NONE {
                    let o = &self.disks[j as usize];
                    if let Found::Root(t) | Found::Budget(t) =
                        self.resting_pair(d, o).search(e.t - now)
                        && now + t < e.t
                    {
                        e.t = now + t;
                        e.kind = EventKind::Pair;
                        e.partner = j;
                        e.partner_count = o.count;
                    }
                    j = o.next;
                }
            }
        }
    }

    /// Lowers `e` to disk `d`'s (at rest) earliest contact with the disks in flight of the
    /// columns and rows given.
    fn pairs_of_resting(
        &self,
        d: &Disk,
        cols: (usize, usize),
        rows: (usize, usize),
        e: &mut NextEvent,
    ) {
        let (flight, now) = (self.effects.flight(), self.now);
        for row in rows.0..=rows.1 {
            for col in cols.0..=cols.1 {
                let mut j = self.grid.head[row * self.grid.nx + col];
                while j != NONE {
                    let o = &self.disks[j as usize];
                    let (x, y, vx, vy) = flight.fly(o.x, o.y, o.vx, o.vy, now - o.t);
                    let f = Disk { x, y, vx, vy, ..*o };
                    if let Found::Root(t) | Found::Budget(t) =
                        self.resting_pair(&f, d).search(e.t - now)
                        && now + t < e.t
                    {
                        e.t = now + t;
                        e.kind = EventKind::Pair;
                        e.partner = j;
                        e.partner_count = o.count;
                    }
                    j = o.next;
                }
            }
        }
    }

    /// The 3 × 3 block of cells around the cell `d` is listed in: (columns, rows).
    #[inline(always)]
    pub(super) fn block(&self, d: &Disk) -> ((usize, usize), (usize, usize)) {
        self.block_of(self.grid.coords(d.cell as usize))
    }

    /// The 3 × 3 block of cells around the cell that contains `d`'s centre.
    pub(super) fn block_at(&self, d: &Disk) -> ((usize, usize), (usize, usize)) {
        self.block_of(self.grid.locate(d.x, d.y))
    }

    /// The 3 × 3 block of cells around cell (cx, cy).
    #[inline(always)]
    fn block_of(&self, (cx, cy): (usize, usize)) -> ((usize, usize), (usize, usize)) {
        let cols = (cx.saturating_sub(1), (cx + 1).min(self.grid.nx - 1));
        let rows = (cy.saturating_sub(1), (cy + 1).min(self.grid.ny - 1));
        (cols, rows)
    }

    /// Every pending event of disk `i` (which must be at the current time), from scratch.
    pub(super) fn predict(&self, i: usize) -> NextEvent {
        let d = self.disks[i];
        let mut e = NextEvent::NONE;
        let cell = self.grid.coords(d.cell as usize);
        let (cols, rows) = self.block_of(cell);
        if self.n_resting > 0 && self.resting[i] {
            (e.cross_t, e.cross) = self.resting_crossing(&d);
            self.resting_locals(&d, &mut e);
            self.pairs_of_resting(&d, cols, rows, &mut e);
            return e;
        }
        // One flight law for the whole prediction.
        let flight = self.effects.flight();
        (e.cross_t, e.cross) = self.crossing(&d, flight, cell);
        self.locals(&d, flight, &mut e);
        self.pairs(i, &d, cols, rows, &mut e, flight);
        e
    }

    /// Disk `i` has just entered its cell (cx, cy) by `step` (columns, rows: one of them
    /// ±1): only the row or column of cells that came into reach needs scanning; its
    /// earlier contact still stands.
    pub(super) fn predict_after_crossing(
        &self,
        i: usize,
        (cx, cy): (usize, usize),
        (dx, dy): (isize, isize),
    ) -> NextEvent {
        let d = self.disks[i];
        let mut e = self.next[i];
        let resting = self.n_resting > 0 && self.resting[i];
        let flight = self.effects.flight();
        if resting {
            (e.cross_t, e.cross) = self.resting_crossing(&d);
            self.resting_locals(&d, &mut e);
        } else {
            (e.cross_t, e.cross) = self.crossing(&d, flight, (cx, cy));
            self.locals(&d, flight, &mut e);
        }
        // The column (or row) beyond the new cell, in the direction of the step; none past
        // the grid's edge. Selects, not a branch on the direction: it is random.
        let (ax, ay) = (cx.wrapping_add_signed(dx), cy.wrapping_add_signed(dy));
        if ax >= self.grid.nx || ay >= self.grid.ny {
            return e;
        }
        let (cols, rows) = self.block_of((cx, cy));
        let cols = if dx != 0 { (ax, ax) } else { cols };
        let rows = if dy != 0 { (ay, ay) } else { rows };
        if resting {
            self.pairs_of_resting(&d, cols, rows, &mut e);
        } else {
            self.pairs(i, &d, cols, rows, &mut e, flight);
        }
        e
    }
}

/// The search of one disk's pairs with the disks in flight of a block of cells, written
/// once for every flight ([`PairScan`]): the roots are compared on the flight's clock and
/// only the earliest is mapped back to time. Without friction this is the hottest loop of
/// a scene, inlined with the parabolas' flight (no closure, no test of the flight law per
/// pair).
struct BlockPairs<'a> {
    sim: &'a Simulation,
    /// The disk whose pairs are searched, and its state now.
    i: usize,
    d: &'a Disk,
    /// The block: columns and rows, inclusive.
    cols: (usize, usize),
    rows: (usize, usize),
    /// The disk's earliest event so far, lowered to a pair if one is earlier.
    e: &'a mut NextEvent,
}

impl PairScan for BlockPairs<'_> {
    #[inline(always)]
    fn scan<N: NeighbourFlight, C: PairClock>(self, neighbours: N, clock: C) {
        let BlockPairs {
            sim,
            i,
            d,
            cols,
            rows,
            e,
        } = self;
        // The references as the arguments of a function, where the compiler knows they do
        // not alias (fields of a struct lose that): the event's writes then leave the
        // grid's and the disks' loads in registers.
        scan_block(sim, i, d, cols, rows, e, neighbours, clock);
    }
}

/// Slots of [`scan_block`]'s ring of pending disks: a power of two above the 9 cells of a
/// block.
const PENDING: usize = 16;

/// [`BlockPairs::scan`] with its parts as arguments.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn scan_block<N: NeighbourFlight, C: PairClock>(
    sim: &Simulation,
    i: usize,
    d: &Disk,
    cols: (usize, usize),
    rows: (usize, usize),
    e: &mut NextEvent,
    mut neighbours: N,
    mut clock: C,
) {
    // Locals, not loads through the references: the neighbours' flight may write (the
    // decay clock's cache), and the compiler cannot tell that it leaves these be.
    let (x, y, vx, vy) = (d.x, d.y, d.vx, d.vy);
    let (head, nx, disks) = (&sim.grid.head[..], sim.grid.nx, &sim.disks[..]);
    let mut best = clock.reading(e.t - sim.now);
    // The cells' lists are walked together through a ring of pending disks: each cell's
    // first disk, then each disk's successor, appended without a branch. The walk ends on
    // one test (the ring is empty) instead of one per cell, and that exit is the only
    // branch whose outcome depends on how many disks a cell holds: walking each list on
    // its own mispredicts about once per cell. Every disk in the block is tested once.
    // Pending entries never outnumber the block's cells (each disk taken adds at most its
    // successor), so a ring of `PENDING` slots holds them.
    debug_assert!((rows.1 + 1 - rows.0) * (cols.1 + 1 - cols.0) < PENDING);
    let mut pending = [NONE; PENDING];
    let mut filled = 0usize;
    for row in rows.0..rows.1 + 1 {
        for &first in &head[row * nx + cols.0..row * nx + cols.1 + 1] {
            pending[filled] = first;
            filled += (first != NONE) as usize;
        }
    }
    let mut taken = 0usize;
    while taken != filled {
        let j = pending[taken % PENDING];
        taken += 1;
        let o = &disks[j as usize];
        pending[filled % PENDING] = o.next;
        filled += (o.next != NONE) as usize;
        if j as usize != i {
            let (ox, oy, ovx, ovy) = neighbours.fly(j as usize, o);
            let t = pair_contact_time(ox - x, oy - y, ovx - vx, ovy - vy, 1.0);
            if t < best {
                best = t;
                clock.hit(e, t, j, o.count);
            }
        }
    }
    clock.finish(e, best);
}
