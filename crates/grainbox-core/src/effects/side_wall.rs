//! A side wall: a plane at x = 0 or x = `lx` (possibly leaning by `wall_angle`), with
//! normal restitution α_w under the collapse guards; the tangential velocity is kept.

use super::base::Base;
use super::local::{Bounce, LocalEffect, RestContact, Support, Touch};
use super::restitution::Restitution;
use crate::disk::Disk;
use crate::flight::Flight;
use crate::geometry::{Plane, RADIUS, Rect};

/// One side wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SideWall {
    /// The wall's plane (inward normal).
    pub plane: Plane,
    /// Normal restitution α_w.
    pub restitution: Restitution,
}

impl LocalEffect for SideWall {
    #[inline(always)]
    fn contact_time(&self, d: &Disk, flight: Flight, _now: f64, _cap: f64) -> f64 {
        crate::evals::count_eval!(crate::evals::Eval::TiltedWall, if self.plane.ny != 0.0);
        self.plane.contact_time(d.x, d.y, d.vx, d.vy, flight)
    }

    /// The normal component is reversed and scaled by α_w (1 under the guards). A leaning
    /// wall that gravity presses the disk against is its support: a slow contact there
    /// rests (in a corner) or hops ([`crate::effects::CollapseGuard::rest_speed`]) instead
    /// of touching infinitely often.
    #[inline(always)]
    fn bounce(&self, touch: Touch<'_>) -> Option<Bounce> {
        let p = &self.plane;
        let vn = p.nx * touch.vx + p.ny * touch.vy;
        let push = touch.g * p.ny; // gravity towards the wall, when positive
        crate::evals::count_eval!(crate::evals::Eval::WallRestitution, if self.restitution.is_dissipative());
        let out = if vn < 0.0 {
            -self.restitution.coefficient(touch.guard, -vn, touch.since) * vn
        } else {
            vn
        };
        let dv = out - vn;
        Some(Bounce {
            v: (touch.vx + dv * p.nx, touch.vy + dv * p.ny),
            support: (push > 0.0).then_some(Support {
                normal: (p.nx, p.ny),
                velocity: (0.0, 0.0),
                push,
            }),
        })
    }

    /// A wall holds a disk that touches it (with another support: alone it lets it slide);
    /// a leaning wall forbids rest on a moving base, whose disks would slide along it.
    fn rest_contact(
        &self,
        x: f64,
        y: f64,
        _flight: Flight,
        _now: f64,
        touch: f64,
        moving: bool,
    ) -> RestContact {
        let p = &self.plane;
        if p.distance(x, y) - RADIUS > touch {
            RestContact::None
        } else if moving && p.ny != 0.0 {
            RestContact::Forbids
        } else {
            RestContact::Holds((p.nx, p.ny))
        }
    }

    /// A disk moving up and down with the base (a piston) meets a leaning wall when the
    /// base passes the height that brings it there (moving towards the wall).
    fn carried_contact_time(&self, x: f64, y_frame: f64, base: &Base, now: f64) -> f64 {
        self.plane.carried_contact_time(x, y_frame, base, now)
    }

    fn reaches(&self, cell: &Rect, reach: f64) -> bool {
        self.plane.passes_within(cell, reach)
    }

    fn centre_limit(&self) -> Plane {
        self.plane.shifted(RADIUS)
    }

    fn names(&self, names: &mut Vec<&'static str>) {
        if self.restitution.is_dissipative() {
            names.push("side-wall-inelasticity");
        }
        // A leaning wall's normal has a vertical part.
        if self.plane.ny != 0.0 {
            names.push("tilted-walls");
        }
    }
}
