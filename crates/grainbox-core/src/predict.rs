//! Predictions: every disk's earliest contact (a pair, a local) and, apart, when it leaves
//! its cell. A disk in flight falls on a parabola (under exact friction, on its drag
//! counterpart: [`crate::flight::Flight`]); a disk at rest on the base
//! (`resting.rs`) stays put, or rides the piston, and is listed in its cell's list of
//! disks at rest: pairs in flight meet at a root of a quadratic, pairs at rest never
//! meet, and a pair of one of each is a [`RestingPair`]. A gas with no disk at rest
//! pays one test per prediction for all this.

use crate::cells::NONE;
use crate::disk::{CellSide, Disk, EventKind, NextEvent};
use crate::drag;
use crate::drag_frame::DragFrame;
use crate::dynamics::{self, Found, NEVER, pair_contact_time, plane_contact_time};
use crate::effects::RestingPair;
use crate::effects::Slot;
use crate::flight::Flight;
use crate::simulation::Simulation;

impl Simulation {
    /// When disk `d` (in flight under `flight`, at the current time) leaves its cell, and
    /// through which side.
    #[inline(always)]
    fn crossing(&self, d: &Disk, flight: Flight) -> (f64, CellSide) {
        if flight.gamma != 0.0 {
            return self.crossing_by(d, flight);
        }
        let g = flight.g;
        let (cx, cy) = self.grid.coords(d.cell as usize);
        let (x_lo, x_hi) = self.grid.col_span(cx);
        let (y_lo, y_hi) = self.grid.row_span(cy);
        let mut best = NEVER;
        let mut side = CellSide::Up;
        if d.vx > 0.0 && x_hi < f64::INFINITY {
            best = ((x_hi - d.x) / d.vx).max(0.0);
            side = CellSide::Right;
        } else if d.vx < 0.0 && x_lo > f64::NEG_INFINITY {
            best = ((x_lo - d.x) / d.vx).max(0.0);
            side = CellSide::Left;
        }
        if y_hi < f64::INFINITY {
            let t = plane_contact_time(y_hi - d.y, -d.vy, g);
            if t < best {
                best = t;
                side = CellSide::Up;
            }
        }
        if y_lo > f64::NEG_INFINITY {
            let t = plane_contact_time(d.y - y_lo, d.vy, -g);
            if t < best {
                best = t;
                side = CellSide::Down;
            }
        }
        (self.now + best, side)
    }

    /// [`Simulation::crossing`] under drag, in τ (where x is linear; one logarithm maps the
    /// earliest edge back to time). The height rises to one apex, then falls; a horizontal
    /// edge is searched for only if the parabolas that bound the height in τ
    /// (y0 + v·τ − g·τ²/2 above it, y0 + v·τ − g·τ²/(2(1 − γτ)) below) say it can be
    /// reached before the vertical one ([`drag::rise_tau`], [`drag::fall_tau`]).
    fn crossing_by(&self, d: &Disk, flight: Flight) -> (f64, CellSide) {
        let (cx, cy) = self.grid.coords(d.cell as usize);
        let (x_lo, x_hi) = self.grid.col_span(cx);
        let (y_lo, y_hi) = self.grid.row_span(cy);
        let (g, gamma) = (flight.g, flight.gamma);
        // τ never reaches 1/γ (the disk stops short of it).
        let mut best = 1.0 / gamma;
        let mut side = CellSide::Up;
        if d.vx > 0.0 && x_hi < f64::INFINITY {
            best = best.min((x_hi - d.x).max(0.0) / d.vx);
            side = CellSide::Right;
        } else if d.vx < 0.0 && x_lo > f64::NEG_INFINITY {
            best = best.min((d.x - x_lo).max(0.0) / -d.vx);
            side = CellSide::Left;
        }
        if y_hi < f64::INFINITY && d.vy > 0.0 {
            // The highest point before `best`: the apex (v_y = 0 at τ = v_y/(γ·v_y + g)).
            let top = (d.vy / (gamma * d.vy + g)).min(best);
            if d.y + top * (d.vy - 0.5 * g * top) >= y_hi {
                let t = drag::rise_tau(y_hi - d.y, d.vy, g, gamma, best);
                if t < best {
                    best = t;
                    side = CellSide::Up;
                }
            }
        }
        if y_lo > f64::NEG_INFINITY {
            // The lowest point before `best` is at one of its ends.
            let u = gamma * best;
            let low = if u < 1.0 {
                d.y + best * (d.vy - 0.5 * g * best / (1.0 - u))
            } else {
                f64::NEG_INFINITY
            };
            if low <= y_lo {
                let t = drag::fall_tau(d.y - y_lo, d.vy, g, gamma, best);
                if t < best {
                    best = t;
                    side = CellSide::Down;
                }
            }
        }
        (self.now + drag::t_of_tau(gamma, best), side)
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
        if flight.gamma != 0.0 {
            self.pairs_dragged(i, d, cols, rows, e, flight);
            if self.n_resting > 0 {
                self.resting_pairs(d, cols, rows, e);
            }
            return;
        }
        self.pairs_on_parabolas(i, d, cols, rows, e, flight.g);
        if self.n_resting > 0 {
            self.resting_pairs(d, cols, rows, e);
        }
    }

    /// [`Simulation::pairs`] without drag: the neighbours fly on parabolas under gravity
    /// `g` (mm/s²). The hottest loop of a frictionless scene, written out (no closure, no
    /// test of the flight law per pair).
    #[inline(always)]
    fn pairs_on_parabolas(
        &self,
        i: usize,
        d: &Disk,
        cols: (usize, usize),
        rows: (usize, usize),
        e: &mut NextEvent,
        g: f64,
    ) {
        let now = self.now;
        let mut best = e.t - now;
        for row in rows.0..=rows.1 {
            for col in cols.0..=cols.1 {
                let mut j = self.grid.head[row * self.grid.nx + col];
                while j != NONE {
                    let o = &self.disks[j as usize];
                    if j as usize != i {
                        let (ox, oy, ovx, ovy) = dynamics::fly(o.x, o.y, o.vx, o.vy, g, now - o.t);
                        let t = pair_contact_time(ox - d.x, oy - d.y, ovx - d.vx, ovy - d.vy, 1.0);
                        if t < best {
                            best = t;
                            e.t = now + t;
                            e.kind = EventKind::Pair;
                            e.partner = j;
                            e.partner_count = o.count;
                        }
                    }
                    j = o.next;
                }
            }
        }
    }

    /// Calls `f(j, disk j)` for every disk in flight in columns `cols`, rows `rows`, other
    /// than disk `i`.
    #[inline(always)]
    fn flying_in(
        &self,
        i: usize,
        cols: (usize, usize),
        rows: (usize, usize),
        mut f: impl FnMut(u32, &Disk),
    ) {
        for row in rows.0..=rows.1 {
            for col in cols.0..=cols.1 {
                let mut j = self.grid.head[row * self.grid.nx + col];
                while j != NONE {
                    let o = &self.disks[j as usize];
                    if j as usize != i {
                        f(j, o);
                    }
                    j = o.next;
                }
            }
        }
    }

    /// [`Simulation::pairs`] under drag: the pairs' roots are compared in τ (the same
    /// order as in time), and only the earliest is mapped back to time.
    fn pairs_dragged(
        &self,
        i: usize,
        d: &Disk,
        cols: (usize, usize),
        rows: (usize, usize),
        e: &mut NextEvent,
        flight: Flight,
    ) {
        let (now, gamma) = (self.now, flight.gamma);
        // Roots at τ ≥ 1/γ are never reached.
        let mut best = if e.t < NEVER {
            drag::tau(gamma, e.t - now).min(1.0 / gamma)
        } else {
            1.0 / gamma
        };
        let mut found = None;
        let mut test = |j: u32, (ox, oy, ovx, ovy): (f64, f64, f64, f64), count: u32| {
            let tau = pair_contact_time(ox - d.x, oy - d.y, ovx - d.vx, ovy - d.vy, 1.0);
            if tau < best {
                best = tau;
                found = Some((j, count));
            }
        };
        if DragFrame::usable(flight) {
            self.drag_frame
                .with(flight, now, self.disks.len(), |frame| {
                    self.flying_in(i, cols, rows, |j, o| {
                        test(j, frame.fly(j as usize, o), o.count);
                    });
                });
        } else {
            self.flying_in(i, cols, rows, |j, o| {
                test(j, flight.fly(o.x, o.y, o.vx, o.vy, now - o.t), o.count);
            });
        }
        if let Some((j, count)) = found {
            let t = now + drag::t_of_tau(gamma, best);
            if t < e.t {
                e.t = t;
                e.kind = EventKind::Pair;
                e.partner = j;
                e.partner_count = count;
            }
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
        let (cols, rows) = self.block(&d);
        if self.n_resting > 0 && self.resting[i] {
            (e.cross_t, e.cross) = self.resting_crossing(&d);
            self.resting_locals(&d, &mut e);
            self.pairs_of_resting(&d, cols, rows, &mut e);
            return e;
        }
        // One flight law for the whole prediction.
        let flight = self.effects.flight();
        (e.cross_t, e.cross) = self.crossing(&d, flight);
        self.locals(&d, flight, &mut e);
        self.pairs(i, &d, cols, rows, &mut e, flight);
        e
    }

    /// Disk `i` has just entered its cell through `side`: only the row or column of
    /// cells that came into reach needs scanning; its earlier contact still stands.
    pub(super) fn predict_after_crossing(&self, i: usize, side: CellSide) -> NextEvent {
        let d = self.disks[i];
        let mut e = self.next[i];
        let resting = self.n_resting > 0 && self.resting[i];
        let flight = self.effects.flight();
        if resting {
            (e.cross_t, e.cross) = self.resting_crossing(&d);
            self.resting_locals(&d, &mut e);
        } else {
            (e.cross_t, e.cross) = self.crossing(&d, flight);
            self.locals(&d, flight, &mut e);
        }
        let (cx, cy) = self.grid.coords(d.cell as usize);
        let (nx, ny) = (self.grid.nx, self.grid.ny);
        let (cols, rows) = self.block(&d);
        let (cols, rows) = match side {
            CellSide::Right if cx + 1 < nx => ((cx + 1, cx + 1), rows),
            CellSide::Left if cx >= 1 => ((cx - 1, cx - 1), rows),
            CellSide::Up if cy + 1 < ny => (cols, (cy + 1, cy + 1)),
            CellSide::Down if cy >= 1 => (cols, (cy - 1, cy - 1)),
            _ => return e,
        };
        if resting {
            self.pairs_of_resting(&d, cols, rows, &mut e);
        } else {
            self.pairs(i, &d, cols, rows, &mut e, flight);
        }
        e
    }
}
