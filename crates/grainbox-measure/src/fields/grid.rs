//! The cells the fields are averaged over: squares of side `cell`, centred on the box
//! horizontally, from y = 0 up. Each has an accessible area (where a disk centre can be,
//! as the core's locals say: inside the walls by a radius, above the base's lowest
//! point by a radius, below the top wall by a radius) and an open fraction (the part
//! inside the box).

use grainbox_core::effects::{Local, Locals};
use grainbox_core::geometry::{BoxGeometry, Plane};

/// Default cell size, mm.
pub const DEFAULT_CELL: f64 = 10.0;
/// Most cells in a grid; a smaller `cell` is enlarged until the grid fits.
pub const MAX_CELLS: usize = 40_000;
/// Smallest accessible area of a reported cell, as a fraction of cell².
pub const MIN_AREA_FRACTION: f64 = 0.02;

/// The grid: square cells of side `cell`, centred on the box horizontally, from y = 0 up.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Grid {
    /// Number of columns.
    pub(super) nx: usize,
    /// Number of rows.
    pub(super) ny: usize,
    /// Cell side, mm.
    pub(super) cell: f64,
    /// x of the grid's left edge, mm.
    pub(super) x0: f64,
    /// Accessible area per cell, mm².
    pub(super) area: Vec<f64>,
    /// Fraction of each cell inside the walls, base and top.
    pub(super) open: Vec<f64>,
    /// Highest y a counted centre may have (ly), mm.
    pub(super) y_max: f64,
}

/// Area of the rectangle [xa, xb] × [ya, yb] on the positive side of every plane, mm².
fn clipped_area(xa: f64, xb: f64, ya: f64, yb: f64, planes: &[Plane]) -> f64 {
    let mut poly = vec![(xa, ya), (xb, ya), (xb, yb), (xa, yb)];
    for plane in planes {
        if poly.is_empty() {
            return 0.0;
        }
        let f = |p: (f64, f64)| plane.distance(p.0, p.1);
        let mut out = Vec::with_capacity(poly.len() + 2);
        for k in 0..poly.len() {
            let p = poly[k];
            let q = poly[(k + 1) % poly.len()];
            let (fp, fq) = (f(p), f(q));
            if fp >= 0.0 {
                out.push(p);
            }
            if (fp >= 0.0) != (fq >= 0.0) {
                let s = fp / (fp - fq);
                out.push((p.0 + s * (q.0 - p.0), p.1 + s * (q.1 - p.1)));
            }
        }
        poly = out;
    }
    let mut twice = 0.0;
    for k in 0..poly.len() {
        let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
        twice += p.0 * q.1 - q.0 * p.1;
    }
    0.5 * twice.abs()
}

impl Grid {
    /// The grid over `geom` with cells of side `cell` mm (enlarged until it has at most
    /// [`MAX_CELLS`] cells), the accessible areas from `locals`.
    pub(super) fn new(geom: &BoxGeometry, locals: &Locals, cell: f64) -> Self {
        let (x_min, x_max, _, _) = geom.bounds();
        let width = x_max - x_min;
        let mut cell = if cell.is_finite() && cell > 0.0 {
            cell
        } else {
            DEFAULT_CELL
        };
        let count = |c: f64| {
            let nx = ((width / c) - 1e-9).ceil().max(1.0) as usize;
            let ny = ((geom.ly / c) - 1e-9).ceil().max(1.0) as usize;
            (nx, ny)
        };
        while {
            let (nx, ny) = count(cell);
            nx * ny > MAX_CELLS
        } {
            cell *= 1.25;
        }
        let (nx, ny) = count(cell);
        let x0 = 0.5 * (x_min + x_max) - 0.5 * nx as f64 * cell;
        // Inside the box; and where a centre can be: each local's limit (walls, base,
        // top) and the grid's own top edge (for an open top).
        let open_planes = geom.outline();
        let mut reach_planes: Vec<Plane> = locals.iter().map(Local::centre_limit).collect();
        reach_planes.push(open_planes[3]);
        let floor = geom.y_floor_min;
        let mut area = vec![0.0; nx * ny];
        let mut open = vec![0.0; nx * ny];
        for iy in 0..ny {
            let (ya, yb) = (iy as f64 * cell, (iy + 1) as f64 * cell);
            for ix in 0..nx {
                let (xa, xb) = (x0 + ix as f64 * cell, x0 + (ix + 1) as f64 * cell);
                let c = iy * nx + ix;
                open[c] = clipped_area(xa, xb, ya, yb, &open_planes) / (cell * cell);
                // Row 0 also holds the centres below y = 0 (a piston's lowest reach).
                let ya_reach = if iy == 0 { ya.min(floor) } else { ya };
                let a = clipped_area(xa, xb, ya_reach, yb, &reach_planes);
                area[c] = if a >= MIN_AREA_FRACTION * cell * cell {
                    a
                } else {
                    0.0
                };
            }
        }
        Self {
            nx,
            ny,
            cell,
            x0,
            area,
            open,
            y_max: geom.ly,
        }
    }

    /// The cell holding a centre at (x, y) mm (`None` above the box).
    #[inline(always)]
    pub(super) fn index(&self, x: f64, y: f64) -> Option<usize> {
        if y.is_nan() || y > self.y_max {
            return None;
        }
        // `as usize` truncates and saturates (a negative quotient gives 0, NaN gives 0, +∞
        // the largest), so it is `floor().max(0.0) as usize` without `floor`, which is a
        // libm call on the x86-64 baseline: two per disk and sample were 4 % of a run.
        let iy = ((y / self.cell) as usize).min(self.ny - 1);
        let ix = (((x - self.x0) / self.cell) as usize).min(self.nx - 1);
        Some(iy * self.nx + ix)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use grainbox_core::SimParams;
    use grainbox_core::effects::Effects;

    fn plane(nx: f64, ny: f64, c: f64) -> Plane {
        Plane { nx, ny, c }
    }

    #[test]
    fn clipping_areas() {
        let a = clipped_area(0.0, 10.0, 0.0, 10.0, &[]);
        assert!((a - 100.0).abs() < 1e-12);
        // Half-plane x ≥ 4.
        let a = clipped_area(0.0, 10.0, 0.0, 10.0, &[plane(1.0, 0.0, -4.0)]);
        assert!((a - 60.0).abs() < 1e-12);
        // Diagonal x ≥ y: half the square.
        let a = clipped_area(0.0, 10.0, 0.0, 10.0, &[plane(1.0, -1.0, 0.0)]);
        assert!((a - 50.0).abs() < 1e-12);
        // Empty.
        let a = clipped_area(0.0, 10.0, 0.0, 10.0, &[plane(1.0, 0.0, -20.0)]);
        assert_eq!(a, 0.0);
    }

    #[test]
    fn grid_areas_add_up() {
        for angle in [0.0, 12.0, -5.0] {
            let p = SimParams {
                wall_angle: angle,
                ly: 300.0,
                ..SimParams::default()
            };
            let geom = BoxGeometry::new(&p);
            let g = Grid::new(&geom, &Effects::new(&p, &geom, 0.0).locals, 10.0);
            let open: f64 = g.open.iter().sum::<f64>() * 100.0;
            assert!(
                (open - geom.area()).abs() < 1e-6 * geom.area(),
                "{angle}: {open}"
            );
            // Symmetric about the box's centre line.
            for iy in 0..g.ny {
                for ix in 0..g.nx {
                    let (a, b) = (g.open[iy * g.nx + ix], g.open[iy * g.nx + g.nx - 1 - ix]);
                    assert!((a - b).abs() < 1e-9);
                }
            }
        }
    }
}
