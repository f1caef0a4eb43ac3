//! Tracers: a few disks followed along their true paths, so that a class can see one
//! grain sink along a wall and rise in the middle.
//!
//! [`Tracers`] is a [`Sampler`]: every `dt` simulated seconds it records the exact
//! position of each followed disk (between events, like the field samples), and keeps
//! the last `keep` seconds of each trail. Two consecutive points are *joined* (the trail
//! is drawn between them) only when the straight segment between them is a fair picture
//! of the path: when the disk flew freely from one to the other, or had its collisions
//! away from every wall. A disk that may have hit a side wall, the base or the top in
//! between (it changed velocity within reach of one) breaks its trail there, so that a
//! trail never cuts a corner across a wall ([`hit_a_wall`]).
//!
//! Recording reads the simulation only (it changes no trajectory); [`crate::Pair`] runs
//! it alongside another sampler (the fields).

use std::collections::VecDeque;

use grainbox_core::geometry::RADIUS;
use grainbox_core::{BaseModel, Sampler, Simulation};

/// Tracers followed by default.
pub const DEFAULT_TRACERS: usize = 8;
/// Most tracers.
pub const MAX_TRACERS: usize = 50;
/// Simulated time between two trail points by default, s (as the fields' samples).
pub const TRACER_DT: f64 = 0.01;
/// Simulated time a trail reaches back by default, s.
pub const TRAIL_SECONDS: f64 = 3.0;

/// One recorded point of a trail.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TracePoint {
    /// Global simulated time, s.
    pub t: f64,
    /// Centre x, mm.
    pub x: f64,
    /// Centre y, mm.
    pub y: f64,
    /// Velocity x, mm/s.
    pub vx: f64,
    /// Velocity y, mm/s.
    pub vy: f64,
    /// Whether the trail runs straight from the previous point to this one (false: the
    /// first point, or a wall may have been hit in between).
    pub joined: bool,
}

/// The recent path of one disk.
#[derive(Clone, Debug, PartialEq)]
pub struct Trail {
    /// Index of the disk followed.
    pub disk: usize,
    /// Its points, oldest first.
    pub points: VecDeque<TracePoint>,
}

/// The tracer recorder of one simulation (see the module doc).
#[derive(Clone, Debug)]
pub struct Tracers {
    dt: f64,
    keep: f64,
    next: f64,
    generation: u64,
    trails: Vec<Trail>,
}

/// `count` disk indices (at most `n`) spread evenly over 0..n.
pub fn chosen_disks(count: usize, n: usize) -> Vec<usize> {
    let count = count.min(n);
    (0..count).map(|k| (2 * k + 1) * n / (2 * count)).collect()
}

impl Tracers {
    /// Follows `count` disks of `sim` (at most [`MAX_TRACERS`]), a point every `dt` s,
    /// trails `keep` s long; the first points are taken now.
    pub fn new(sim: &Simulation, count: usize, dt: f64, keep: f64) -> Self {
        let mut t = Self {
            dt: dt.max(1e-4),
            keep: keep.max(0.0),
            next: sim.time(),
            generation: sim.generation(),
            trails: Vec::new(),
        };
        t.set_count(sim, count);
        t
    }

    /// [`Tracers::new`] with [`TRACER_DT`] and [`TRAIL_SECONDS`].
    pub fn with_count(sim: &Simulation, count: usize) -> Self {
        Self::new(sim, count, TRACER_DT, TRAIL_SECONDS)
    }

    /// The trails, one per tracer.
    pub fn trails(&self) -> &[Trail] {
        &self.trails
    }

    /// How many disks are followed.
    pub fn count(&self) -> usize {
        self.trails.len()
    }

    /// Follows `count` disks from now on (a trail already recorded is kept for a disk
    /// still followed).
    pub fn set_count(&mut self, sim: &Simulation, count: usize) {
        let disks = chosen_disks(count.min(MAX_TRACERS), sim.len());
        if disks.iter().eq(self.trails.iter().map(|t| &t.disk)) {
            return;
        }
        let mut old = std::mem::take(&mut self.trails);
        self.trails = disks
            .into_iter()
            .map(|disk| match old.iter().position(|t| t.disk == disk) {
                Some(i) => old.swap_remove(i),
                None => Trail {
                    disk,
                    points: VecDeque::new(),
                },
            })
            .collect();
    }
}

/// Whether a disk that was at `a` and then at `b` may have hit a side wall, the base or
/// the top in between: its velocity changed otherwise than free flight does, within
/// reach of one of them. Reach: the distance the faster of the two velocities covers
/// in the interval, with half again for a collision that sped it up, plus the disk's
/// radius. Conservative: a collision with another disk near a wall breaks the trail too.
pub fn hit_a_wall(sim: &Simulation, a: &TracePoint, b: &TracePoint) -> bool {
    let dt = b.t - a.t;
    let (x, y, vx, vy) = sim.effects().flight().fly(a.x, a.y, a.vx, a.vy, dt);
    let speed = libm::sqrt(a.vx * a.vx + a.vy * a.vy).max(libm::sqrt(b.vx * b.vx + b.vy * b.vy));
    let tol = 1e-6 * (1.0 + speed);
    let free = (x - b.x).abs() < tol
        && (y - b.y).abs() < tol
        && (vx - b.vx).abs() < tol
        && (vy - b.vy).abs() < tol;
    if free {
        return false;
    }
    let p = sim.params();
    let reach = RADIUS + 1.5 * speed * dt + 0.5 * p.g_eff() * dt * dt + 1e-9;
    let g = sim.geometry();
    let planes = [Some(g.left), Some(g.right), g.top];
    let near = |d: f64| d <= reach;
    let walls = planes
        .iter()
        .flatten()
        .any(|w| near(w.distance(a.x, a.y)) || near(w.distance(b.x, b.y)));
    let floor = if p.base == BaseModel::Piston {
        p.amp
    } else {
        0.0
    };
    walls || near(a.y.min(b.y) - floor)
}

impl Sampler for Tracers {
    fn next_sample_time(&self) -> f64 {
        if self.trails.is_empty() {
            f64::INFINITY
        } else {
            self.next
        }
    }

    fn sample(&mut self, sim: &Simulation) {
        let now = sim.time();
        let changed = sim.generation() != self.generation;
        if changed {
            // A live change (N, the box, …): follow disks that exist, start new segments.
            self.generation = sim.generation();
            let count = self.trails.len();
            self.set_count(sim, count);
        }
        for trail in &mut self.trails {
            let (x, y, vx, vy) = sim.disk(trail.disk);
            let mut point = TracePoint {
                t: now,
                x,
                y,
                vx,
                vy,
                joined: false,
            };
            if let Some(last) = trail.points.back()
                && !changed
                && last.t < now
            {
                point.joined = !hit_a_wall(sim, last, &point);
            }
            trail.points.push_back(point);
            while trail.points.front().is_some_and(|p| p.t < now - self.keep) {
                trail.points.pop_front();
            }
        }
        // The next point dt later; a late call (the simulation ran without this
        // recorder) is not made up for.
        self.next += self.dt;
        if self.next <= now {
            self.next = now + self.dt;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use grainbox_core::{Gravity, NoSampler, SimParams};

    #[test]
    fn tracers_are_spread_over_the_disks() {
        assert_eq!(chosen_disks(4, 100), vec![12, 37, 62, 87]);
        assert_eq!(chosen_disks(5, 3), vec![0, 1, 2]);
        assert!(chosen_disks(0, 10).is_empty());
    }

    /// One disk alone in a box without gravity: every velocity change is a wall contact,
    /// so the trail breaks exactly once per wall contact, and every joined segment is a
    /// free flight.
    #[test]
    fn a_lone_disk_breaks_its_trail_at_each_wall_and_only_there() {
        let p = SimParams {
            lx: 40.0,
            ly: 30.0,
            gravity: Gravity::Fixed(0.0),
            alpha: 1.0,
            alpha_w: 1.0,
            base: BaseModel::Elastic,
            ..SimParams::default()
        };
        let mut sim = Simulation::from_disks(p, 1, &[(10.0, 10.0, 170.0, 130.0)]).expect("fits");
        let mut tracers = Tracers::new(&sim, 1, 0.01, 100.0);
        sim.run(5.0, u64::MAX, &mut tracers);
        let points = &tracers.trails()[0].points;
        assert!((500..=501).contains(&points.len()), "{}", points.len());
        let breaks = points.iter().skip(1).filter(|p| !p.joined).count();
        let contacts = sim.counters().local_contacts();
        assert!(contacts > 20, "{contacts} contacts");
        assert_eq!(breaks as u64, contacts);
        let flight = sim.effects().flight();
        for w in points.iter().collect::<Vec<_>>().windows(2) {
            if w[1].joined {
                let (x, y, ..) = flight.fly(w[0].x, w[0].y, w[0].vx, w[0].vy, w[1].t - w[0].t);
                assert!((x - w[1].x).abs() < 1e-9 && (y - w[1].y).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn trails_keep_their_last_seconds_and_follow_a_change_of_n() {
        let mut sim = Simulation::new(SimParams::default(), 2).expect("valid");
        let mut tracers = Tracers::new(&sim, 8, 0.01, 0.5);
        sim.run(2.0, u64::MAX, &mut tracers);
        for t in tracers.trails() {
            let (first, last) = (t.points[0].t, t.points[t.points.len() - 1].t);
            assert!(
                last - first <= 0.5 + 1e-9 && last - first > 0.48,
                "{first}..{last}"
            );
            let (x, y, ..) = sim.disk(t.disk);
            let end = t.points[t.points.len() - 1];
            // The last point is where the disk was then, at most 10 ms before now.
            assert!(sim.time() - end.t < 0.0101);
            assert!(libm::hypot(x - end.x, y - end.y) < 0.0101 * 2000.0);
        }
        let mut p = *sim.params();
        p.n = 100;
        sim.set_params(p).expect("fewer disks");
        sim.run(2.5, u64::MAX, &mut tracers);
        assert_eq!(tracers.count(), 8);
        assert!(tracers.trails().iter().all(|t| t.disk < 100));
        tracers.set_count(&sim, 0);
        assert_eq!(tracers.next_sample_time(), f64::INFINITY);
    }

    /// Recording is not part of the event stream: the same events and the same state,
    /// bit for bit, with tracers as without.
    #[test]
    fn recording_tracers_leaves_the_trajectory_unchanged() {
        let mut a = Simulation::new(SimParams::default(), 5).expect("valid");
        let mut b = a.clone();
        a.run(1.0, u64::MAX, &mut NoSampler);
        let mut tracers = Tracers::with_count(&b, MAX_TRACERS);
        let mut none = NoSampler;
        let mut both = crate::Pair {
            a: &mut none,
            b: &mut tracers,
        };
        b.run(1.0, u64::MAX, &mut both);
        assert_eq!(a.counters(), b.counters());
        assert_eq!(a.state_hash(), b.state_hash());
        assert!((100..=101).contains(&tracers.trails()[0].points.len()));
    }
}
