//! The pair search's view of flight: how a disk's neighbours are flown to now, and on
//! which clock their contact roots are compared. Two disks under the same gravity and drag
//! move relative to each other on a straight line — in time on parabolas, in τ under drag
//! — so their contact is the root of one quadratic ([`super::parabola::pair_contact_time`])
//! on that clock; the roots are compared there and only the earliest is mapped back to
//! time.
//!
//! The scheduler writes its scan of a block of cells once, generic over
//! [`NeighbourFlight`] and [`PairClock`] (a [`PairScan`]); [`Flight::parabolas`] and
//! [`Flight::scan_dragged`] pick the flight once per prediction and the scan runs
//! monomorphised for it: on parabolas in time
//! ([`Parabolas`], [`InTime`]: the hot loop of a scene without friction, fully inlined,
//! each better root written to the event at once), under drag in τ ([`InTau`]: only the
//! earliest root is mapped back to time) with the neighbours flown on the shared decay
//! clock ([`DecayClock`]) or, for drags too weak for it, by the series ([`DragSeries`]).

use super::Flight;
use super::decay_clock::DecayClock;
use super::drag::{DragSeries, InTau};
use super::parabola::{InTime, Parabolas};
use crate::disk::{Disk, NextEvent};

/// How the neighbours of one pair search are flown to now.
pub trait NeighbourFlight {
    /// Neighbour `j` (its state `o`, at its own time) flown to now: (x, y, vx, vy), mm and
    /// mm/s.
    fn fly(&mut self, j: usize, o: &Disk) -> (f64, f64, f64, f64);
}

/// The clock a pair search compares its roots on (time for parabolas, τ under drag: the
/// same order), and how the earliest becomes the disk's event.
pub trait PairClock {
    /// The clock's reading `dt` s after now (capped at 1/γ under drag, which no flight
    /// reaches): the bound a root must beat.
    fn reading(&self, dt: f64) -> f64;

    /// A root at clock reading `reading` with neighbour `j` (collision count `count`)
    /// beats every earlier one of the search: it may lower `e` now or at [`Self::finish`].
    fn hit(&mut self, e: &mut NextEvent, reading: f64, j: u32, count: u32);

    /// The search is over, its earliest root at clock reading `reading`: lowers `e` to it
    /// if it was not yet and it is earlier.
    fn finish(&mut self, e: &mut NextEvent, reading: f64);
}

/// A search over the neighbours of one disk, written once for every flight: it is handed
/// the [`NeighbourFlight`] and the [`PairClock`] of the current flight law.
pub trait PairScan {
    /// Runs the search with the neighbours flying by `neighbours`, roots compared on
    /// `clock`.
    fn scan<N: NeighbourFlight, C: PairClock>(self, neighbours: N, clock: C);
}

impl Flight {
    /// The neighbours' flight and the clock of a pair search at local time `now` (s) on
    /// parabolas, or `None` under drag ([`Flight::scan_dragged`]). The scan is run with
    /// them where it is built: a scan handed on by value to a call that is not inlined
    /// (the drag's) lives in memory on every path, and the hot parabolas' loop then loads
    /// what it needs from there (+1.3 % instructions on a frictionless scene).
    #[inline(always)]
    pub fn parabolas(self, now: f64) -> Option<(Parabolas, InTime)> {
        (self.gamma == 0.0).then_some((Parabolas { g: self.g, now }, InTime { now }))
    }

    /// Runs `scan` under drag (γ > 0) at local time `now` (s), `n` disks in all: on the
    /// shared decay clock `clock` where it is accurate enough, else by the series.
    pub fn scan_dragged(self, clock: &DecayClock, now: f64, n: usize, scan: impl PairScan) {
        if DecayClock::usable(self) {
            clock.with(self, now, n, |frame| {
                scan.scan(frame, InTau::new(self.gamma, now))
            });
        } else {
            scan.scan(
                DragSeries { flight: self, now },
                InTau::new(self.gamma, now),
            );
        }
    }
}
