//! [`Simulation::validate`]: the check that every hard-case test runs (DynamO's
//! `check_system`): no overlaps, every disk inside, no NaN, a consistent queue.

use serde::Serialize;

use crate::cells::NONE;
use crate::geometry::{RADIUS, SIGMA};
use crate::simulation::Simulation;
use crate::stall::Stall;

/// Overlap (mm) and escape tolerance of [`Validation::is_clean`].
pub const TOLERANCE: f64 = 1e-9;

/// What [`Simulation::validate`] found.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Validation {
    /// Largest overlap of two disks, mm (0 when none touch).
    pub max_overlap: f64,
    /// Disks outside the box by more than [`TOLERANCE`].
    pub escaped: usize,
    /// Disks with a non-finite coordinate.
    pub nan: usize,
    /// Inconsistencies of the event queue, the cell lists and the disks at rest.
    pub queue_errors: usize,
    /// Disks at rest on the base (not an error: `resting.rs`).
    pub resting: usize,
    /// The stall that stopped the last run, if one did ([`crate::RunEnd::Stalled`]).
    pub stall: Option<Stall>,
}

impl Validation {
    /// No overlap beyond [`TOLERANCE`], every disk inside, no NaN, queue consistent, no
    /// stall.
    pub fn is_clean(&self) -> bool {
        self.max_overlap <= TOLERANCE
            && self.escaped == 0
            && self.nan == 0
            && self.queue_errors == 0
            && self.stall.is_none()
    }
}

impl Simulation {
    /// Checks the whole state at the current time (O(N)).
    pub fn validate(&self) -> Validation {
        let mut v = Validation {
            stall: self.stall,
            ..Validation::default()
        };
        let n = self.disks.len();
        let pos: Vec<(f64, f64, f64, f64)> = (0..n).map(|i| self.disk(i)).collect();
        let floor = self.base_height();
        for (i, &(x, y, vx, vy)) in pos.iter().enumerate() {
            if !(x.is_finite() && y.is_finite() && vx.is_finite() && vy.is_finite()) {
                v.nan += 1;
                continue;
            }
            if !self.geom.contains(x, y, -TOLERANCE) || y < floor + RADIUS - TOLERANCE {
                v.escaped += 1;
            }
            // Queue: the event is not in the past, the disk is listed in its own cell and
            // lies in (or on the edge of) that cell.
            let t = self.queue.time(i);
            if t.is_nan() || t < self.now - 1e-12 || self.disks[i].t > self.now {
                v.queue_errors += 1;
            }
            let cell = self.disks[i].cell as usize;
            let (cx, cy) = self.grid.coords(cell);
            let (x_lo, x_hi) = self.grid.col_span(cx);
            let (y_lo, y_hi) = self.grid.row_span(cy);
            let slack = 1e-6;
            if x < x_lo - slack || x > x_hi + slack || y < y_lo - slack || y > y_hi + slack {
                v.queue_errors += 1;
            }
        }
        // Cell lists: every disk exactly once, in the cell it names, in the list of disks
        // in flight or of disks at rest as it is; a disk at rest holds no velocity of its
        // own and sits above the base surface.
        let mut seen = vec![false; n];
        for (heads, resting) in [(&self.grid.head, false), (&self.grid.rest_head, true)] {
            for (cell, &head) in heads.iter().enumerate() {
                let mut j = head;
                while j != NONE {
                    let d = &self.disks[j as usize];
                    if d.cell as usize != cell
                        || seen[j as usize]
                        || self.resting[j as usize] != resting
                    {
                        v.queue_errors += 1;
                        break;
                    }
                    seen[j as usize] = true;
                    j = d.next;
                }
            }
        }
        v.queue_errors += seen.iter().filter(|s| !**s).count();
        v.resting = self.resting.iter().filter(|r| **r).count();
        if v.resting != self.n_resting {
            v.queue_errors += 1;
        }
        for (i, d) in self.disks.iter().enumerate() {
            if self.resting[i] && (d.vx != 0.0 || d.vy != 0.0 || d.y < RADIUS - TOLERANCE) {
                v.queue_errors += 1;
            }
        }
        // Overlaps, through the cells (both lists).
        for i in 0..n {
            let (cx, cy) = self.grid.coords(self.disks[i].cell as usize);
            for row in cy.saturating_sub(1)..=(cy + 1).min(self.grid.ny - 1) {
                for col in cx.saturating_sub(1)..=(cx + 1).min(self.grid.nx - 1) {
                    let cell = self.grid.index(col, row);
                    for head in [self.grid.head[cell], self.grid.rest_head[cell]] {
                        let mut j = head;
                        while j != NONE {
                            let ju = j as usize;
                            if ju > i {
                                let (dx, dy) = (pos[ju].0 - pos[i].0, pos[ju].1 - pos[i].1);
                                let overlap = SIGMA - (dx * dx + dy * dy).sqrt();
                                if overlap > v.max_overlap {
                                    v.max_overlap = overlap;
                                }
                            }
                            j = self.disks[ju].next;
                        }
                    }
                }
            }
        }
        v
    }
}
