//! The top wall at y = `ly`: elastic (the paper's setup). A scene with an open top has
//! no top wall at all.

use super::base::Base;
use super::local::{Bounce, LocalEffect, RestContact, Touch};
use crate::disk::Disk;
use crate::flight::Flight;
use crate::geometry::{Plane, RADIUS, Rect};

/// The top wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TopWall {
    /// Its plane (normal pointing down, into the box).
    pub plane: Plane,
}

impl LocalEffect for TopWall {
    #[inline(always)]
    fn contact_time(&self, d: &Disk, flight: Flight, _now: f64, _cap: f64) -> f64 {
        crate::evals::count_eval!(crate::evals::Eval::TopWall);
        self.plane.contact_time(d.x, d.y, d.vx, d.vy, flight)
    }

    /// Elastic: v_y is reversed when the disk moves up; a disk already moving down
    /// (round-off at the contact) is left alone.
    #[inline(always)]
    fn bounce(&self, touch: Touch<'_>) -> Option<Bounce> {
        (touch.vy > 0.0).then_some(Bounce {
            v: (touch.vx, -touch.vy),
            support: None,
        })
    }

    /// Never a support; on a moving base a disk at rest that touches it would be pushed
    /// into it.
    fn rest_contact(
        &self,
        x: f64,
        y: f64,
        _flight: Flight,
        _now: f64,
        touch: f64,
        moving: bool,
    ) -> RestContact {
        if moving && self.plane.distance(x, y) - RADIUS <= touch {
            RestContact::Forbids
        } else {
            RestContact::None
        }
    }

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
        names.push("top-wall");
    }
}
