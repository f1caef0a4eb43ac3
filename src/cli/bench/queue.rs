//! The queue comparison of `grainbox bench core`: the calendar queue the core uses
//! against an indexed binary heap and a tournament tree (the other common choices for
//! one-event-per-particle EDMD), on the classic "hold" workload of event-driven codes: pop the earliest slot,
//! give it and one random partner new times a random interval ahead.

use std::time::Instant;

use grainbox_core::calendar::CalendarQueue;
use grainbox_core::heap::IndexedHeap;
use grainbox_core::rng::SimRng;

/// A tournament tree of `f64` times keyed by slot: the core's first queue, kept here as
/// a comparison.
#[derive(Clone, Debug)]
struct TournamentTree {
    leaves: usize,
    times: Vec<f64>,
    /// `winner[node]` for internal nodes `1..leaves`: the slot with the earliest time
    /// below that node.
    winner: Vec<u32>,
}

impl TournamentTree {
    /// A tree with `slots` entries, every time infinite.
    fn new(slots: usize) -> Self {
        let leaves = slots.max(1).next_power_of_two();
        let mut tree = Self {
            leaves,
            times: vec![f64::INFINITY; leaves],
            winner: vec![0; leaves],
        };
        tree.rebuild();
        tree
    }

    /// Recomputes every internal node.
    fn rebuild(&mut self) {
        for node in (1..self.leaves).rev() {
            let (l, r) = (2 * node, 2 * node + 1);
            let wl = self.leaf_or_winner(l);
            let wr = self.leaf_or_winner(r);
            self.winner[node] = if self.times[wr as usize] < self.times[wl as usize] {
                wr
            } else {
                wl
            };
        }
    }

    #[inline(always)]
    fn leaf_or_winner(&self, node: usize) -> u32 {
        if node >= self.leaves {
            (node - self.leaves) as u32
        } else {
            self.winner[node]
        }
    }

    /// Sets the time of `slot` and restores the tree.
    #[inline]
    fn set(&mut self, slot: usize, time: f64) {
        self.times[slot] = time;
        let mut node = (slot + self.leaves) >> 1;
        let mut child = slot + self.leaves;
        // Walk up: the new winner at each node is the better of the two children.
        while node >= 1 {
            let sibling = child ^ 1;
            let a = self.leaf_or_winner(child);
            let b = self.leaf_or_winner(sibling);
            let (l, r) = if child & 1 == 0 { (a, b) } else { (b, a) };
            let w = if self.times[r as usize] < self.times[l as usize] {
                r
            } else {
                l
            };
            self.winner[node] = w;
            child = node;
            node >>= 1;
        }
    }

    /// The slot with the earliest time, and that time.
    #[inline(always)]
    fn min(&self) -> (usize, f64) {
        let w = if self.leaves == 1 {
            0
        } else {
            self.winner[1] as usize
        };
        (w, self.times[w])
    }
}

/// The two operations the hold workload needs from a queue.
trait Queue {
    fn min(&mut self) -> (usize, f64);
    fn set(&mut self, slot: usize, time: f64);
}

impl Queue for TournamentTree {
    fn min(&mut self) -> (usize, f64) {
        TournamentTree::min(self)
    }
    fn set(&mut self, slot: usize, time: f64) {
        TournamentTree::set(self, slot, time);
    }
}

impl Queue for IndexedHeap {
    fn min(&mut self) -> (usize, f64) {
        IndexedHeap::min(self)
    }
    fn set(&mut self, slot: usize, time: f64) {
        IndexedHeap::set(self, slot, time);
    }
}

impl Queue for CalendarQueue {
    fn min(&mut self) -> (usize, f64) {
        CalendarQueue::min(self)
    }
    fn set(&mut self, slot: usize, time: f64) {
        CalendarQueue::set(self, slot, time);
    }
}

/// Runs the hold workload on `queue`: millions of holds per second, and the sum of the
/// popped times (to check that two queues agree).
fn hold(mut queue: impl Queue, init: &[f64], draws: &[(f64, f64, usize)]) -> (f64, f64) {
    for (i, &t) in init.iter().enumerate() {
        queue.set(i, t);
    }
    let clock = Instant::now();
    let mut check = 0.0;
    for &(a, b, j) in draws {
        let (i, t) = queue.min();
        queue.set(i, t - (1.0 - a).ln());
        queue.set(j, t - (1.0 - b).ln());
        check += t;
    }
    (
        draws.len() as f64 / clock.elapsed().as_secs_f64() / 1e6,
        check,
    )
}

/// Millions of hold operations per second at `n`.
#[derive(Clone, Copy, Debug)]
pub struct HoldRates {
    /// Tournament tree.
    pub tree: f64,
    /// Indexed binary heap.
    pub heap: f64,
    /// Calendar queue (the core's).
    pub calendar: f64,
}

/// Millions of hold operations per second for each queue at `n`.
pub fn hold_rates(n: usize, ops: usize) -> HoldRates {
    let mut rng = SimRng::new(1);
    let init: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
    let draws: Vec<(f64, f64, usize)> = (0..ops)
        .map(|_| (rng.uniform(), rng.uniform(), rng.below(n)))
        .collect();

    let (tree_rate, check) = hold(TournamentTree::new(n), &init, &draws);
    let (heap_rate, check2) = hold(IndexedHeap::new(n), &init, &draws);
    let (calendar_rate, check3) = hold(CalendarQueue::new(n), &init, &draws);
    // All must have produced the same event sequence.
    for c in [check2, check3] {
        assert!((check - c).abs() <= 1e-9 * check.abs(), "queues disagree");
    }
    HoldRates {
        tree: tree_rate,
        heap: heap_rate,
        calendar: calendar_rate,
    }
}
