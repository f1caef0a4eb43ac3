//! The cell grid: a global effect that limits pair searches to the 3 × 3 neighbouring
//! cells and turns cell crossings into events.
//!
//! Cells are at least one diameter wide, and wider in dilute gases, so that a dilute gas
//! does not drown in cell-crossing events while a dense one does not test too many pairs:
//! [`cell_size`] minimises a cost model of the event loop at the density of the lower
//! part of the box. The outermost rows and columns extend to infinity, so a disk can never
//! leave the grid (an open top included).

use crate::effects::Locals;
use crate::geometry::{BoxGeometry, RADIUS, Rect, SIGMA};

/// Marks the end of a cell's list.
pub const NONE: u32 = u32::MAX;

/// The most columns, and the most rows, a grid has.
const MAX_CELLS_PER_SIDE: usize = 2048;

/// The shift of [`CellGrid::coords`]'s multiply-and-shift division.
const ROW_SHIFT: u32 = 33;

/// Fixed cost of one event (queue update, bookkeeping) in units of one pair test: the
/// value that ran fastest (`docs/benchmarks.md`, "Cell size").
pub const EVENT_COST: f64 = 4.0;

/// The `n + 1` edges of `n` cells of `size` from `origin`: `origin + k·size`, the first and
/// last infinite.
fn edges(origin: f64, size: f64, n: usize) -> Vec<f64> {
    (0..=n)
        .map(|k| match k {
            0 => f64::NEG_INFINITY,
            k if k == n => f64::INFINITY,
            k => origin + k as f64 * size,
        })
        .collect()
}

/// ⌈2³³ / nx⌉, the multiplier of [`CellGrid::coords`]'s division by `nx`.
fn row_reciprocal(nx: usize) -> u64 {
    (1u64 << ROW_SHIFT).div_ceil(nx as u64)
}

/// The cell size (mm) that minimises the event loop's cost per unit time at number
/// density `n` (per mm²). Per disk and unit of path length, cell crossings happen at
/// ≈ 1.3/s and each tests the 3 cells that came into reach (3·n·s² pairs); collisions
/// happen at ω/v̄ = 2nσχ√π/1.25 and each re-predicts two disks over 9 cells. χ is the
/// Henderson pair correlation at contact.
pub fn cell_size(n: f64) -> f64 {
    let nu = (n * std::f64::consts::PI / 4.0).min(0.85);
    let chi = (1.0 - 7.0 * nu / 16.0) / ((1.0 - nu) * (1.0 - nu));
    let collisions = 2.0 * n * SIGMA * chi * std::f64::consts::PI.sqrt() / 1.25;
    let cost = |s: f64| {
        1.3 / s * (EVENT_COST + 3.0 * n * s * s)
            + collisions * (2.0 * EVENT_COST + 18.0 * n * s * s)
    };
    let mut best = (SIGMA, cost(SIGMA));
    let mut s = SIGMA;
    while s < 1e4 {
        s *= 1.02;
        let c = cost(s);
        if c < best.1 {
            best = (s, c);
        }
    }
    best.0
}

/// The grid: geometry of the cells and the head of each cell's disk list (the links live
/// in the disks themselves).
#[derive(Clone, Debug)]
pub struct CellGrid {
    /// Left edge of column 0, mm.
    pub x0: f64,
    /// Bottom edge of row 0, mm.
    pub y0: f64,
    /// Cell width, mm (≥ σ).
    pub sx: f64,
    /// Cell height, mm (≥ σ).
    pub sy: f64,
    /// Number of columns.
    pub nx: usize,
    /// Number of rows.
    pub ny: usize,
    /// ⌈2³³ / nx⌉: a flat index's row is a multiply and a shift with it, not a division,
    /// exact for every index of a grid of at most 2048 × 2048 cells ([`CellGrid::coords`]).
    nx_reciprocal: u64,
    /// Column edges, mm: column cx spans `col_edges[cx]..col_edges[cx + 1]`, the outer ends
    /// infinite (two loads per span, not two tests and two products).
    col_edges: Vec<f64>,
    /// Row edges, mm, likewise.
    row_edges: Vec<f64>,
    /// First disk in flight in each cell, row-major (`cy * nx + cx`), or [`NONE`].
    pub head: Vec<u32>,
    /// First disk at rest in each cell (see `resting.rs`), or [`NONE`]: a list of its
    /// own, so that a gas with none pays nothing for them on the pair-search path.
    pub rest_head: Vec<u32>,
    /// Which locals a disk in each cell can touch before it leaves the cell: bit k for
    /// local k of the scene's [`Locals`].
    pub near: Vec<u8>,
}

impl CellGrid {
    /// A grid over `geom` for disks whose base layer has a number density of about
    /// `n_base` per mm², with near masks for `locals`.
    pub fn new(geom: &BoxGeometry, n_base: f64, locals: &Locals) -> Self {
        let (x_min, x_max, y_min, y_max) = geom.bounds();
        let target = cell_size(n_base.max(1e-12));
        let w = x_max - x_min;
        let h = y_max - y_min;
        // Keep every cell ≥ σ (plus a hair) wide, and the grid at most ~4M cells.
        let cells = |len: f64| ((len / target).floor() as usize).clamp(1, MAX_CELLS_PER_SIDE);
        let nx = cells(w).min(((w / (SIGMA * (1.0 + 1e-9))).floor() as usize).max(1));
        let ny = cells(h).min(((h / (SIGMA * (1.0 + 1e-9))).floor() as usize).max(1));
        let (sx, sy) = (w / nx as f64, h / ny as f64);
        let mut grid = Self {
            x0: x_min,
            y0: y_min,
            sx,
            sy,
            nx,
            ny,
            nx_reciprocal: row_reciprocal(nx),
            col_edges: edges(x_min, sx, nx),
            row_edges: edges(y_min, sy, ny),
            head: vec![NONE; nx * ny],
            rest_head: vec![NONE; nx * ny],
            near: vec![0; nx * ny],
        };
        grid.mark_near(locals);
        grid
    }

    /// Sets [`CellGrid::near`]: local k is near a cell when it says a disk there can
    /// reach it ([`crate::effects::LocalEffect::reaches`]) within a radius plus a margin
    /// for round-off, the outer rows and columns counting as infinite.
    fn mark_near(&mut self, locals: &Locals) {
        let reach = RADIUS + 1e-6 + 1e-9 * (self.sx + self.sy);
        for cy in 0..self.ny {
            for cx in 0..self.nx {
                let rect = self.cell_rect(cx, cy);
                let mut bits = 0;
                for (k, local) in locals.iter().enumerate() {
                    if local.reaches(&rect, reach) {
                        bits |= 1 << k;
                    }
                }
                self.near[cy * self.nx + cx] = bits;
            }
        }
    }

    /// The rectangle of cell (cx, cy); the outer rows and columns extend to infinity.
    pub fn cell_rect(&self, cx: usize, cy: usize) -> Rect {
        let (x_lo, x_hi) = self.col_span(cx);
        let (y_lo, y_hi) = self.row_span(cy);
        Rect {
            x_lo,
            x_hi,
            y_lo,
            y_hi,
        }
    }

    /// x range of column `cx`; the outer columns extend to ±∞.
    #[inline(always)]
    pub fn col_span(&self, cx: usize) -> (f64, f64) {
        let edges = &self.col_edges[cx..cx + 2];
        (edges[0], edges[1])
    }

    /// y range of row `cy`; the outer rows extend to ±∞.
    #[inline(always)]
    pub fn row_span(&self, cy: usize) -> (f64, f64) {
        let edges = &self.row_edges[cy..cy + 2];
        (edges[0], edges[1])
    }

    /// The cell (column, row) that contains (x, y).
    #[inline]
    pub fn locate(&self, x: f64, y: f64) -> (usize, usize) {
        let cx = ((x - self.x0) / self.sx).floor();
        let cy = ((y - self.y0) / self.sy).floor();
        let clamp = |v: f64, n: usize| {
            if v.is_nan() || v < 0.0 {
                0
            } else {
                (v as usize).min(n - 1)
            }
        };
        (clamp(cx, self.nx), clamp(cy, self.ny))
    }

    /// Flat index of (column, row).
    #[inline(always)]
    pub fn index(&self, cx: usize, cy: usize) -> usize {
        cy * self.nx + cx
    }

    /// Column and row of a flat index.
    #[inline(always)]
    pub fn coords(&self, cell: usize) -> (usize, usize) {
        // With M = ⌈2³³/nx⌉ = (2³³ + e)/nx, 0 ≤ e < nx ≤ 2¹¹, and cell < 2²²: cell·M/2³³
        // exceeds cell/nx by cell·e/(nx·2³³) < 1/nx, too little to reach the next
        // integer, and cell·M < 2⁵⁵ fits.
        debug_assert!(cell < MAX_CELLS_PER_SIDE * MAX_CELLS_PER_SIDE);
        let row = ((cell as u64 * self.nx_reciprocal) >> ROW_SHIFT) as usize;
        (cell - row * self.nx, row)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The multiply-and-shift row of [`CellGrid::coords`] is the division's, at every row
    /// edge of every width up to the largest grid.
    #[test]
    fn coords_divide_exactly_on_the_largest_grids() {
        for nx in (1..=MAX_CELLS_PER_SIDE)
            .step_by(7)
            .chain([2, 3, 2047, 2048])
        {
            let grid = CellGrid {
                x0: 0.0,
                y0: 0.0,
                sx: 1.0,
                sy: 1.0,
                nx,
                ny: MAX_CELLS_PER_SIDE,
                nx_reciprocal: row_reciprocal(nx),
                col_edges: edges(0.0, 1.0, nx),
                row_edges: edges(0.0, 1.0, MAX_CELLS_PER_SIDE),
                head: Vec::new(),
                rest_head: Vec::new(),
                near: Vec::new(),
            };
            for row in (0..MAX_CELLS_PER_SIDE)
                .step_by(31)
                .chain([MAX_CELLS_PER_SIDE - 1])
            {
                for col in [0, nx / 2, nx - 1] {
                    let cell = row * nx + col;
                    assert_eq!(grid.coords(cell), (col, row), "nx = {nx}, cell {cell}");
                }
            }
        }
    }
}
