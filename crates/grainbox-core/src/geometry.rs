//! The box: side walls (possibly tilted), base and top, as planes with inward normals.

use crate::flight::Flight;
use crate::params::{SimParams, TopModel};

/// Disk radius σ/2, mm.
pub const RADIUS: f64 = 0.5;
/// Disk diameter σ, mm.
pub const SIGMA: f64 = 1.0;

/// A straight wall: the signed distance of a point p from it is `n·p + c` (mm), positive
/// inside the box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// Inward unit normal, x component.
    pub nx: f64,
    /// Inward unit normal, y component.
    pub ny: f64,
    /// Offset, mm.
    pub c: f64,
}

impl Plane {
    /// Signed distance of (x, y) from the plane, mm.
    #[inline(always)]
    pub fn distance(&self, x: f64, y: f64) -> f64 {
        self.nx * x + self.ny * y + self.c
    }

    /// Time until a disk centred at (x, y) mm with velocity (vx, vy) mm/s, flying by
    /// `flight`, touches the plane, s ([`crate::dynamics::NEVER`] for never).
    #[inline(always)]
    pub fn contact_time(&self, x: f64, y: f64, vx: f64, vy: f64, flight: Flight) -> f64 {
        flight.plane_time(
            self.distance(x, y) - RADIUS,
            self.nx * vx + self.ny * vy,
            -flight.g * self.ny,
        )
    }

    /// Time from local time `now` until a disk that moves up and down with the base
    /// (a piston), centred at `x` mm and `y_frame` mm above its surface, touches the
    /// plane, s: when the base passes the height that brings the disk there, moving
    /// towards the plane ([`crate::dynamics::NEVER`] for a vertical plane, or one it never
    /// reaches).
    pub fn carried_contact_time(
        &self,
        x: f64,
        y_frame: f64,
        base: &crate::effects::Base,
        now: f64,
    ) -> f64 {
        if self.ny == 0.0 {
            return crate::dynamics::NEVER;
        }
        // distance − R = 0 where nx·x + ny·(y_frame + y_p) + c = R.
        let level = (RADIUS - self.nx * x - self.c) / self.ny - y_frame;
        base.next_pass(level, self.ny < 0.0, now) - now
    }

    /// The same plane moved inwards by `d` mm.
    pub fn shifted(&self, d: f64) -> Self {
        Self {
            c: self.c - d,
            ..*self
        }
    }

    /// Whether the plane passes within `reach` mm of `rect` (the nearest corner's signed
    /// distance is at most `reach`). Infinite edges count as ±10³⁰ mm: the limit in the
    /// direction that matters.
    pub fn passes_within(&self, rect: &Rect, reach: f64) -> bool {
        let finite = |v: f64| {
            if v.is_infinite() {
                v.signum() * 1e30
            } else {
                v
            }
        };
        rect.corners()
            .iter()
            .map(|&(x, y)| self.distance(finite(x), finite(y)))
            .fold(f64::INFINITY, f64::min)
            <= reach
    }
}

/// An axis-aligned rectangle, mm; its edges may be infinite (the cell grid's outer rows
/// and columns).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// Left edge, mm (may be −∞).
    pub x_lo: f64,
    /// Right edge, mm (may be +∞).
    pub x_hi: f64,
    /// Bottom edge, mm (may be −∞).
    pub y_lo: f64,
    /// Top edge, mm (may be +∞).
    pub y_hi: f64,
}

impl Rect {
    /// The four corners (x, y), mm: bottom left, top left, bottom right, top right.
    pub fn corners(&self) -> [(f64, f64); 4] {
        [
            (self.x_lo, self.y_lo),
            (self.x_lo, self.y_hi),
            (self.x_hi, self.y_lo),
            (self.x_hi, self.y_hi),
        ]
    }
}

/// The shape of the box for one parameter set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxGeometry {
    /// Width at the base, mm.
    pub lx: f64,
    /// Height, mm.
    pub ly: f64,
    /// tan of the side walls' inward lean.
    pub tan_lean: f64,
    /// Left wall, through (0, 0).
    pub left: Plane,
    /// Right wall, through (lx, 0).
    pub right: Plane,
    /// Top wall at y = ly, if there is one.
    pub top: Option<Plane>,
    /// Lowest y the base can reach (−amp for a piston, else 0), mm.
    pub y_floor_min: f64,
}

impl BoxGeometry {
    /// The box of `p`.
    pub fn new(p: &SimParams) -> Self {
        let phi = p.wall_angle.to_radians();
        let (s, c) = (libm::sin(phi), libm::cos(phi));
        Self {
            lx: p.lx,
            ly: p.ly,
            tan_lean: libm::tan(phi),
            left: Plane {
                nx: c,
                ny: -s,
                c: 0.0,
            },
            right: Plane {
                nx: -c,
                ny: -s,
                c: p.lx * c,
            },
            top: (p.top == TopModel::Wall).then_some(Plane {
                nx: 0.0,
                ny: -1.0,
                c: p.ly,
            }),
            y_floor_min: if p.base == crate::params::BaseModel::Piston {
                -p.amp
            } else {
                0.0
            },
        }
    }

    /// x of the left wall at height y, mm.
    pub fn x_left(&self, y: f64) -> f64 {
        y * self.tan_lean
    }

    /// x of the right wall at height y, mm.
    pub fn x_right(&self, y: f64) -> f64 {
        self.lx - y * self.tan_lean
    }

    /// The region the cell grid must cover: (x_min, x_max, y_min, y_max), mm.
    pub fn bounds(&self) -> (f64, f64, f64, f64) {
        let lows = [self.x_left(self.y_floor_min), self.x_left(self.ly)];
        let x_min = lows[0].min(lows[1]);
        (x_min, self.lx - x_min, self.y_floor_min, self.ly)
    }

    /// Area inside the walls between the base (y = 0) and the top, mm².
    pub fn area(&self) -> f64 {
        let top_width = self.x_right(self.ly) - self.x_left(self.ly);
        0.5 * (self.lx + top_width) * self.ly
    }

    /// The box as half-planes (positive inside): left wall, right wall, y ≥ 0, y ≤ `ly`
    /// (the top edge whether or not there is a top wall).
    pub fn outline(&self) -> [Plane; 4] {
        [
            self.left,
            self.right,
            Plane {
                nx: 0.0,
                ny: 1.0,
                c: 0.0,
            },
            Plane {
                nx: 0.0,
                ny: -1.0,
                c: self.ly,
            },
        ]
    }

    /// Width of the box at height y, mm.
    pub fn width_at(&self, y: f64) -> f64 {
        self.x_right(y) - self.x_left(y)
    }

    /// Whether a disk centred at (x, y) lies inside the walls and the top with at least
    /// `margin` mm to spare beyond its radius (the base is checked by the caller, which
    /// knows where the piston is).
    pub fn contains(&self, x: f64, y: f64, margin: f64) -> bool {
        let r = RADIUS + margin;
        self.left.distance(x, y) >= r
            && self.right.distance(x, y) >= r
            && self.top.is_none_or(|t| t.distance(x, y) >= r)
    }
}
